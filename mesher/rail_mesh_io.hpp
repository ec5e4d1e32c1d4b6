// The rail mesh on disk: the railmodal.rail_mesh artifact (schema in docs/artifacts.md) and a gmsh .msh
// or VTK .vtu file of the same mesh, with nodal fields (mode shapes), for viewing.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "mesher/rail_mesh.hpp"

namespace railmodal::io {
class ArtifactWriter;
}

namespace railmodal::mesher {

inline constexpr const char* kRailMeshSchema = "railmodal.rail_mesh";
// Version 2 adds the root attributes section_poisson, section_kappa_y, section_kappa_z,
// section_shear_centre_y, section_shear_centre_z; version 1 (without them) is still read.
inline constexpr int kRailMeshSchemaVersion = 2;
inline constexpr int kRailMeshOldestReadableVersion = 1;

// Everything the stage reports about the mesh: written as root attributes and printed.
struct RailMeshReport {
  std::string profile_name;
  SectionProperties section;
  RailMeshQuality quality;
};

// Connectivity tables are written flattened row by row (the artifact layer writes integer vectors only),
// with the attribute `row_length`; h5py: f["elements/nodes"][:].reshape(-1, 20).
template <class Table>
Eigen::VectorXi flattened_table(const Table& table) {
  return Eigen::Map<const Eigen::VectorXi>(table.data(), table.size());
}
void write_index_table(io::ArtifactWriter& w, const std::string& name, const Eigen::VectorXi& flat,
                       long long width);

// The gmsh file beside an artifact: rail.mesh.h5 -> rail.msh; anything else gets .msh appended.
inline std::string msh_beside(const std::string& artifact) {
  const std::string suffix = ".mesh.h5";
  if (artifact.size() > suffix.size() &&
      artifact.compare(artifact.size() - suffix.size(), suffix.size(), suffix) == 0)
    return artifact.substr(0, artifact.size() - suffix.size()) + ".msh";
  return artifact + ".msh";
}

// Writes every dataset and root attribute of railmodal.rail_mesh.
void write_rail_mesh(const RailMesh& mesh, const RailMeshReport& report, io::ArtifactWriter& writer);

// Reads and validates a railmodal.rail_mesh artifact (InputError naming the file and dataset for a wrong
// schema, a size mismatch or an index out of range).
RailMesh read_rail_mesh(const std::filesystem::path& path);

// The mesh as a viewer draws it: for a cyclic mesh the seam section's nodes get a second copy at +L/2,
// used by the closing layer, so no element is drawn across the whole length. A free mesh is unchanged.
struct DrawnRailMesh {
  RailNodes nodes;             // the mesh's nodes, then the seam copies
  Eigen::VectorXi source;      // the mesh node each drawn node shows (i itself for i < node_count)
  Hex20Connectivity elements;  // in drawn nodes, gmsh type 17 order
  Quad8Faces foot_faces;       // in drawn nodes
};
DrawnRailMesh drawn_mesh(const RailMesh& mesh);

// Nodal 3-vectors to draw on the mesh (displacements such as mode shapes): column k is field k, with the
// vector of mesh node i in rows 3i..3i+2 (the FE DOF order). A seam copy shows the value of the node it
// copies.
struct NodalVectorFields {
  Eigen::MatrixXd values;          // (3 node_count) x fields
  std::vector<std::string> names;  // .vtu: one point-data array per field, under its name
  std::string view_name;           // .msh: one view holding field k as its time step k ...
  Eigen::VectorXd times;           // ... at time value times[k]
};

// Writes the drawn mesh as gmsh MSH 4.1 (20-node hexahedra in the physical volume "rail", the foot-bottom
// faces in the physical surface "foot_bottom", the contact node as the physical point "contact"), then
// the fields as $NodeData blocks of one view if there are any. The file has the artifact's element count;
// node tags are 1 + drawn node. Atomic: written under a temporary name and renamed (over an existing
// file: the caller checks the destination first).
void write_rail_msh(const RailMesh& mesh, const std::filesystem::path& path,
                    const NodalVectorFields& fields = {});

// Writes the drawn mesh's hexahedra as a VTK XML unstructured grid (ParaView; VTK_QUADRATIC_HEXAHEDRON,
// its node order mapped from gmsh type 17) with one point-data array per field, the first one active as
// the vectors to warp by. ASCII, full double precision; atomic like write_rail_msh.
void write_rail_vtu(const RailMesh& mesh, const std::filesystem::path& path,
                    const NodalVectorFields& fields = {});

// ------------------------------------------ the viewer files' writing, shared with the wheelset's writers
// A viewer file holds `points` (drawn nodes, row by row) and, at point p, the fields of mesh node source[p].

// gmsh tags of a table of points, row by row: 1 + point.
template <class Table>
std::vector<std::size_t> gmsh_node_tags(const Table& table) {
  std::vector<std::size_t> tags(static_cast<std::size_t>(table.size()));
  for (std::size_t k = 0; k < tags.size(); ++k) tags[k] = static_cast<std::size_t>(table.data()[k]) + 1;
  return tags;
}
// first, first + 1, ..., first + count − 1.
std::vector<std::size_t> consecutive_tags(std::size_t first, std::size_t count);

// std::invalid_argument naming `writer` unless there are no fields or (3 × mesh_nodes) rows of them and
// `labels` labels (names or times), one per field.
void require_fields_of(Eigen::Index mesh_nodes, const NodalVectorFields& fields, Eigen::Index labels,
                       const char* writer);

// Writes, atomically (a temporary renamed over `path`), a gmsh MSH 4.1 ASCII file of the model that
// `add_mesh` builds in a new gmsh model named `model` (its nodes tagged 1 + point), then the fields on the
// points as $NodeData blocks of one view. NumericalError naming `path` if gmsh fails.
void write_msh(const std::filesystem::path& path, const std::string& model, const Eigen::VectorXi& source,
               const NodalVectorFields& fields, const std::function<void()>& add_mesh);

// Cells of one VTK type, each its points in VTK's node order.
struct VtkCells {
  int type = 0;                                                                // VTK cell type
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> points;  // cell x its points
};
// The elements of a table in gmsh order as VTK cells: VTK node a of a cell is gmsh node vtk_from_gmsh[a].
template <class Table, std::size_t Nodes>
VtkCells vtk_cells(int type, const Table& elements, const std::array<int, Nodes>& vtk_from_gmsh) {
  VtkCells cells{type, decltype(VtkCells::points)(elements.rows(), static_cast<Eigen::Index>(Nodes))};
  for (Eigen::Index e = 0; e < elements.rows(); ++e)
    for (std::size_t a = 0; a < Nodes; ++a)
      cells.points(e, static_cast<Eigen::Index>(a)) = elements(e, vtk_from_gmsh[a]);
  return cells;
}

// VTK_QUADRATIC_HEXAHEDRON node a is gmsh type 17 node kVtkHex20FromGmsh[a]: the same corners, then VTK's
// mid-edge nodes on the edges 0–1, 1–2, 2–3, 3–0, 4–5, 5–6, 6–7, 7–4, 0–4, 1–5, 2–6, 3–7.
inline constexpr int kVtkQuadraticHexahedron = 25;
inline constexpr std::array<int, 20> kVtkHex20FromGmsh = {0,  1, 2,  3,  4,  5,  6,  7,  8,  11,
                                                          13, 9, 16, 18, 19, 17, 10, 12, 14, 15};

// VTK_QUADRATIC_WEDGE (its node order from gmsh's: wheelset_mesh_io.cpp).
inline constexpr int kVtkQuadraticWedge = 26;

// The cells, quadratic hexahedra or wedges, with their orientation reversed, as the points of a reflection
// (det −1) need: VTK's bottom and top faces swapped, so no cell is drawn inside out. std::invalid_argument
// for another type.
VtkCells reversed_orientation(const VtkCells& cells);

// A mesh as its .vtu draws it: the points, the mesh node each point shows, the cells block by block.
struct VtkGrid {
  RailNodes points;
  Eigen::VectorXi source;
  std::vector<VtkCells> cells;
};
// The drawn rail mesh (seam copies included) with its hexahedra in VTK's order.
VtkGrid rail_vtk_grid(const RailMesh& mesh);

// Further arrays of a .vtu beside the vector fields: scalars at the mesh nodes (drawn through `source` like
// the fields; the first one active as the scalars), integers per cell (in the order of the cell blocks), and
// field data, values of the whole grid: numbers (one tuple of size() components) and strings.
struct VtuArrays {
  std::vector<std::pair<std::string, Eigen::VectorXd>> node_scalars;
  std::vector<std::pair<std::string, Eigen::VectorXi>> cell_integers;
  std::vector<std::pair<std::string, Eigen::VectorXd>> field_numbers;
  std::vector<std::pair<std::string, std::vector<std::string>>> field_strings;
};

// Writes the points, the cells (block after block) and one point-data array per field, the first one
// active as the vectors to warp by, and the further arrays, as a VTK XML unstructured grid: ASCII, full
// double precision, atomic. std::invalid_argument unless each further array has its size.
void write_vtu(const std::filesystem::path& path, const RailNodes& points, const Eigen::VectorXi& source,
               const std::vector<VtkCells>& cells, const NodalVectorFields& fields,
               const VtuArrays& arrays = {});

}  // namespace railmodal::mesher
