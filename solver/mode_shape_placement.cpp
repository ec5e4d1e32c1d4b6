// The wheelset/track model's bodies placed in the model frame (mode_shape_placement.hpp).
#include "solver/mode_shape_placement.hpp"

namespace railmodal::solver {

namespace {

// The rail's profile frame placed so that its contact point rail_point lands on the contact point.
modal::BodyPlacement rail_placement(const contact::QuasiStaticContact& q) {
  return {q.rail_axes, q.point - q.rail_axes * q.rail_point};
}

}  // namespace

TrackPlacement track_placement(const contact::WheelsetQuasiStaticState& state) {
  const contact::WheelsetContactState& g = state.geometry;
  // Both sides' wheelset axes are the one roll rotation.
  return {{state.left.wheelset_axes, Eigen::Vector3d(0.0, g.lateral_displacement, g.vertical_position)},
          rail_placement(state.left),
          rail_placement(state.right)};
}

std::vector<modal::PlacedBody> placed_bodies(const contact::WheelsetQuasiStaticState& state,
                                             const MeshedBody& wheelset, const MeshedBody& rail,
                                             const Eigen::VectorXcd& wheelset_coordinates,
                                             const Eigen::VectorXcd& left_rail_coordinates,
                                             const Eigen::VectorXcd& right_rail_coordinates) {
  const TrackPlacement p = track_placement(state);
  return {{"wheelset", wheelset.mesh, wheelset.modes, wheelset_coordinates, p.wheelset},
          {"left rail", rail.mesh, rail.modes, left_rail_coordinates, p.left_rail},
          {"right rail", rail.mesh, rail.modes, right_rail_coordinates, p.right_rail}};
}

}  // namespace railmodal::solver
