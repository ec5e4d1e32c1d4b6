// The result artifact of railmodal-solve (schema railmodal.result, docs/artifacts.md).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/artifact.hpp"
#include "solver/integrators.hpp"

namespace railmodal::solver {

inline constexpr const char* result_schema = "railmodal.result";
inline constexpr int result_schema_version = 1;

// What the run integrated: recorded as root attributes next to the integrator statistics.
struct RunDescription {
  std::string model;  // "physical" or "modal"
  long modes = 0;     // modal coordinates kept (0 for physical)
  bool static_correction = false;
  std::string scheme;         // "decoupled-foh", "newmark", ...
  Index contact_outputs = 0;  // the first outputs are the contact DOFs, the rest the output DOFs
};

// Writes time, contact/displacement and output/displacement with the statistics; atomic.
void write_result(io::ArtifactWriter& writer, const RunDescription& run, const IntegrationResult& result);

}  // namespace railmodal::solver
