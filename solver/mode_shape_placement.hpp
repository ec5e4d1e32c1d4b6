// The bodies of the wheelset/track model placed in the model frame (contact/wheel_rail_contact.hpp: x along
// the track, y to the left, z up, 0 at the rail-top level) at the quasi-static state, to draw a coupled mode
// shape with modal::write_placed_mode_shapes (docs/usage.md, "Coupled mode shapes"). The wheelset mesh's
// frame is the wheelset's axes from the axle centre c = (0, y, z_c): x = c + A_w x_w (6.101, 6.104); a rail
// mesh's frame is its profile frame, placed so that the rail's material point at the contact lands on the
// contact point: x = p − A_r r + A_r x_r (6.102, 6.104), A_r the side's rail axes (the right side's a
// reflection, det −1: its cells are reversed when drawn).
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <vector>

#include "contact/wheel_rail_contact.hpp"
#include "modal/placed_mode_shapes.hpp"

namespace railmodal::solver {

struct TrackPlacement {
  modal::BodyPlacement wheelset, left_rail, right_rail;
};
TrackPlacement track_placement(const contact::WheelsetQuasiStaticState& state);

// A body's mesh artifact and the modes artifact computed on it.
struct MeshedBody {
  std::filesystem::path mesh, modes;
};

// The bodies "wheelset", "left rail", "right rail" (both rails of the one rail's files) with their modal
// coordinates η (those of their first modes) and placements, as write_placed_mode_shapes takes them.
std::vector<modal::PlacedBody> placed_bodies(const contact::WheelsetQuasiStaticState& state,
                                             const MeshedBody& wheelset, const MeshedBody& rail,
                                             const Eigen::VectorXcd& wheelset_coordinates,
                                             const Eigen::VectorXcd& left_rail_coordinates,
                                             const Eigen::VectorXcd& right_rail_coordinates);

}  // namespace railmodal::solver
