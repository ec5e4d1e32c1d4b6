// Scenario files (TOML) of railmodal-solve: vehicle speed, the load on the
// contact DOFs and the time grid. Format and examples: docs/usage.md.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "solver/contact_force_artifact.hpp"
#include "solver/integrators.hpp"

namespace railmodal::solver {

enum class LoadKind { constant, series };

struct Scenario {
  double speed = 0.0;  // vehicle speed V (m/s): the moving-frame operators are evaluated at it
  LoadKind load_kind = LoadKind::constant;
  // constant: N, one entry per loaded DOF (dofs/contact order), z up.
  Eigen::VectorXd force;
  // series: a contact-force artifact F(t) acting along `direction` d (one weight per loaded DOF: the
  // load on the rail is F d, so d = [0, 0, -1] pushes the 3D contact node down), minus the preload
  // unless `subtract_preload` is false (the dynamic force from the static equilibrium).
  std::filesystem::path series_file;
  std::optional<ContactForceSeries> series;
  Eigen::VectorXd direction;
  bool subtract_preload = true;
  TimeGrid grid;
};

// Reads and validates a scenario; errors name the file and the field.
Scenario read_scenario(const std::filesystem::path& file);

// The scenario as JSON, for the `parameters` of the result artifact.
nlohmann::json to_json(const Scenario& scenario);

// f(t) on the loaded DOFs. A constant load is switched on at t = 0 and held; a series is interpolated
// linearly between its samples and has one entry (its direction goes into the system's load column).
LoadFunction make_load(const Scenario& scenario);

// The load direction the system must be built with: d for a series, empty (one load per DOF) otherwise.
Eigen::VectorXd load_direction(const Scenario& scenario);

}  // namespace railmodal::solver
