// The extruded 3D rail: grading law, volume, Jacobians (against the section's), cyclic closure at the
// seam, node sets, output-node selection, the artifact round trip and the .msh file.
#include <gmsh.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "mesher/profile.hpp"
#include "mesher/rail_mesh.hpp"
#include "mesher/rail_mesh_io.hpp"
#include "mesher/section_mesh.hpp"

namespace rm = railmodal::mesher;

namespace {

const rm::Profile& uic60() {
  static const rm::Profile p =
      rm::load_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml");
  return p;
}

// A coarse UIC60 section (72 quadrilaterals, as the quick preset): the tests check the extrusion.
const rm::SectionMesh& coarse_section() {
  static const rm::SectionMesh s = [] {
    rm::SectionMeshOptions o;
    o.size = 0.025;
    return rm::mesh_section(uic60(), o);
  }();
  return s;
}

rm::GradingOptions short_rail() {
  rm::GradingOptions g;
  g.length = 4.0;
  g.h0 = 0.02;
  g.graded_fraction = 0.6;
  g.h_outer = 0.25;
  return g;
}

Eigen::VectorXd lengths(const Eigen::VectorXd& x) {
  return x.tail(x.size() - 1) - x.head(x.size() - 1);
}

// Faces of the hexahedra (corner nodes) used by one element only.
std::map<std::array<int, 4>, int> open_faces(const rm::RailMesh& m) {
  static constexpr int kFaces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                       {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::map<std::array<int, 4>, int> uses;
  for (Eigen::Index e = 0; e < m.element_count(); ++e) {
    for (const auto& f : kFaces) {
      std::array<int, 4> key = {m.elements(e, f[0]), m.elements(e, f[1]), m.elements(e, f[2]),
                                m.elements(e, f[3])};
      std::sort(key.begin(), key.end());
      ++uses[key];
    }
  }
  for (auto it = uses.begin(); it != uses.end();) it = it->second == 1 ? std::next(it) : uses.erase(it);
  return uses;
}

}  // namespace

TEST(Grading, ReferenceLaw) {
  rm::GradingOptions g;  // L = 42 m, h0 = 1 cm, 60 % graded
  g.h_outer = 0.25;
  const Eigen::VectorXd x = rm::graded_stations(g);
  const Eigen::VectorXd h = lengths(x);
  const Eigen::Index n = h.size() / 2;  // elements per half
  ASSERT_EQ(h.size(), 2 * n);
  EXPECT_EQ(x[n], 0.0);
  EXPECT_EQ(x[0], -21.0);
  EXPECT_EQ(x[2 * n], 21.0);
  // Symmetric about x = 0; the central elements are h0.
  for (Eigen::Index k = 0; k < n; ++k) EXPECT_NEAR(h[n + k], h[n - 1 - k], 1e-12);
  EXPECT_NEAR(h[n], 0.01, 1e-12);
  // Graded part: constant increments (an arithmetic progression) ending exactly at 0.6 · 21 m.
  Eigen::Index graded = 0;
  while (n + graded < h.size() && x[n + graded] < 0.6 * 21.0 - 1e-9) ++graded;
  EXPECT_NEAR(x[n + graded], 12.6, 1e-9);
  const double delta = h[n + 1] - h[n];
  EXPECT_GT(delta, 0.0);
  for (Eigen::Index k = 1; k < graded; ++k) EXPECT_NEAR(h[n + k] - h[n + k - 1], delta, 1e-12);
  // Uniform remainder, close to the requested outer length and continuous with the graded part.
  for (Eigen::Index k = n + graded; k < h.size(); ++k) EXPECT_NEAR(h[k], h[n + graded], 1e-12);
  EXPECT_NEAR(h[n + graded], 0.25, 0.25 * 0.05);
  EXPECT_NEAR(h[n + graded - 1], h[n + graded], 2 * delta);
}

TEST(Grading, UniformAndErrors) {
  rm::GradingOptions g = short_rail();
  g.graded_fraction = 0.0;
  const Eigen::VectorXd h = lengths(rm::graded_stations(g));
  EXPECT_NEAR(h.minCoeff(), 0.25, 1e-12);
  EXPECT_NEAR(h.maxCoeff(), 0.25, 1e-12);
  g = short_rail();
  g.h0 = 0.5;  // longer than the outer length
  EXPECT_THROW(rm::graded_stations(g), railmodal::InputError);
  g = short_rail();
  g.graded_fraction = 1.5;
  EXPECT_THROW(rm::graded_stations(g), railmodal::InputError);
  g = short_rail();
  g.length = -1;
  EXPECT_THROW(rm::graded_stations(g), railmodal::InputError);
}

TEST(RailMesh, CyclicVolumeJacobiansAndSeam) {
  const rm::SectionMesh& s = coarse_section();
  const rm::GradingOptions g = short_rail();
  const Eigen::VectorXd x = rm::graded_stations(g);
  const rm::RailMesh m = rm::extrude(s, x, true);
  const Eigen::Index layers = x.size() - 1;
  ASSERT_EQ(m.layer_count(), layers);
  EXPECT_EQ(m.element_count(), layers * s.quad_count());
  // Cyclic: one section of nodes plus one mid-length ring of corners per layer; no seam duplicates.
  EXPECT_EQ(m.node_count(), layers * (s.node_count() + s.corner_count));
  EXPECT_EQ(m.dof_count(), 3 * m.node_count());

  // Volume = A L: the extrusion is exact in x, so the hexahedra hold the section mesh's area times L to
  // rounding; against the exact outline's area (Green's theorem on the profile's segments) within 0.1 %,
  // the geometric error of the coarse section's quadratic edges (0.03 % measured).
  const rm::RailMeshQuality q = rm::check_quality(m);
  const double section_area = rm::section_properties(s).area;
  EXPECT_NEAR(q.volume, section_area * g.length, 1e-10 * section_area * g.length);
  EXPECT_NEAR(q.volume, uic60().area() * g.length, 1e-3 * uic60().area() * g.length);
  // det J of a straight extrusion is (h/2) det J of the section quad at the same (ξ, η), so the 3D ratio
  // (Hex20 shape functions) must equal the section's (Q8 shape functions).
  EXPECT_GT(q.min_scaled_jacobian, 0.0);
  EXPECT_NEAR(q.min_scaled_jacobian, s.min_scaled_jacobian, 1e-10);
  EXPECT_NEAR(q.min_element_length, g.h0, 1e-12);

  // Conforming and closed: the only faces used by one element are the outline's, layer by layer; the
  // sections x = ±L/2 are shared by the first and the closing layer.
  EXPECT_EQ(static_cast<Eigen::Index>(open_faces(m).size()), layers * s.boundary_edges.rows());
  EXPECT_EQ(m.first_section, m.last_section);
  // Every node is used, every element has 20 distinct valid nodes, the closing layer ends on the first
  // section and its unwrapped end face lies at +L/2.
  std::vector<int> used(m.node_count(), 0);
  for (Eigen::Index e = 0; e < m.element_count(); ++e) {
    std::set<int> distinct;
    for (int a = 0; a < 20; ++a) {
      ASSERT_GE(m.elements(e, a), 0);
      ASSERT_LT(m.elements(e, a), m.node_count());
      distinct.insert(m.elements(e, a));
      ++used[m.elements(e, a)];
    }
    EXPECT_EQ(distinct.size(), 20u);
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  const std::set<int> first(m.first_section.data(), m.first_section.data() + m.first_section.size());
  const Eigen::Index closing = (layers - 1) * s.quad_count();
  for (int a : {4, 5, 6, 7, 16, 17, 18, 19}) EXPECT_TRUE(first.count(m.elements(closing, a))) << a;
  EXPECT_NEAR(m.element_coordinates(closing)(4, 0), 0.5 * g.length, 1e-12);
  EXPECT_NEAR(m.element_coordinates(closing)(10, 0), 0.5 * (x[layers - 1] + x[layers]), 1e-12);
  // No two nodes share a position (x taken modulo L).
  std::set<std::array<double, 3>> positions;
  for (Eigen::Index i = 0; i < m.node_count(); ++i)
    positions.insert({std::remainder(m.nodes(i, 0), g.length), m.nodes(i, 1), m.nodes(i, 2)});
  EXPECT_EQ(static_cast<Eigen::Index>(positions.size()), m.node_count());
}

TEST(RailMesh, NodeSets) {
  const rm::SectionMesh& s = coarse_section();
  const rm::GradingOptions g = short_rail();
  rm::RailMesh m = rm::extrude(s, rm::graded_stations(g), true);
  EXPECT_EQ(m.nodes.row(m.contact_node), Eigen::RowVector3d(0.0, 0.0, uic60().crown_top().y()));
  EXPECT_NEAR(m.nodes(m.contact_node, 2), 0.172, 1e-15);
  for (Eigen::Index k = 0; k < m.section_x0.size(); ++k) {
    EXPECT_EQ(m.nodes(m.section_x0[k], 0), 0.0);
    EXPECT_EQ(m.nodes(m.section_x0[k], 1), s.nodes(k, 0));
  }
  // Foot bottom: on z = 0, outward normal −z, total area b_f L with b_f = 146 mm.
  EXPECT_NEAR(m.foot_width, 0.146, 1e-12);
  double area = 0.0;
  const Eigen::Index per_layer = m.foot_faces.rows() / m.layer_count();
  for (Eigen::Index f = 0; f < m.foot_faces.rows(); ++f) {
    for (int a = 0; a < 8; ++a) EXPECT_EQ(m.nodes(m.foot_faces(f, a), 2), 0.0);
    Eigen::Vector3d p[4];
    for (int a = 0; a < 4; ++a) p[a] = m.nodes.row(m.foot_faces(f, a)).transpose();
    if (f >= m.foot_faces.rows() - per_layer) {  // the closing layer ends on the seam at −L/2
      p[2].x() += g.length;
      p[3].x() += g.length;
    }
    const Eigen::Vector3d normal = (p[1] - p[0]).cross(p[3] - p[0]);
    EXPECT_LT(normal.z(), 0.0);
    area += 0.5 * ((p[1] - p[0]).cross(p[2] - p[0]).norm() + (p[2] - p[0]).cross(p[3] - p[0]).norm());
    // The face belongs to its element.
    const auto el = m.elements.row(m.foot_face_elements[f]);
    for (int a = 0; a < 8; ++a) EXPECT_TRUE((el.array() == m.foot_faces(f, a)).any());
  }
  EXPECT_NEAR(area, 0.146 * g.length, 1e-12);
  // Output nodes: nearest node, x = +L/2 wraps onto the seam at −L/2.
  const std::vector<double> d =
      rm::select_output_nodes(m, {{0.0, 0.0, 0.172}, {2.0, 0.0, 0.0}, {0.31, 0.0, 0.0}});
  EXPECT_EQ(m.output_nodes[0], m.contact_node);
  EXPECT_EQ(m.nodes(m.output_nodes[1], 0), -2.0);
  EXPECT_EQ(d[1], 0.0);
  EXPECT_GT(d[2], 0.0);
}

TEST(RailMesh, FreeSegment) {
  const rm::SectionMesh& s = coarse_section();
  rm::GradingOptions g = short_rail();
  g.graded_fraction = 0.0;
  g.h_outer = 0.5;
  const rm::RailMesh m = rm::extrude(s, rm::graded_stations(g), false);
  const Eigen::Index layers = m.layer_count();
  EXPECT_EQ(m.node_count(), (layers + 1) * s.node_count() + layers * s.corner_count);
  EXPECT_NE(m.first_section, m.last_section);
  EXPECT_EQ(m.nodes(m.last_section[0], 0), 2.0);
  // Open at both ends: the end sections' quads are faces of one element.
  EXPECT_EQ(static_cast<Eigen::Index>(open_faces(m).size()),
            layers * s.boundary_edges.rows() + 2 * s.quad_count());
  EXPECT_NEAR(rm::check_quality(m).volume, rm::section_properties(s).area * g.length, 1e-10);
}

TEST(RailMesh, ArtifactAndMshRoundTrip) {
  const rm::SectionMesh& s = coarse_section();
  rm::RailMesh m = rm::extrude(s, rm::graded_stations(short_rail()), true);
  rm::select_output_nodes(m, {{0.5, 0.0, 0.172}});
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rail_mesh_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const rm::RailMeshReport report{"UIC60", rm::section_properties(s), rm::check_quality(m)};
  {
    railmodal::io::ArtifactWriter w(dir / "rail.mesh.h5", rm::kRailMeshSchema, rm::kRailMeshSchemaVersion,
                                    "mesh-rail", nlohmann::json::object(), {},
                                    railmodal::io::Overwrite::replace);
    rm::write_rail_mesh(m, report, w);
    w.commit();
  }
  const rm::RailMesh back = rm::read_rail_mesh(dir / "rail.mesh.h5");
  EXPECT_EQ(back.nodes, m.nodes);
  EXPECT_EQ(back.elements, m.elements);
  EXPECT_EQ(back.foot_faces, m.foot_faces);
  EXPECT_EQ(back.output_nodes, m.output_nodes);
  EXPECT_EQ(back.contact_node, m.contact_node);
  EXPECT_EQ(back.section.quads, s.quads);
  EXPECT_TRUE(back.cyclic);
  EXPECT_EQ(back.element_coordinates(m.element_count() - 1), m.element_coordinates(m.element_count() - 1));

  // The .msh opens in gmsh with the same number of hexahedra, none longer than its layer (the seam
  // section is written twice, so no element spans the whole length).
  rm::write_rail_msh(m, dir / "rail.msh");
  {
    rm::GmshSession session;
    gmsh::open((dir / "rail.msh").string());
    std::vector<std::size_t> tags, nodes;
    gmsh::model::mesh::getElementsByType(17, tags, nodes);
    EXPECT_EQ(static_cast<Eigen::Index>(tags.size()), m.element_count());
    double longest = 0.0;
    for (std::size_t e = 0; e < tags.size(); ++e) {
      double lo = 1e9, hi = -1e9;
      for (int a = 0; a < 20; ++a) {
        std::vector<double> xyz, uvw;
        gmsh::model::mesh::getNode(nodes[20 * e + a], xyz, uvw);
        lo = std::min(lo, xyz[0]);
        hi = std::max(hi, xyz[0]);
      }
      longest = std::max(longest, hi - lo);
    }
    EXPECT_NEAR(longest, rm::check_quality(m).max_element_length, 1e-12);
    gmsh::model::remove();
  }
  std::filesystem::remove_all(dir);
}
