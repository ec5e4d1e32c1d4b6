// The contact-force artifact (schema railmodal.contact_force, docs/artifacts.md): the normal force of the
// wheel/rail interaction on a uniform time grid, the prescribed load of the rail study.
#pragma once

#include <filesystem>

#include "common/artifact.hpp"
#include "solver/uniform_series.hpp"
#include "solver/wheel_rail_interaction.hpp"

namespace railmodal::solver {

inline constexpr const char* contact_force_schema = "railmodal.contact_force";
inline constexpr int contact_force_schema_version = 1;

// Writes the series and its summary (the interaction's parameters are the writer's `parameters`).
void write_contact_force(io::ArtifactWriter& writer, const InteractionResult& result, const RigidWheel& wheel,
                         double hertz_constant, double speed);

// The force read back: sampled at t_i = i·step from t = 0 (clamped beyond the last sample), and the
// static preload it includes.
struct ContactForceSeries {
  UniformSeries force;  // N
  double preload;       // N
};

// Errors name the file: wrong schema, missing datasets, a non-uniform or non-zero-based time grid.
ContactForceSeries read_contact_force(const std::filesystem::path& path);

}  // namespace railmodal::solver
