#include "solver/result_artifact.hpp"

namespace railmodal::solver {

void write_result(io::ArtifactWriter& writer, const RunDescription& run, const IntegrationResult& result) {
  const Index contact = run.contact_outputs;
  const Index others = result.outputs.rows() - contact;
  writer.write("time", result.time, "s");
  writer.write("contact/displacement", MatrixXd(result.outputs.topRows(contact)), "m");
  writer.write("output/displacement", MatrixXd(result.outputs.bottomRows(others)), "m");
  writer.set_attribute("", "model", run.model);
  writer.set_attribute("", "modes", static_cast<long long>(run.modes));
  writer.set_attribute("", "static_correction", static_cast<long long>(run.static_correction));
  writer.set_attribute("", "scheme", run.scheme);
  writer.set_attribute("", "steps", static_cast<long long>(result.steps));
  writer.set_attribute("", "rejected_steps", static_cast<long long>(result.rejected_steps));
  writer.set_attribute("", "load_evaluations", static_cast<long long>(result.load_evaluations));
  writer.set_attribute("", "setup_seconds", result.setup_seconds);
  writer.set_attribute("", "stepping_seconds", result.stepping_seconds);
  writer.set_attribute("", "diagnostics", result.diagnostics.dump());
}

}  // namespace railmodal::solver
