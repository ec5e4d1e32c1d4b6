// Scenario files (TOML) of railmodal-wheelset-track: the coupled wheelset/two-rail run's artifacts,
// contact and time grid. Format and example: docs/usage.md, "Coupled wheelset/track runs".
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "contact/wheel_rail_contact.hpp"
#include "solver/integrators.hpp"
#include "solver/wheelset_track.hpp"

namespace railmodal::solver {

// One body's artifacts: its modes, optionally the static correction, the modes kept (0: all stored).
struct BodyFiles {
  std::filesystem::path modes, correction;  // correction empty: none
  long mode_count = 0;
};

struct WheelsetTrackScenario {
  double speed = 0.0;  // V (m/s)
  BodyFiles wheelset, rail;
  std::filesystem::path left_roughness, right_roughness;  // railmodal.roughness artifacts
  std::filesystem::path wheel_profile, rail_profile;      // the contact geometry's profiles
  double friction_coefficient = 0.4;                      // μ (DATA.md §1)
  CreepModel creep = CreepModel::fastsim;
  ContactLaw law = ContactLaw::hertz;
  double attack_angle = 0.0;  // ψ (rad), the linearised law's only (6.141)
  contact::HertzRadiiSource hertz_radii = contact::HertzRadiiSource::geometry;
  double lateral_displacement = 0.0;  // y of the wheelset (m)
  double rail_load = 0.0;             // W on the rails (N); the file's default: twice RigidWheel's preload
  // The convective part of the material velocities in the creepages (eq. 6.162; WheelsetTrackModel):
  // "modal" by default, "none" or "modal and residual" for comparison.
  ConvectiveVelocity convective_velocity = ConvectiveVelocity::modal;
  TimeGrid grid;
};

// Reads and validates a scenario (paths relative to its directory); errors name the file and the field,
// unknown keys included.
WheelsetTrackScenario read_wheelset_track_scenario(const std::filesystem::path& file);

nlohmann::json to_json(const WheelsetTrackScenario& scenario);

// What the coupled and the linearised tools read from a scenario. A body's modes (the first mode_count) and
// its static correction at `speed`, each checked for its schema (InputError naming `what`, e.g. "wheelset",
// and the file) and appended to `inputs`.
ModalBodyData read_modal_body(const BodyFiles& files, double speed, const std::string& what,
                              std::vector<std::filesystem::path>& inputs);
// InputError naming the body's files and the stage to re-run when `body` lacks the convective rows the
// coupled run's material velocities need (modes before schema 5; for the residual's part, a static
// correction before schema 5).
void require_convective_rows(const BodyFiles& files, const ModalBodyData& body, ConvectiveVelocity convective,
                             const std::string& what);
// The roughness under a rail's contact from a railmodal.roughness artifact, from its value at the start
// (eq. 6.133).
RailRoughness read_rail_roughness(const std::filesystem::path& file);
// The wheelset on its rails (§6.6): the two profiles' contact geometry at the scenario's lateral
// displacement under its rail load, steel's elastic constants.
contact::WheelsetQuasiStaticState scenario_quasi_static_state(const WheelsetTrackScenario& scenario);

}  // namespace railmodal::solver
