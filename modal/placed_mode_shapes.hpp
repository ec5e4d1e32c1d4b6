// A mode shape of bodies coupled in one model, for viewing (docs/usage.md, "Coupled mode shapes"): each
// body's physical displacement field u_b = Φ_b η_b (Φ_b the M-normalised shapes stored in its modes artifact,
// η_b the complex coordinates of its first modes) on its mesh, mesh and field placed in the model frame by
// the body's rigid placement x = o + A x_b, u = A u_b (A a rotation, or a reflection for a mirrored body),
// all bodies written as ONE VTK unstructured grid (.vtu) for ParaView.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <filesystem>
#include <string>
#include <vector>

namespace railmodal::modal {

// Where a body's frame lies in the model frame: a body point x_b is at origin + axes · x_b.
struct BodyPlacement {
  Eigen::Matrix3d axes =
      Eigen::Matrix3d::Identity();  // columns: the body's axes (orthonormal; det −1 mirrors)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the body frame's origin (m)

  Eigen::Vector3d point(const Eigen::Vector3d& body_point) const { return origin + axes * body_point; }
};

struct PlacedBody {
  std::string name;              // e.g. "left rail": the grid's `body_names` lists it
  std::filesystem::path mesh;    // a railmodal.rail_mesh or railmodal.wheelset_mesh artifact
  std::filesystem::path modes;   // the railmodal.modes artifact computed on that mesh
  Eigen::VectorXcd coordinates;  // η: the coordinates of the first coordinates.size() stored modes
  BodyPlacement placement;
};

// Φ[:, 0..m) C for the coordinate columns C (m × k) of the modes in `modes_path`: the complex displacements,
// (3 · nodes) × k in the body's own frame. The shapes are read `block_columns` columns at a time (a chunk of
// the stored shapes holds up to 32), never whole, so the memory is one block beside the result. InputError
// naming the file when m exceeds the stored modes.
Eigen::MatrixXcd modal_displacements(const std::filesystem::path& modes_path,
                                     const Eigen::MatrixXcd& coordinates, Eigen::Index block_columns = 32);

// Writes the bodies' placed meshes and displacement fields as one .vtu at `path` (atomic; an existing file
// is replaced, the caller checks the destination first). Point arrays (model frame): `displacement_real`
// (active vectors), `displacement_imaginary`, `displacement_magnitude` = sqrt(|u_x|² + |u_y|² + |u_z|²)
// (active scalars); the cell array `body` (index into `body_names`); field data `eigenvalue` (Re s in 1/s,
// Im s in rad/s), `growth_rate` (Re s, 1/s), `frequency` (Im s / 2π, Hz), `description`, `body_names`.
// A mirrored body's cells are reversed, so none is inside out. Bodies sharing a modes file read it once.
// InputError naming the files when modes and mesh do not match (require_modes_on_mesh), and naming the body
// and its modes file when η is empty, longer than the stored modes or not finite; std::invalid_argument for
// no bodies, a placement that is not orthonormal or finite, or a non-finite eigenvalue.
void write_placed_mode_shapes(const std::vector<PlacedBody>& bodies, std::complex<double> eigenvalue,
                              const std::string& description, const std::filesystem::path& path);

}  // namespace railmodal::modal
