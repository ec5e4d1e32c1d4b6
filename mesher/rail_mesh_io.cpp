// railmodal.rail_mesh artifacts (docs/artifacts.md) and the mesh for viewers: gmsh .msh, VTK .vtu.
#include "mesher/rail_mesh_io.hpp"

#include <gmsh.h>

#include <array>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "mesher/mesh_dataset_reader.hpp"

namespace railmodal::mesher {

namespace {

constexpr int kGmshHex20 = 17, kGmshQuad8 = 16, kGmshPoint = 15;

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
  // Version 2: the flexure solution's shear coefficients and shear centre, at the Poisson ratio used.
  w.set_attribute("", "section_poisson", r.section.poisson);
  w.set_attribute("", "section_kappa_y", r.section.kappa_y);
  w.set_attribute("", "section_kappa_z", r.section.kappa_z);
  w.set_attribute("", "section_shear_centre_y", r.section.shear_centre.x());
  w.set_attribute("", "section_shear_centre_z", r.section.shear_centre.y());
}

// ---------------------------------------------------------------- reading

// The assembler sums the layers of one colour in parallel on the premise that an element touches only the
// two stations of its layer; a file that breaks it is rejected here instead of being assembled with races.
void require_elements_within_layers(const RailMesh& m, const MeshDatasetReader& r) {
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

void write_index_table(io::ArtifactWriter& w, const std::string& name, const Eigen::VectorXi& flat,
                       long long width) {
  w.write(name, flat, "index");
  w.set_attribute(name, "row_length", width);
}

void write_rail_mesh(const RailMesh& m, const RailMeshReport& report, io::ArtifactWriter& w) {
  w.write("nodes/xyz", m.nodes, "m");
  write_index_table(w, "elements/nodes", flattened_table(m.elements), 20);
  w.write("elements/layer", m.element_layer, "index");
  w.write("elements/section_quad", m.element_quad, "index");
  w.write("stations/x", m.stations, "m");
  w.write("section/nodes", m.section.nodes, "m");
  write_index_table(w, "section/quads", flattened_table(m.section.quads), 8);
  w.set_attribute("section/nodes", "corner_count", static_cast<long long>(m.section.corner_count));
  w.write("node_sets/contact", Eigen::VectorXi(Eigen::VectorXi::Constant(1, m.contact_node)), "index");
  w.write("node_sets/section_x0", m.section_x0, "index");
  w.write("node_sets/first_section", m.first_section, "index");
  w.write("node_sets/last_section", m.last_section, "index");
  w.write("node_sets/output", m.output_nodes, "index");
  write_index_table(w, "faces/foot_bottom/nodes", flattened_table(m.foot_faces), 8);
  w.write("faces/foot_bottom/element", m.foot_face_elements, "index");
  write_report(w, m, report);
}

RailMesh read_rail_mesh(const std::filesystem::path& path) {
  const io::ArtifactReader file(path, kRailMeshSchema, kRailMeshOldestReadableVersion,
                                kRailMeshSchemaVersion);
  const MeshDatasetReader r{file};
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
  validate_geometry(m, "file '" + path.string() + "'");
  return m;
}

DrawnRailMesh drawn_mesh(const RailMesh& m) {
  const Eigen::Index n = m.node_count(), copies = m.cyclic ? m.first_section.size() : 0;
  DrawnRailMesh d;
  d.nodes.resize(n + copies, 3);
  d.nodes.topRows(n) = m.nodes;
  d.source.resize(n + copies);
  d.source.head(n).setLinSpaced(n, 0, static_cast<int>(n) - 1);
  Eigen::VectorXi copy_of = Eigen::VectorXi::Constant(n, -1);
  for (Eigen::Index k = 0; k < copies; ++k) {
    const int i = m.first_section[k];
    d.nodes.row(n + k) = m.nodes.row(i) + Eigen::RowVector3d(m.length, 0.0, 0.0);
    d.source[n + k] = i;
    copy_of[i] = static_cast<int>(n + k);
  }
  // The closing layer's end faces use the copies.
  auto drawn = [&](Eigen::Index element, int node) {
    const bool closing = m.cyclic && m.element_layer[element] == m.layer_count() - 1;
    return closing && copy_of[node] >= 0 ? copy_of[node] : node;
  };
  d.elements.resize(m.element_count(), 20);
  for (Eigen::Index e = 0; e < m.element_count(); ++e)
    for (int a = 0; a < 20; ++a) d.elements(e, a) = drawn(e, m.elements(e, a));
  d.foot_faces.resize(m.foot_faces.rows(), 8);
  for (Eigen::Index f = 0; f < m.foot_faces.rows(); ++f)
    for (int a = 0; a < 8; ++a) d.foot_faces(f, a) = drawn(m.foot_face_elements[f], m.foot_faces(f, a));
  return d;
}

std::vector<std::size_t> consecutive_tags(std::size_t first, std::size_t count) {
  std::vector<std::size_t> tags(count);
  for (std::size_t k = 0; k < count; ++k) tags[k] = first + k;
  return tags;
}

void require_fields_of(Eigen::Index mesh_nodes, const NodalVectorFields& fields, Eigen::Index labels,
                       const char* writer) {
  if (fields.values.cols() > 0 && (fields.values.rows() != 3 * mesh_nodes || labels != fields.values.cols()))
    throw std::invalid_argument(std::string(writer) +
                                ": the fields do not match the mesh's DOFs or their labels");
}

namespace {

// Field k at the points, point by point (x, y, z).
std::vector<double> drawn_values(const Eigen::VectorXi& source, const NodalVectorFields& fields,
                                 Eigen::Index k) {
  std::vector<double> v(static_cast<std::size_t>(3 * source.size()));
  for (Eigen::Index p = 0; p < source.size(); ++p)
    for (int c = 0; c < 3; ++c) v[static_cast<std::size_t>(3 * p + c)] = fields.values(3 * source[p] + c, k);
  return v;
}

// Adds the drawn mesh to the current gmsh model: nodes, elements, physical groups.
void add_drawn_mesh(const RailMesh& m, const DrawnRailMesh& d) {
  const std::size_t hexes = static_cast<std::size_t>(d.elements.rows());
  const std::size_t faces = static_cast<std::size_t>(d.foot_faces.rows());
  const int volume = gmsh::model::addDiscreteEntity(3);
  const int surface = gmsh::model::addDiscreteEntity(2);
  const int point = gmsh::model::addDiscreteEntity(0);
  gmsh::model::mesh::addNodes(3, volume, consecutive_tags(1, static_cast<std::size_t>(d.nodes.rows())),
                              std::vector<double>(d.nodes.data(), d.nodes.data() + d.nodes.size()));
  gmsh::model::mesh::addElementsByType(volume, kGmshHex20, consecutive_tags(1, hexes),
                                       gmsh_node_tags(d.elements));
  gmsh::model::mesh::addElementsByType(surface, kGmshQuad8, consecutive_tags(hexes + 1, faces),
                                       gmsh_node_tags(d.foot_faces));
  gmsh::model::mesh::addElementsByType(point, kGmshPoint, {hexes + faces + 1},
                                       {static_cast<std::size_t>(m.contact_node) + 1});
  gmsh::model::setPhysicalName(3, gmsh::model::addPhysicalGroup(3, {volume}), "rail");
  gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {surface}), "foot_bottom");
  gmsh::model::setPhysicalName(0, gmsh::model::addPhysicalGroup(0, {point}), "contact");
}

// Appends the fields to `file` as $NodeData blocks of one view, field k its step k (gmsh merges blocks of
// one name into the steps of one view, so its time slider steps through the fields).
void append_node_data(const std::string& model, const Eigen::VectorXi& source,
                      const NodalVectorFields& fields, const std::string& file) {
  const std::vector<std::size_t> tags = consecutive_tags(1, static_cast<std::size_t>(source.size()));
  const int view = gmsh::view::add(fields.view_name);
  for (Eigen::Index k = 0; k < fields.values.cols(); ++k)
    gmsh::view::addHomogeneousModelData(view, static_cast<int>(k), model, "NodeData", tags,
                                        drawn_values(source, fields, k), fields.times[k], 3);
  // Only the data (the mesh is in the file already), interpolated by the elements' own shape functions.
  gmsh::option::setNumber("PostProcessing.SaveMesh", 0);
  gmsh::option::setNumber("PostProcessing.SaveInterpolationMatrices", 0);
  gmsh::view::write(view, file, true);
  gmsh::view::remove(view);
}

template <class Values>
void write_data_array(std::ostream& out, const std::string& attributes, const Values& values,
                      std::size_t per_line) {
  out << "<DataArray " << attributes << " format=\"ascii\">\n";
  const auto size = static_cast<std::size_t>(values.size());
  for (std::size_t k = 0; k < size; ++k) out << values[k] << ((k + 1) % per_line ? ' ' : '\n');
  out << "</DataArray>\n";
}

// The <Cells> element: connectivity (one cell a line), offsets, types.
void write_cells(std::ostream& out, const std::vector<VtkCells>& blocks) {
  std::vector<long long> offsets;
  std::vector<int> types;
  out << "<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const VtkCells& block : blocks)
    for (Eigen::Index e = 0; e < block.points.rows(); ++e) {
      for (Eigen::Index a = 0; a < block.points.cols(); ++a) out << block.points(e, a) << ' ';
      out << '\n';
      offsets.push_back((offsets.empty() ? 0 : offsets.back()) + block.points.cols());
      types.push_back(block.type);
    }
  out << "</DataArray>\n";
  write_data_array(out, "type=\"Int64\" Name=\"offsets\"", offsets, 10);
  write_data_array(out, "type=\"UInt8\" Name=\"types\"", types, 10);
  out << "</Cells>\n";
}

// Strings as VTK's XML writer stores a String array in ASCII: each one's characters as numbers, then 0.
std::vector<int> string_codes(const std::vector<std::string>& strings) {
  std::vector<int> codes;
  for (const std::string& text : strings) {
    for (const char c : text) codes.push_back(static_cast<unsigned char>(c));
    codes.push_back(0);
  }
  return codes;
}

// Field data: one tuple per numeric array, the strings of a string array as its tuples.
void write_field_data(std::ostream& out, const VtuArrays& arrays) {
  if (arrays.field_numbers.empty() && arrays.field_strings.empty()) return;
  out << "<FieldData>\n";
  for (const auto& [name, values] : arrays.field_numbers)
    write_data_array(out,
                     "type=\"Float64\" Name=\"" + name + "\" NumberOfComponents=\"" +
                         std::to_string(values.size()) + "\" NumberOfTuples=\"1\"",
                     values, static_cast<std::size_t>(values.size()));
  for (const auto& [name, strings] : arrays.field_strings) {
    const std::vector<int> codes = string_codes(strings);
    out << "<Array type=\"String\" Name=\"" << name << "\" NumberOfTuples=\"" << strings.size()
        << "\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < codes.size(); ++k) out << codes[k] << ((k + 1) % 20 ? ' ' : '\n');
    out << "\n</Array>\n";
  }
  out << "</FieldData>\n";
}

void require_arrays_of(Eigen::Index nodes, Eigen::Index cells, const VtuArrays& arrays) {
  for (const auto& [name, values] : arrays.node_scalars)
    if (values.size() != nodes)
      throw std::invalid_argument("write_vtu: node array '" + name + "' has " +
                                  std::to_string(values.size()) + " values");
  for (const auto& [name, values] : arrays.cell_integers)
    if (values.size() != cells)
      throw std::invalid_argument("write_vtu: cell array '" + name + "' has " +
                                  std::to_string(values.size()) + " values");
}

void write_vtu_file(const RailNodes& points, const Eigen::VectorXi& source,
                    const std::vector<VtkCells>& cells, const NodalVectorFields& fields,
                    const VtuArrays& arrays, const std::filesystem::path& file) {
  std::ofstream out(file);
  out.precision(std::numeric_limits<double>::max_digits10);  // the doubles read back exactly
  Eigen::Index cell_count = 0;
  for (const VtkCells& block : cells) cell_count += block.points.rows();
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n";
  write_field_data(out, arrays);
  out << "<Piece NumberOfPoints=\"" << points.rows() << "\" NumberOfCells=\"" << cell_count
      << "\">\n<PointData" << (fields.names.empty() ? "" : " Vectors=\"" + fields.names.front() + "\"")
      << (arrays.node_scalars.empty() ? "" : " Scalars=\"" + arrays.node_scalars.front().first + "\"")
      << ">\n";
  for (Eigen::Index k = 0; k < fields.values.cols(); ++k)
    write_data_array(out, "type=\"Float64\" Name=\"" + fields.names[k] + "\" NumberOfComponents=\"3\"",
                     drawn_values(source, fields, k), 3);
  for (const auto& [name, values] : arrays.node_scalars)
    write_data_array(out, "type=\"Float64\" Name=\"" + name + "\"", Eigen::VectorXd(values(source)), 10);
  out << "</PointData>\n";
  if (!arrays.cell_integers.empty()) {
    out << "<CellData>\n";
    for (const auto& [name, values] : arrays.cell_integers)
      write_data_array(out, "type=\"Int32\" Name=\"" + name + "\"", values, 10);
    out << "</CellData>\n";
  }
  out << "<Points>\n";
  write_data_array(out, "type=\"Float64\" NumberOfComponents=\"3\"",
                   std::vector<double>(points.data(), points.data() + points.size()), 3);
  out << "</Points>\n";
  write_cells(out, cells);
  out << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  out.close();
  if (!out) throw InputError(file.string() + ": cannot write");
}

}  // namespace

