// Displacement fields on the nodes of a 3D rail mesh, shared by the solid-model tests: any field of the
// position, and the six rigid-body motions.
#pragma once

#include <Eigen/Dense>

#include "mesher/rail_mesh.hpp"

namespace railmodal::testing {

// Node coordinates with x unwrapped per element are not a global field; for global fields on a cyclic mesh
// only x-periodic functions are used, evaluated at the stored x.
template <class Field>
Eigen::VectorXd nodal_field(const mesher::RailMesh& mesh, Field f) {
  Eigen::VectorXd u(mesh.dof_count());
  for (Eigen::Index n = 0; n < mesh.node_count(); ++n)
    u.segment<3>(3 * n) = f(Eigen::Vector3d(mesh.nodes.row(n)));
  return u;
}

// The six rigid-body motions t + θ × x (columns): translations along x, y, z, then rotations about them.
inline Eigen::MatrixXd rigid_modes(const mesher::RailMesh& mesh) {
  Eigen::MatrixXd r(mesh.dof_count(), 6);
  for (int m = 0; m < 6; ++m)
    r.col(m) = nodal_field(mesh, [&](const Eigen::Vector3d& x) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(m % 3);
      return Eigen::Vector3d(m < 3 ? e : e.cross(x));
    });
  return r;
}

}  // namespace railmodal::testing
