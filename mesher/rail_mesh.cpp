// Graded extrusion of a section mesh into the 3D rail (see rail_mesh.hpp).
#include "mesher/rail_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "common/error.hpp"

namespace railmodal::mesher {

namespace {

void check_grading(const GradingOptions& o) {
  auto fail = [](const std::string& what) { throw InputError("grading: " + what); };
  if (!(o.length > 0.0)) fail("length L must be positive");
  if (!(o.h0 > 0.0)) fail("h0 (the central element length) must be positive");
  if (!(o.graded_fraction >= 0.0 && o.graded_fraction <= 1.0)) fail("graded fraction must lie in [0, 1]");
  if (!(o.h_outer >= o.h0)) fail("the outer element length must be at least h0");
  if (o.h_outer > 0.5 * o.length) fail("the outer element length must not exceed L/2");
}

// Element lengths from x = 0 out to x = L/2: an arithmetic progression h0, h0 + Δ, ... over the graded
// part a = fraction · L/2 (n1 elements summing exactly to a, ending near h_outer), then n2 equal elements.
std::vector<double> half_lengths(const GradingOptions& o) {
  const double half = 0.5 * o.length, graded = o.graded_fraction * half, uniform = half - graded;
  std::vector<double> h;
  if (graded > 0.0) {
    // n1 (h0 + h_last)/2 = a with h_last ≈ h_outer; at most a/h0 elements so that Δ >= 0.
    const int n1 = std::clamp(static_cast<int>(std::lround(2.0 * graded / (o.h0 + o.h_outer))), 1,
                              std::max(1, static_cast<int>(std::floor(graded / o.h0 * (1 + 1e-12)))));
    const double delta = n1 > 1 ? 2.0 * (graded - n1 * o.h0) / (double(n1) * (n1 - 1)) : 0.0;
    for (int k = 0; k < n1; ++k) h.push_back(n1 > 1 ? o.h0 + k * delta : graded);
  }
  if (uniform > 1e-12 * half) {
    const int n2 = std::max(1, static_cast<int>(std::lround(uniform / o.h_outer)));
    h.insert(h.end(), n2, uniform / n2);
  }
  return h;
}

// Node index helpers for the layer-by-layer numbering.
struct Numbering {
  int section_nodes = 0;  // n_s
  int corners = 0;        // n_c
  int layers = 0;
  bool cyclic = true;
  int per_layer() const { return section_nodes + corners; }
  int station_count() const { return cyclic ? layers : layers + 1; }
  // Section node s at station i (a cyclic mesh's station `layers` is station 0).
  int at_station(int i, int s) const { return (cyclic && i == layers ? 0 : i) * per_layer() + s; }
  // Mid-length node of section corner c between stations i and i + 1.
  int mid_length(int i, int c) const { return i * per_layer() + section_nodes + c; }
};

// Hexahedron nodes from section quad q between stations i and i + 1 (gmsh type 17 order).
std::array<int, 20> hex_nodes(const Numbering& n, const SectionMesh& s, Eigen::Index q, int i) {
  auto start = [&](int a) { return n.at_station(i, s.quads(q, a)); };
  auto end = [&](int a) { return n.at_station(i + 1, s.quads(q, a)); };
  auto mid = [&](int a) { return n.mid_length(i, s.quads(q, a)); };
  return {start(0), start(1), start(2), start(3), end(0), end(1), end(2), end(3), start(4), start(7),
          mid(0),   start(5), mid(1),   start(6), mid(2), mid(3), end(4), end(7), end(5),   end(6)};
}

// The quad holding each outline edge (corner a followed by corner b in its counter-clockwise order).
std::vector<Eigen::Index> boundary_edge_quads(const SectionMesh& s) {
  std::map<std::pair<int, int>, Eigen::Index> owner;
  for (Eigen::Index q = 0; q < s.quad_count(); ++q)
    for (int k = 0; k < 4; ++k) owner[{s.quads(q, k), s.quads(q, (k + 1) % 4)}] = q;
  std::vector<Eigen::Index> out;
  for (Eigen::Index k = 0; k < s.boundary_edges.rows(); ++k)
    out.push_back(owner.at({s.boundary_edges(k, 0), s.boundary_edges(k, 2)}));
  return out;
}

void fill_foot_faces(RailMesh& m, const Numbering& n) {
  const std::vector<int> edges = foot_bottom_edges(m.section);
  const std::vector<Eigen::Index> quads = boundary_edge_quads(m.section);
  m.foot_faces.resize(static_cast<Eigen::Index>(edges.size()) * n.layers, 8);
  m.foot_face_elements.resize(m.foot_faces.rows());
  m.foot_width = 0.0;
  Eigen::Index f = 0;
  for (int i = 0; i < n.layers; ++i) {
    for (int k : edges) {
      const int a = m.section.boundary_edges(k, 0), mid = m.section.boundary_edges(k, 1),
                b = m.section.boundary_edges(k, 2);
      // a -> b runs counter-clockwise round the section, so (a, b, b', a') has the outward normal.
      m.foot_faces.row(f) << n.at_station(i, a), n.at_station(i, b), n.at_station(i + 1, b),
          n.at_station(i + 1, a), n.at_station(i, mid), n.mid_length(i, b), n.at_station(i + 1, mid),
          n.mid_length(i, a);
      m.foot_face_elements[f] = static_cast<int>(i * m.section.quad_count() + quads[k]);
      ++f;
    }
  }
  for (int k : edges)
    m.foot_width += (m.section.nodes.row(m.section.boundary_edges(k, 2)) -
                     m.section.nodes.row(m.section.boundary_edges(k, 0)))
                        .norm();
}

}  // namespace

Eigen::VectorXd graded_stations(const GradingOptions& options) {
  check_grading(options);
  const std::vector<double> h = half_lengths(options);
  const Eigen::Index n = static_cast<Eigen::Index>(h.size());
  Eigen::VectorXd x(2 * n + 1);
  x[n] = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    x[n + k + 1] = x[n + k] + h[k];
    x[n - k - 1] = -x[n + k + 1];
  }
  // The outermost station is exactly ±L/2 (the sum carries rounding).
  x[0] = -0.5 * options.length;
  x[2 * n] = 0.5 * options.length;
  return x;
}