void write_msh(const std::filesystem::path& path, const std::string& model, const Eigen::VectorXi& source,
               const NodalVectorFields& fields, const std::function<void()>& add_mesh) {
  io::write_file_atomically(path, io::Overwrite::replace, [&](const std::filesystem::path& tmp) {
    GmshSession session;
    gmsh::model::add(model);
    try {
      add_mesh();
      gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
      gmsh::option::setNumber("Mesh.Binary", 0);
      gmsh::write(tmp.string());
      if (fields.values.cols() > 0) append_node_data(model, source, fields, tmp.string());
    } catch (...) {
      gmsh::model::remove();
      throw NumericalError(path.string() + ": gmsh could not write the mesh");
    }
    gmsh::model::remove();
  });
}

void write_vtu(const std::filesystem::path& path, const RailNodes& points, const Eigen::VectorXi& source,
               const std::vector<VtkCells>& cells, const NodalVectorFields& fields, const VtuArrays& arrays) {
  Eigen::Index cell_count = 0;
  for (const VtkCells& block : cells) cell_count += block.points.rows();
  require_arrays_of(source.size() == 0 ? 0 : source.maxCoeff() + 1, cell_count, arrays);
  io::write_file_atomically(path, io::Overwrite::replace, [&](const std::filesystem::path& tmp) {
    write_vtu_file(points, source, cells, fields, arrays, tmp);
  });
}

