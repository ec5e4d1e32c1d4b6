// railmodal.rail_mesh artifacts (docs/artifacts.md) and gmsh .msh export of the rail mesh.
#include "mesher/rail_mesh_io.hpp"

#include <gmsh.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"

namespace railmodal::mesher {

namespace {

constexpr int kGmshHex20 = 17, kGmshQuad8 = 16, kGmshPoint = 15;

// Connectivity tables are written flattened row by row (the artifact layer writes integer vectors only);
// h5py: f["elements/nodes"][:].reshape(-1, 20).
template <class Table>
Eigen::VectorXi flattened(const Table& table) {
  return Eigen::Map<const Eigen::VectorXi>(table.data(), table.size());
}

void write_table(io::ArtifactWriter& w, const std::string& name, const Eigen::VectorXi& flat,
                 long long width) {
  w.write(name, flat, "index");
  w.set_attribute(name, "row_length", width);
}

void write_report(io::ArtifactWriter& w, const RailMesh& m, const RailMeshReport& r) {
  w.set_attribute("", "profile", r.profile_name);
  w.set_attribute("", "length", m.length);
  w.set_attribute("", "cyclic", static_cast<long long>(m.cyclic ? 1 : 0));
  w.set_attribute("", "foot_width", m.foot_width);
  w.set_attribute("", "element_count", static_cast<long long>(m.element_count()));
  w.set_attribute("", "node_count", static_cast<long long>(m.node_count()));
  w.set_attribute("", "dof_count", static_cast<long long>(m.dof_count()));
  w.set_attribute("", "layer_count", static_cast<long long>(m.layer_count()));
  w.set_attribute("", "section_quad_count", static_cast<long long>(m.section.quad_count()));
  w.set_attribute("", "section_straightened_edges", static_cast<long long>(m.section.straightened_edges));
  w.set_attribute("", "min_element_length_x", r.quality.min_element_length);
  w.set_attribute("", "max_element_length_x", r.quality.max_element_length);
  w.set_attribute("", "min_scaled_jacobian", r.quality.min_scaled_jacobian);
  w.set_attribute("", "volume", r.quality.volume);
  w.set_attribute("", "section_area", r.section.area);
  w.set_attribute("", "section_centroid_y", r.section.centroid.x());
  w.set_attribute("", "section_centroid_z", r.section.centroid.y());
  w.set_attribute("", "section_I_yy", r.section.I_yy);
  w.set_attribute("", "section_I_zz", r.section.I_zz);
  w.set_attribute("", "section_I_yz", r.section.I_yz);
  w.set_attribute("", "section_torsion_constant", r.section.torsion_constant);
}

// ---------------------------------------------------------------- reading

struct Reader {
  const io::ArtifactReader& file;
  [[noreturn]] void fail(const std::string& dataset, const std::string& problem) const {
    throw InputError("file '" + file.path().string() + "', dataset '" + dataset + "': " + problem);
  }
  Eigen::VectorXi indices(const std::string& dataset, Eigen::Index size, Eigen::Index bound) const {
    const Eigen::VectorXi v = file.read_index_vector(dataset, size);
    if (v.size() > 0 && (v.minCoeff() < 0 || v.maxCoeff() >= bound))
      fail(dataset, "index out of range [0, " + std::to_string(bound) + ")");
    return v;
  }
  template <int Width>
  Eigen::Matrix<int, Eigen::Dynamic, Width, Eigen::RowMajor> table(const std::string& dataset,
                                                                   Eigen::Index bound) const {
    const Eigen::VectorXi flat = indices(dataset, -1, bound);
    if (flat.size() % Width != 0) fail(dataset, "length is not a multiple of " + std::to_string(Width));
    return Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, Width, Eigen::RowMajor>>(
        flat.data(), flat.size() / Width, Width);
  }
  double attribute(const std::string& key) const {
    const auto v = file.numeric_attribute("", key);
    if (!v) throw InputError("file '" + file.path().string() + "': missing root attribute '" + key + "'");
    return *v;
  }
};

// The assembler sums the layers of one colour in parallel on the premise that an element touches only the
// two stations of its layer; a file that breaks it is rejected here instead of being assembled with races.
void require_elements_within_layers(const RailMesh& m, const Reader& r) {
  const double tolerance = 1e-9 * m.length;
  for (Eigen::Index e = 0; e < m.elements.rows(); ++e) {
    const Eigen::Index layer = m.element_layer[e];
    const double start = m.stations[layer], end = m.stations[layer + 1];
    for (Eigen::Index a = 0; a < m.elements.cols(); ++a) {
      double x = m.nodes(m.elements(e, a), 0);
      if (m.cyclic && x < start - tolerance) x += m.length;  // the closing layer ends on the seam at -L/2
      if (x < start - tolerance || x > end + tolerance)
        r.fail("elements/layer", "element " + std::to_string(e) + " has a node outside its layer " +
                                     std::to_string(layer) + " [" + std::to_string(start) + ", " +
                                     std::to_string(end) + "] m");
    }
  }
}

}  // namespace

void write_rail_mesh(const RailMesh& m, const RailMeshReport& report, io::ArtifactWriter& w) {
  w.write("nodes/xyz", m.nodes, "m");
  write_table(w, "elements/nodes", flattened(m.elements), 20);
  w.write("elements/layer", m.element_layer, "index");
  w.write("elements/section_quad", m.element_quad, "index");
  w.write("stations/x", m.stations, "m");
  w.write("section/nodes", m.section.nodes, "m");
  write_table(w, "section/quads", flattened(m.section.quads), 8);
  w.set_attribute("section/nodes", "corner_count", static_cast<long long>(m.section.corner_count));
  w.write("node_sets/contact", Eigen::VectorXi(Eigen::VectorXi::Constant(1, m.contact_node)), "index");
  w.write("node_sets/section_x0", m.section_x0, "index");
  w.write("node_sets/first_section", m.first_section, "index");
  w.write("node_sets/last_section", m.last_section, "index");
  w.write("node_sets/output", m.output_nodes, "index");
  write_table(w, "faces/foot_bottom/nodes", flattened(m.foot_faces), 8);
  w.write("faces/foot_bottom/element", m.foot_face_elements, "index");
  write_report(w, m, report);
}

RailMesh read_rail_mesh(const std::filesystem::path& path) {
  const io::ArtifactReader file(path, kRailMeshSchema, kRailMeshSchemaVersion, kRailMeshSchemaVersion);
  const Reader r{file};
  RailMesh m;
  m.nodes = file.read_matrix("nodes/xyz", -1, 3);
  const Eigen::Index n = m.nodes.rows();
  m.elements = r.table<20>("elements/nodes", n);
  const Eigen::Index ne = m.elements.rows();
  m.stations = file.read_vector("stations/x");
  m.element_layer = r.indices("elements/layer", ne, std::max<Eigen::Index>(m.stations.size() - 1, 0));
  m.section.nodes = file.read_matrix("section/nodes", -1, 2);
  m.section.quads = r.table<8>("section/quads", m.section.nodes.rows());
  m.element_quad = r.indices("elements/section_quad", ne, m.section.quads.rows());
  const auto corners = file.numeric_attribute("section/nodes", "corner_count");
  if (!corners) r.fail("section/nodes", "missing attribute 'corner_count'");
  m.section.corner_count = static_cast<int>(*corners);
  m.contact_node = r.indices("node_sets/contact", 1, n)[0];
  const Eigen::Index ns = m.section.nodes.rows();
  m.section_x0 = r.indices("node_sets/section_x0", ns, n);
  m.first_section = r.indices("node_sets/first_section", ns, n);
  m.last_section = r.indices("node_sets/last_section", ns, n);
  m.output_nodes = r.indices("node_sets/output", -1, n);
  m.foot_faces = r.table<8>("faces/foot_bottom/nodes", n);
  m.foot_face_elements = r.indices("faces/foot_bottom/element", m.foot_faces.rows(), ne);
  m.length = r.attribute("length");
  m.cyclic = r.attribute("cyclic") != 0.0;
  m.foot_width = r.attribute("foot_width");
  if (m.stations.size() < 2 ||
      std::abs(m.stations[m.stations.size() - 1] - m.stations[0] - m.length) > 1e-9 * m.length)
    r.fail("stations/x", "does not span the length L");
  require_elements_within_layers(m, r);
  return m;
}

void write_rail_msh(const RailMesh& m, const std::filesystem::path& path) {
  // Node tags: 1 + index; a cyclic mesh's seam gets a second copy at +L/2 (tags after the last node).
  const std::size_t n = static_cast<std::size_t>(m.node_count());
  std::vector<std::size_t> seam_copy(n, 0);
  std::vector<std::size_t> node_tags;
  std::vector<double> coords;
  for (std::size_t i = 0; i < n; ++i) {
    node_tags.push_back(i + 1);
    for (int c = 0; c < 3; ++c) coords.push_back(m.nodes(static_cast<Eigen::Index>(i), c));
  }
  if (m.cyclic) {
    for (Eigen::Index k = 0; k < m.first_section.size(); ++k) {
      const int i = m.first_section[k];
      seam_copy[i] = node_tags.size() + 1;
      node_tags.push_back(seam_copy[i]);
      coords.insert(coords.end(), {m.nodes(i, 0) + m.length, m.nodes(i, 1), m.nodes(i, 2)});
    }
  }
  // The closing layer's end faces use the copies.
  auto tag = [&](Eigen::Index element, int node) {
    const bool closing = m.cyclic && m.element_layer[element] == m.layer_count() - 1;
    return closing && seam_copy[node] ? seam_copy[node] : static_cast<std::size_t>(node) + 1;
  };
  std::vector<std::size_t> hex_tags, hex_nodes, face_tags, face_nodes;
  for (Eigen::Index e = 0; e < m.element_count(); ++e) {
    hex_tags.push_back(static_cast<std::size_t>(e) + 1);
    for (int a = 0; a < 20; ++a) hex_nodes.push_back(tag(e, m.elements(e, a)));
  }
  for (Eigen::Index f = 0; f < m.foot_faces.rows(); ++f) {
    face_tags.push_back(static_cast<std::size_t>(m.element_count() + f) + 1);
    for (int a = 0; a < 8; ++a) face_nodes.push_back(tag(m.foot_face_elements[f], m.foot_faces(f, a)));
  }

  GmshSession session;
  gmsh::model::add("railmodal_rail");
  // A hidden temporary beside the destination; gmsh picks the format from the .msh extension.
  std::string tmp_name = path.stem().string();
  tmp_name.insert(0, 1, '.');
  tmp_name.append(".tmp-").append(std::to_string(getpid())).append(".msh");
  const std::filesystem::path tmp = path.parent_path() / tmp_name;
  try {
    const int volume = gmsh::model::addDiscreteEntity(3);
    const int surface = gmsh::model::addDiscreteEntity(2);
    const int point = gmsh::model::addDiscreteEntity(0);
    gmsh::model::mesh::addNodes(3, volume, node_tags, coords);
    gmsh::model::mesh::addElementsByType(volume, kGmshHex20, hex_tags, hex_nodes);
    gmsh::model::mesh::addElementsByType(surface, kGmshQuad8, face_tags, face_nodes);
    gmsh::model::mesh::addElementsByType(point, kGmshPoint, {face_tags.size() + hex_tags.size() + 1},
                                         {static_cast<std::size_t>(m.contact_node) + 1});
    gmsh::model::setPhysicalName(3, gmsh::model::addPhysicalGroup(3, {volume}), "rail");
    gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {surface}), "foot_bottom");
    gmsh::model::setPhysicalName(0, gmsh::model::addPhysicalGroup(0, {point}), "contact");
    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::option::setNumber("Mesh.Binary", 0);
    gmsh::write(tmp.string());
  } catch (...) {
    gmsh::model::remove();
    std::filesystem::remove(tmp);
    throw NumericalError(path.string() + ": gmsh could not write the mesh");
  }
  gmsh::model::remove();
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw InputError(path.string() + ": cannot write (" + ec.message() + ")");
  }
}

}  // namespace railmodal::mesher
