#include "solver/contact_force_artifact.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::solver {

void write_contact_force(io::ArtifactWriter& writer, const InteractionResult& result, const RigidWheel& wheel,
                         double hertz_constant, double speed) {
  writer.write("time", result.time, "s");
  writer.write("force/normal", result.contact_force, "N");
  writer.write("approach", result.approach, "m");
  writer.write("wheel/displacement", result.wheel_displacement, "m");
  writer.write("rail/displacement", result.rail_displacement, "m");
  writer.write("roughness", result.roughness, "m");
  const Eigen::ArrayXd dynamic = result.contact_force.array() - wheel.preload;
  writer.set_attribute("", "speed", speed);
  writer.set_attribute("", "time_step", result.time.size() > 1 ? result.time(1) - result.time(0) : 0.0);
  writer.set_attribute("", "wheel_mass", wheel.mass);
  writer.set_attribute("", "preload", wheel.preload);
  writer.set_attribute("", "hertz_constant", hertz_constant);
  writer.set_attribute("", "static_approach", result.static_approach);
  writer.set_attribute("", "lost_contact_samples", static_cast<long long>(result.lost_contact_steps));
  writer.set_attribute("", "dynamic_force_rms", std::sqrt(dynamic.square().mean()));
  writer.set_attribute("", "force_min", result.contact_force.minCoeff());
  writer.set_attribute("", "force_max", result.contact_force.maxCoeff());
  writer.set_attribute("", "setup_seconds", result.setup_seconds);
  writer.set_attribute("", "stepping_seconds", result.stepping_seconds);
  writer.set_attribute("", "diagnostics", result.diagnostics.dump());
}

ContactForceSeries read_contact_force(const std::filesystem::path& path) {
  const io::ArtifactReader reader(path, contact_force_schema, contact_force_schema_version,
                                  contact_force_schema_version);
  const std::string file = path.string();
  const Eigen::VectorXd time = reader.read_vector("time");
  const Eigen::VectorXd force = reader.read_vector("force/normal", time.size());
  const auto preload = reader.numeric_attribute("", "preload");
  if (!preload) throw InputError(file + ": contact force artifact without the root attribute 'preload'");
  if (time.size() < 2) throw InputError(file + ": 'time' needs at least two samples");
  const double step = time(1) - time(0);
  // Uniform to the round-off of i·step (a series written by railmodal-contact-force is exactly so).
  const Eigen::ArrayXd expected = Eigen::ArrayXd::LinSpaced(time.size(), 0.0, step * (time.size() - 1));
  if (time(0) != 0.0 || !(step > 0.0) || ((time.array() - expected).abs() > 1e-9 * step).any())
    throw InputError(file + ": 'time' must be the uniform grid i·dt from t = 0");
  return {UniformSeries(force, step, UniformSeries::Ends::clamped, file + ": 'force/normal'"), *preload};
}

}  // namespace railmodal::solver
