// railmodal.wheelset_mesh artifacts (docs/artifacts.md) and the mesh's viewer files: gmsh .msh, VTK .vtu.
#include "mesher/wheelset_mesh_io.hpp"

#include <gmsh.h>

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "mesher/mesh_dataset_reader.hpp"
#include "mesher/section_mesh.hpp"

namespace railmodal::mesher {

namespace {

constexpr int kGmshHex20 = 17, kGmshWedge15 = 18, kGmshQuad8 = 16, kGmshPoint = 15;
constexpr const char* kSide[2] = {"left", "right"};

void write_mass(io::ArtifactWriter& w, const std::string& prefix, const MassProperties& p) {
  w.set_attribute("", prefix + "volume", p.volume);
  w.set_attribute("", prefix + "mass", p.mass);
  w.set_attribute("", prefix + "polar_moment", p.polar_moment);
  w.set_attribute("", prefix + "diametral_moment", p.diametral_moment);
}

// The section's outline: the quadrilateral edges (corner, mid-side node, corner) used by one quadrilateral.
EdgeConnectivity outline_edges(const SectionMesh& s) {
  std::map<std::pair<int, int>, std::pair<int, Eigen::Vector3i>> edges;  // sorted corners -> uses, edge
  for (Eigen::Index q = 0; q < s.quad_count(); ++q)
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3i e(s.quads(q, k), s.quads(q, 4 + k), s.quads(q, (k + 1) % 4));
      auto& entry = edges[std::minmax(e[0], e[2])];
      ++entry.first;
      entry.second = e;
    }
  std::vector<Eigen::Vector3i> outline;
  for (const auto& [corners, use] : edges)
    if (use.first == 1) outline.push_back(use.second);
  EdgeConnectivity out(static_cast<Eigen::Index>(outline.size()), 3);
  for (std::size_t k = 0; k < outline.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = outline[k];
  return out;
}

}  // namespace

void write_wheelset_mesh(const WheelsetMesh& m, const WheelsetDescription& d, const WheelsetMeshReport& r,
                         io::ArtifactWriter& w) {
  w.write("nodes/xyz", m.nodes, "m");
  w.write("nodes/section_node", m.node_section, "index");
  write_index_table(w, "elements/hex20/nodes", flattened_table(m.hexahedra), 20);
  w.write("elements/hex20/layer", m.hex_layer, "index");
  w.write("elements/hex20/section_quad", m.hex_quad, "index");
  write_index_table(w, "elements/wedge15/nodes", flattened_table(m.wedges), 15);
  w.write("elements/wedge15/layer", m.wedge_layer, "index");
  w.write("elements/wedge15/section_quad", m.wedge_quad, "index");
  w.write("stations/theta", m.stations, "rad");
  w.write("section/nodes", m.meridian.mesh.nodes, "m");
  write_index_table(w, "section/quads", flattened_table(m.meridian.mesh.quads), 8);
  w.set_attribute("section/nodes", "corner_count", static_cast<long long>(m.meridian.mesh.corner_count));
  w.write("node_sets/contact", Eigen::VectorXi(Eigen::Vector2i(m.contact_nodes[0], m.contact_nodes[1])),
          "index");
  for (int s : {0, 1}) {
    const std::string side = kSide[s];
    w.write("node_sets/journal_" + side, m.journal_nodes[s], "index");
    w.write("node_sets/tread_" + side, m.tread_nodes[s], "index");
    write_index_table(w, "faces/journal_" + side + "/nodes", flattened_table(m.journal_faces[s]), 8);
    w.write("faces/journal_" + side + "/element", m.journal_face_elements[s], "index");
    write_index_table(w, "faces/tread_" + side + "/nodes", flattened_table(m.tread_faces[s]), 8);
    w.write("faces/tread_" + side + "/element", m.tread_face_elements[s], "index");
  }
  w.set_attribute("", "wheelset", d.name);
  w.set_attribute("", "wheel_profile", d.profile.name);
  w.set_attribute("", "taping_line_radius", d.profile.taping_line_radius);
  w.set_attribute("", "taping_line_y", d.taping_line_y());
  w.set_attribute("", "density", d.density);
  std::string assumed;
  for (const std::string& a : d.assumed) assumed += (assumed.empty() ? "" : ",") + a;
  w.set_attribute("", "assumed_dimensions", assumed);
  w.set_attribute("", "hex20_count", static_cast<long long>(m.hexahedra.rows()));
  w.set_attribute("", "wedge15_count", static_cast<long long>(m.wedges.rows()));
  w.set_attribute("", "element_count", static_cast<long long>(m.element_count()));
  w.set_attribute("", "node_count", static_cast<long long>(m.node_count()));
  w.set_attribute("", "dof_count", static_cast<long long>(m.dof_count()));
  w.set_attribute("", "layer_count", static_cast<long long>(m.layer_count()));
  w.set_attribute("", "section_quad_count", static_cast<long long>(m.meridian.mesh.quad_count()));
  w.set_attribute("", "min_scaled_jacobian", r.quality.min_scaled_jacobian);
  w.set_attribute("", "min_angle_step", r.quality.min_angle_step);
  w.set_attribute("", "max_angle_step", r.quality.max_angle_step);
  write_mass(w, "exact_", r.exact);
  write_mass(w, "section_", r.section);
  write_mass(w, "fe_", r.fe);
}

namespace {

// The wheelset's own nodes are the points of its viewer files (the mesh is spatial, nothing is copied).
Eigen::VectorXi every_node(const WheelsetMesh& m) {
  return Eigen::VectorXi::LinSpaced(m.node_count(), 0, static_cast<int>(m.node_count()) - 1);
}

// Adds the mesh to the current gmsh model: nodes, elements (hexahedra, then wedges), physical groups.
void add_wheelset_mesh(const WheelsetMesh& m) {
  namespace model = gmsh::model;
  const int volume = model::addDiscreteEntity(3);
  model::mesh::addNodes(3, volume, consecutive_tags(1, static_cast<std::size_t>(m.nodes.rows())),
                        std::vector<double>(m.nodes.data(), m.nodes.data() + m.nodes.size()));
  std::size_t next = 1;
  model::mesh::addElementsByType(volume, kGmshHex20, consecutive_tags(next, m.hexahedra.rows()),
                                 gmsh_node_tags(m.hexahedra));
  next += m.hexahedra.rows();
  model::mesh::addElementsByType(volume, kGmshWedge15, consecutive_tags(next, m.wedges.rows()),
                                 gmsh_node_tags(m.wedges));
  next += m.wedges.rows();
  model::setPhysicalName(3, model::addPhysicalGroup(3, {volume}), "wheelset");
  for (int s : {0, 1}) {
    for (const auto& [name, faces] :
         {std::pair<std::string, const Quad8Faces*>{"journal_", &m.journal_faces[s]},
          {"tread_", &m.tread_faces[s]}}) {
      const int surface = model::addDiscreteEntity(2);
      model::mesh::addElementsByType(surface, kGmshQuad8, consecutive_tags(next, faces->rows()),
                                     gmsh_node_tags(*faces));
      next += faces->rows();
      model::setPhysicalName(2, model::addPhysicalGroup(2, {surface}), name + kSide[s]);
    }
    const int point = model::addDiscreteEntity(0);
    model::mesh::addElementsByType(point, kGmshPoint, {next++},
                                   {static_cast<std::size_t>(m.contact_nodes[s]) + 1});
    model::setPhysicalName(0, model::addPhysicalGroup(0, {point}), std::string("contact_") + kSide[s]);
  }
}

// VTK_QUADRATIC_WEDGE node a is gmsh type 18 node kVtkWedge15FromGmsh[a]. VTK's corners 0–2 form the
// triangle whose normal (right-hand rule) points away from the triangle 3–5 (vtkWedge), gmsh's corners 0–2
// one whose normal points toward it: VTK's corners 0–5 are gmsh's 0, 2, 1, 3, 5, 4, so the cells keep
// their orientation. Then VTK's mid-edge nodes on its edges 0–1, 1–2, 2–0, 3–4, 4–5, 5–3, 0–3, 1–4, 2–5,
// i.e. gmsh's edges 0–2 (node 7), 2–1 (9), 1–0 (6), 3–5 (13), 5–4 (14), 4–3 (12), 0–3 (8), 2–5 (11),
// 1–4 (10) (mesher/wedge15_element.hpp).
constexpr std::array<int, 15> kVtkWedge15FromGmsh = {0, 2, 1, 3, 5, 4, 7, 9, 6, 13, 14, 12, 8, 11, 10};

}  // namespace

void write_wheelset_msh(const WheelsetMesh& m, const std::filesystem::path& path,
                        const NodalVectorFields& fields) {
  require_fields_of(m.node_count(), fields, fields.times.size(), "write_wheelset_msh");
  // The tools check the destination (and --overwrite) before meshing.
  write_msh(path, "railmodal_wheelset", every_node(m), fields, [&] { add_wheelset_mesh(m); });
}

void write_wheelset_vtu(const WheelsetMesh& m, const std::filesystem::path& path,
                        const NodalVectorFields& fields) {
  require_fields_of(m.node_count(), fields, static_cast<Eigen::Index>(fields.names.size()),
                    "write_wheelset_vtu");
  const VtkGrid grid = wheelset_vtk_grid(m);
  // The tools check the destination (and --overwrite) before meshing.
  write_vtu(path, grid.points, grid.source, grid.cells, fields);
}

VtkGrid wheelset_vtk_grid(const WheelsetMesh& m) {
  return {m.nodes,
          every_node(m),
          {vtk_cells(kVtkQuadraticHexahedron, m.hexahedra, kVtkHex20FromGmsh),
           vtk_cells(kVtkQuadraticWedge, m.wedges, kVtkWedge15FromGmsh)}};
}

StoredWheelsetMesh read_wheelset_mesh(const std::filesystem::path& path) {
  const io::ArtifactReader file(path, kWheelsetMeshSchema, kWheelsetMeshSchemaVersion,
                                kWheelsetMeshSchemaVersion);
  const MeshDatasetReader r{file};
  StoredWheelsetMesh stored;
  WheelsetMesh& m = stored.mesh;
  m.nodes = file.read_matrix("nodes/xyz", -1, 3);
  const Eigen::Index n = m.nodes.rows();
  SectionMesh& s = m.meridian.mesh;
  s.nodes = file.read_matrix("section/nodes", -1, 2);
  s.quads = r.table<8>("section/quads", s.nodes.rows());
  const auto corners = file.numeric_attribute("section/nodes", "corner_count");
  if (!corners) r.fail("section/nodes", "missing attribute 'corner_count'");
  s.corner_count = static_cast<int>(*corners);
  s.boundary_edges = outline_edges(s);
  m.meridian.on_axis.resize(static_cast<std::size_t>(s.node_count()));
  for (Eigen::Index i = 0; i < s.node_count(); ++i) m.meridian.on_axis[i] = s.nodes(i, 0) == 0.0;
  m.node_section = r.indices("nodes/section_node", n, s.node_count());
  m.stations = file.read_vector("stations/theta");
  if (m.stations.size() < 2) r.fail("stations/theta", "fewer than two stations");
  const Eigen::Index layers = m.layer_count();
  m.hexahedra = r.table<20>("elements/hex20/nodes", n);
  m.hex_layer = r.indices("elements/hex20/layer", m.hexahedra.rows(), layers);
  m.hex_quad = r.indices("elements/hex20/section_quad", m.hexahedra.rows(), s.quad_count());
  m.wedges = r.table<15>("elements/wedge15/nodes", n);
  m.wedge_layer = r.indices("elements/wedge15/layer", m.wedges.rows(), layers);
  m.wedge_quad = r.indices("elements/wedge15/section_quad", m.wedges.rows(), s.quad_count());
  const Eigen::VectorXi contact = r.indices("node_sets/contact", 2, n);
  m.contact_nodes = {contact[0], contact[1]};
  for (int side : {0, 1}) {
    const std::string name = kSide[side];
    m.journal_nodes[side] = r.indices("node_sets/journal_" + name, -1, n);
    m.tread_nodes[side] = r.indices("node_sets/tread_" + name, -1, n);
    m.journal_faces[side] = r.table<8>("faces/journal_" + name + "/nodes", n);
    m.journal_face_elements[side] =
        r.indices("faces/journal_" + name + "/element", m.journal_faces[side].rows(), m.hexahedra.rows());
    m.tread_faces[side] = r.table<8>("faces/tread_" + name + "/nodes", n);
    m.tread_face_elements[side] =
        r.indices("faces/tread_" + name + "/element", m.tread_faces[side].rows(), m.hexahedra.rows());
  }
  stored.density = r.attribute("density");
  stored.taping_line_radius = r.attribute("taping_line_radius");
  if (!(stored.density > 0.0 && std::isfinite(stored.density)))
    throw InputError("file '" + path.string() + "': root attribute 'density' must be positive");
  for (int side : {0, 1}) {
    const Eigen::RowVector3d c = m.nodes.row(m.contact_nodes[side]);
    if (!(std::abs(c.x()) <= 1e-9 && std::abs(c.z() + stored.taping_line_radius) <= 1e-9))
      r.fail("node_sets/contact", "contact node " + std::to_string(m.contact_nodes[side]) +
                                      " is not at x = 0, z = -r0 (root attribute taping_line_radius)");
  }
  validate_wheelset_mesh(m, "file '" + path.string() + "'");
  return stored;
}

}  // namespace railmodal::mesher