VtkCells reversed_orientation(const VtkCells& cells) {
  // Bottom and top faces swapped: VTK's corners 0.. and mid-edge nodes of the bottom face trade places
  // with the top face's, the nodes on the edges between them stay (each edge is the same, run backwards).
  static constexpr std::array<int, 20> hexahedron = {4,  5,  6, 7, 0,  1,  2,  3,  12, 13,
                                                     14, 15, 8, 9, 10, 11, 16, 17, 18, 19};
  static constexpr std::array<int, 15> wedge = {3, 4, 5, 0, 1, 2, 9, 10, 11, 6, 7, 8, 12, 13, 14};
  auto permuted = [&](const auto& order) {
    if (static_cast<std::size_t>(cells.points.cols()) != order.size())
      throw std::invalid_argument("reversed_orientation: cells of the wrong node count");
    VtkCells reversed{cells.type, decltype(VtkCells::points)(cells.points.rows(), cells.points.cols())};
    for (std::size_t a = 0; a < order.size(); ++a)
      reversed.points.col(static_cast<Eigen::Index>(a)) = cells.points.col(order[a]);
    return reversed;
  };
  if (cells.type == kVtkQuadraticHexahedron) return permuted(hexahedron);
  if (cells.type == kVtkQuadraticWedge) return permuted(wedge);
  throw std::invalid_argument("reversed_orientation: VTK cell type " + std::to_string(cells.type));
}

VtkGrid rail_vtk_grid(const RailMesh& m) {
  DrawnRailMesh drawn = drawn_mesh(m);
  return {std::move(drawn.nodes),
          std::move(drawn.source),
          {vtk_cells(kVtkQuadraticHexahedron, drawn.elements, kVtkHex20FromGmsh)}};
}

void write_rail_msh(const RailMesh& m, const std::filesystem::path& path, const NodalVectorFields& fields) {
  require_fields_of(m.node_count(), fields, fields.times.size(), "write_rail_msh");
  const DrawnRailMesh drawn = drawn_mesh(m);
  // The tools check the destination (and --overwrite) before meshing.
  write_msh(path, "railmodal_rail", drawn.source, fields, [&] { add_drawn_mesh(m, drawn); });
}

void write_rail_vtu(const RailMesh& m, const std::filesystem::path& path, const NodalVectorFields& fields) {
  require_fields_of(m.node_count(), fields, static_cast<Eigen::Index>(fields.names.size()), "write_rail_vtu");
  const VtkGrid grid = rail_vtk_grid(m);
  // The tools check the destination (and --overwrite) before meshing.
  write_vtu(path, grid.points, grid.source, grid.cells, fields);
}

}  // namespace railmodal::mesher
