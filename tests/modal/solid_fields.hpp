// Meshes and displacement fields shared by the solid-model tests: structured rectangular bars, any field of
// the position on a mesh's nodes, and the six rigid-body motions.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "mesher/profile.hpp"
#include "mesher/rail_mesh.hpp"
#include "mesher/section_mesh.hpp"

namespace railmodal::testing {

// Structured 8-node section of the rectangle [−w/2, w/2] × [0, h] with ny × nz quadrilaterals (ny even, so
// that a node sits at the crown top y = 0): corners first, then mid-side nodes; counter-clockwise outline.
inline mesher::SectionMesh rectangle_section(double w, double h, int ny, int nz) {
  mesher::SectionMesh s;
  const int corners = (ny + 1) * (nz + 1);
  auto corner = [&](int j, int k) { return k * (ny + 1) + j; };
  auto horizontal = [&](int j, int k) { return corners + k * ny + j; };  // (j,k)–(j+1,k)
  auto vertical = [&](int j, int k) { return corners + (nz + 1) * ny + k * (ny + 1) + j; };  // (j,k)–(j,k+1)
  s.corner_count = corners;
  s.nodes.resize(corners + (nz + 1) * ny + nz * (ny + 1), 2);
  auto y = [&](double j) { return -0.5 * w + w * j / ny; };
  auto z = [&](double k) { return h * k / nz; };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j) {
      s.nodes.row(corner(j, k)) << y(j), z(k);
      if (j < ny) s.nodes.row(horizontal(j, k)) << y(j + 0.5), z(k);
      if (k < nz) s.nodes.row(vertical(j, k)) << y(j), z(k + 0.5);
    }
  s.quads.resize(ny * nz, 8);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      s.quads.row(k * ny + j) << corner(j, k), corner(j + 1, k), corner(j + 1, k + 1), corner(j, k + 1),
          horizontal(j, k), vertical(j + 1, k), horizontal(j, k + 1), vertical(j, k);
  std::vector<std::array<int, 3>> edges;
  for (int j = 0; j < ny; ++j) edges.push_back({corner(j, 0), horizontal(j, 0), corner(j + 1, 0)});
  for (int k = 0; k < nz; ++k) edges.push_back({corner(ny, k), vertical(ny, k), corner(ny, k + 1)});
  for (int j = ny; j > 0; --j) edges.push_back({corner(j, nz), horizontal(j - 1, nz), corner(j - 1, nz)});
  for (int k = nz; k > 0; --k) edges.push_back({corner(0, k), vertical(0, k - 1), corner(0, k - 1)});
  s.boundary_edges.resize(static_cast<Eigen::Index>(edges.size()), 3);
  for (std::size_t e = 0; e < edges.size(); ++e)
    for (int a = 0; a < 3; ++a) s.boundary_edges(static_cast<Eigen::Index>(e), a) = edges[e][a];
  s.contact_node = corner(ny / 2, nz);
  return s;
}

// A bar of length L with `layers` equal elements along x (the station x = 0 is in the middle).
inline mesher::RailMesh rectangle_bar(double w, double h, int ny, int nz, double length, int layers,
                                      bool cyclic) {
  return mesher::extrude(rectangle_section(w, h, ny, nz),
                         Eigen::VectorXd::LinSpaced(layers + 1, -0.5 * length, 0.5 * length), cyclic);
}

// The shipped UIC60 profile meshed coarsely (30 quadrilaterals, mirror-meshed by the mesher) and extruded
// into `layers` equal layers over [−L/2, L/2]: the small rail of the modal tests.
inline mesher::RailMesh coarse_uic60_rail(double length, int layers, bool cyclic) {
  const mesher::Profile profile =
      mesher::load_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml");
  mesher::SectionMeshOptions options;
  options.size = 0.07;
  return mesher::extrude(mesher::mesh_section(profile, options),
                         Eigen::VectorXd::LinSpaced(layers + 1, -0.5 * length, 0.5 * length), cyclic);
}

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
