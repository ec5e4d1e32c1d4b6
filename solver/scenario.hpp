// Scenario files (TOML) of railmodal-solve: vehicle speed, the load on the
// contact DOFs and the time grid. Format and examples: docs/usage.md.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "solver/integrators.hpp"

namespace railmodal::solver {

enum class LoadKind { constant };

struct Scenario {
  double speed = 0.0;  // vehicle speed V (m/s): the moving-frame operators are evaluated at it
  LoadKind load_kind = LoadKind::constant;
  Eigen::VectorXd force;  // N, one entry per loaded DOF (dofs/contact order), z up
  TimeGrid grid;
};

// Reads and validates a scenario; errors name the file and the field.
Scenario read_scenario(const std::filesystem::path& file);

// The scenario as JSON, for the `parameters` of the result artifact.
nlohmann::json to_json(const Scenario& scenario);

// f(t) on the loaded DOFs. A constant load is switched on at t = 0 and held.
LoadFunction make_load(const Scenario& scenario);

}  // namespace railmodal::solver