RailMesh extrude(const SectionMesh& section, const Eigen::VectorXd& stations, bool cyclic) {
  if (stations.size() < 2 ||
      !(stations.tail(stations.size() - 1).array() > stations.head(stations.size() - 1).array()).all())
    throw InputError("extrusion: the stations must increase along x");
  RailMesh m;
  m.section = section;
  m.stations = stations;
  m.cyclic = cyclic;
  m.length = stations[stations.size() - 1] - stations[0];
  Numbering n;
  n.section_nodes = static_cast<int>(section.node_count());
  n.corners = section.corner_count;
  n.layers = static_cast<int>(stations.size() - 1);
  n.cyclic = cyclic;
  if (cyclic && n.layers < 2) throw InputError("extrusion: a cyclic mesh needs at least two layers");

  // 1. Nodes: the section at each station, then the corners at mid-length.
  const int node_count = (cyclic ? n.layers : n.layers + 1) * n.per_layer() - (cyclic ? 0 : n.corners);
  m.nodes.resize(node_count, 3);
  for (int i = 0; i < n.station_count(); ++i) {
    for (int s = 0; s < n.section_nodes; ++s)
      m.nodes.row(n.at_station(i, s)) << stations[i], section.nodes(s, 0), section.nodes(s, 1);
    if (i == n.layers) continue;
    const double x_mid = 0.5 * (stations[i] + stations[i + 1]);
    for (int c = 0; c < n.corners; ++c)
      m.nodes.row(n.mid_length(i, c)) << x_mid, section.nodes(c, 0), section.nodes(c, 1);
  }

  // 2. Elements, layer by layer.
  const Eigen::Index nq = section.quad_count();
  m.elements.resize(n.layers * nq, 20);
  m.element_layer.resize(n.layers * nq);
  m.element_quad.resize(n.layers * nq);
  for (int i = 0; i < n.layers; ++i) {
    for (Eigen::Index q = 0; q < nq; ++q) {
      const Eigen::Index e = i * nq + q;
      const std::array<int, 20> hex = hex_nodes(n, section, q, i);
      for (int a = 0; a < 20; ++a) m.elements(e, a) = hex[a];
      m.element_layer[e] = i;
      m.element_quad[e] = static_cast<int>(q);
    }
  }

  // 3. Node sets: the contact section and node, the end sections, the foot bottom.
  const Eigen::Index centre = std::min_element(stations.data(), stations.data() + stations.size(),
                                               [](double a, double b) { return std::abs(a) < std::abs(b); }) -
                              stations.data();
  if (stations[centre] != 0.0) throw InputError("extrusion: no station at x = 0 (the contact section)");
  m.section_x0.resize(n.section_nodes);
  m.first_section.resize(n.section_nodes);
  m.last_section.resize(n.section_nodes);
  for (int s = 0; s < n.section_nodes; ++s) {
    m.section_x0[s] = n.at_station(static_cast<int>(centre), s);
    m.first_section[s] = n.at_station(0, s);
    m.last_section[s] = n.at_station(n.layers, s);
  }
  m.contact_node = m.section_x0[section.contact_node];
  fill_foot_faces(m, n);
  return m;
}

Eigen::Matrix<double, 20, 3> RailMesh::element_coordinates(Eigen::Index element) const {
  Eigen::Matrix<double, 20, 3> x;
  for (int a = 0; a < 20; ++a) x.row(a) = nodes.row(elements(element, a));
  if (cyclic && element_layer[element] == layer_count() - 1) {
    // The closing layer ends on the seam: its end-face nodes (4–7, 16–19) are the start section's.
    for (int a : {4, 5, 6, 7, 16, 17, 18, 19}) x(a, 0) += length;
  }
  return x;
}

std::vector<double> select_output_nodes(RailMesh& mesh, const std::vector<Eigen::Vector3d>& points) {
  mesh.output_nodes.resize(static_cast<Eigen::Index>(points.size()));
  std::vector<double> distance;
  for (size_t k = 0; k < points.size(); ++k) {
    Eigen::Index best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < mesh.node_count(); ++i) {
      Eigen::Vector3d d = mesh.nodes.row(i).transpose() - points[k];
      if (mesh.cyclic) d.x() = std::remainder(d.x(), mesh.length);  // x = +L/2 is the seam at −L/2
      if (d.squaredNorm() < best_d2) {
        best_d2 = d.squaredNorm();
        best = i;
      }
    }
    mesh.output_nodes[static_cast<Eigen::Index>(k)] = static_cast<int>(best);
    distance.push_back(std::sqrt(best_d2));
  }
  return distance;
}

}  // namespace railmodal::mesher
