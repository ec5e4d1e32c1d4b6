// Mode shapes for viewing (docs/usage.md, railmodal-export-modes): chosen modes of a railmodal.modes
// artifact drawn on the rail or wheelset mesh they were computed on, as a gmsh .msh file (one view, one
// time step per mode, time value = frequency in Hz) or a ParaView .vtu file (one point array per mode). The
// shapes are the stored M-normalised φ (docs/formulation.md §2, eq. 2.6; §3.2 for the wheelset), DOF
// 3·node + (x, y, z).
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "mesher/rail_mesh.hpp"
#include "mesher/wheelset_mesh.hpp"

namespace railmodal::modal {

// "1,2,10-12" -> {1, 2, 10, 11, 12}: 1-based mode numbers, ascending, each once. InputError naming the
// list for an item that is not a number or a range a-b, a range running backwards, or a number outside
// 1 .. `stored` (naming `modes_path`, the file holding the `stored` modes).
std::vector<Eigen::Index> parse_mode_numbers(const std::string& list, Eigen::Index stored,
                                             const std::filesystem::path& modes_path);
// The inverse, runs as ranges: {1, 2, 3, 7} -> "1-3,7".
std::string mode_numbers_text(const std::vector<Eigen::Index>& numbers);

struct ChosenModes {
  std::vector<Eigen::Index> numbers;  // 1-based, ascending
  Eigen::VectorXd frequency_hz;       // f = ω / 2π
  Eigen::MatrixXd shapes;             // (n_dofs x chosen)
};

// Reads the chosen modes' frequencies and shapes; of `shapes` only the chunks holding their columns are
// read. InputError naming the file for a number outside 1 .. stored modes.
ChosenModes read_chosen_modes(const std::filesystem::path& modes_path,
                              const std::vector<Eigen::Index>& numbers);

// InputError naming both files unless the modes belong to the mesh of `mesh_nodes` nodes: 3 DOFs per mesh
// node, and, where the FE artifact the modes record as input is found unchanged (at its recorded path or
// beside the modes file), it was assembled from this mesh file (its SHA-256 among the FE artifact's
// `inputs`). Returns false when no such FE artifact was found, so only the DOF count could be checked.
bool require_modes_on_mesh(const std::filesystem::path& modes_path, const std::filesystem::path& mesh_path,
                           Eigen::Index mesh_nodes);

// The schema of `mesh_path`, a mesh that modes are drawn on (mesher::kRailMeshSchema or
// kWheelsetMeshSchema); InputError naming the file and `what` (e.g. "--mesh") for another artifact.
std::string require_mesh_schema(const std::filesystem::path& mesh_path, const std::string& what);

// InputError unless `path` ends in .msh or .vtu (a tool checks before long work).
void require_view_format(const std::filesystem::path& path);

// Writes mesh and modes by the extension of `path`: .msh (gmsh MSH 4.1; mode k is time step k of one view)
// or .vtu (VTK XML; mode k is the point array named like "mode 12: 345.6 Hz"). Atomic; an existing file is
// replaced (the caller checks the destination first).
void write_mode_view(const mesher::RailMesh& mesh, const ChosenModes& modes,
                     const std::filesystem::path& path);
void write_mode_view(const mesher::WheelsetMesh& mesh, const ChosenModes& modes,
                     const std::filesystem::path& path);

}  // namespace railmodal::modal
