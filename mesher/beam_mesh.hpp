// 1D beam meshes along x for the moving-element rail demonstrator
// (docs/formulation.md §1, §2; schema railmodal.beam_mesh in docs/artifacts.md).
//
// Two DOFs per node: 2*node is the vertical displacement w (m, z up),
// 2*node + 1 the rotation θ = ∂w/∂x (rad). A cyclic mesh closes on itself:
// its last element ends at node 0, so the section x = +L/2 is x = −L/2.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

namespace railmodal::io {
class ArtifactWriter;
}

namespace railmodal::mesher {

inline constexpr const char* kBeamMeshSchema = "railmodal.beam_mesh";
inline constexpr int kBeamMeshSchemaVersion = 1;

using ElementNodes = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;

struct BeamMesh {
  Eigen::VectorXd x;             // node coordinates (m), the contact node at x = 0
  ElementNodes elements;         // end nodes (first, second) of each element, first at smaller x
  int contact_node = -1;         // node under the load (x = 0)
  Eigen::VectorXi output_nodes;  // nodes whose response is recorded (may be empty)
  double length = 0.0;           // L (m): the cyclic period
  bool cyclic = false;

  Eigen::Index node_count() const { return x.size(); }
  Eigen::Index element_count() const { return elements.rows(); }
  // Element length; the closing element of a cyclic mesh wraps across x = ±L/2.
  double element_length(Eigen::Index element) const;
};

// Uniform cyclic mesh of `length` with `elements` elements: nodes at
// x_i = (i − n/2) L/n, i = 0..n−1 (from −L/2; n even so node n/2 sits at x = 0
// and is the contact node). InputError for n odd or < 2, or L not positive.
BeamMesh uniform_cyclic_mesh(double length, int elements);

// The nodes nearest to each position (same order). InputError for a position
// outside [−L/2, L/2].
Eigen::VectorXi nearest_nodes(const BeamMesh& mesh, const std::vector<double>& positions);

// The geometry rules of a beam mesh (docs/artifacts.md, railmodal.beam_mesh): nodes numbered in strictly
// increasing x, no two within 1e-9 L of each other; every element joins two neighbouring nodes i, i + 1
// (a cyclic mesh's closing element the last node and node 0, over x₀ − x_last + L), each gap exactly
// once; a cyclic mesh's nodes span less than L. Anything else would be assembled into a wrong beam (an
// element running backwards across a cyclic mesh wraps round to nearly L and doubles the mass).
// InputError "<source>, dataset ...: node/element i ..." naming the first defect. Node indices must be in
// range already.
void validate_geometry(const BeamMesh& mesh, const std::string& source);

// Writes every dataset and root attribute of railmodal.beam_mesh.
void write_beam_mesh(const BeamMesh& mesh, io::ArtifactWriter& writer);

// Reads and validates a railmodal.beam_mesh artifact (InputError naming the
// file and dataset for a wrong schema, an index out of range, any defect of validate_geometry...).
BeamMesh read_beam_mesh(const std::filesystem::path& path);

}  // namespace railmodal::mesher
