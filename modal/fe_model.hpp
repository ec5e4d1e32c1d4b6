// Moving-frame FE model of a rail (docs/formulation.md §2, eq. R) or of the spinning wheelset in the same
// form (§3, eq. 3.11: Kw, Cw the suspension, V² f_c on the right) and its artifact railmodal.fe
// (docs/artifacts.md):
//
//     M q̈ + (Cw − 2V G) q̇ + (K + Kw − V² A + V Kcw) q = F
//
// The matrices do not depend on the speed V; equivalent_stiffness/damping
// combine them for one V.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/artifact.hpp"
#include "mesher/beam_mesh.hpp"
#include "modal/beam_element.hpp"
#include "modal/mirror_symmetry.hpp"

namespace railmodal::modal {

using SparseMatrix = Eigen::SparseMatrix<double>;  // CSC

inline constexpr const char* kFeSchema = "railmodal.fe";
// Version 2 adds the optional mirror map (dofs/mirror, dofs/mirror_sign), version 3 the node coordinates
// (nodes/xyz, the rigid-body fields' support), version 4 the optional centrifugal load (loads/centrifugal,
// the wheelset), version 5 the convective rows at the loaded DOFs (matrices/Dc, eq. 3.18); versions 1 to 4
// are still read (without Dc).
inline constexpr int kFeSchemaVersion = 5;
inline constexpr int kFeOldestReadableVersion = 1;
inline constexpr const char* kBeamModel = "beam1d_moving_frame";

struct FeModel {
  std::string model = kBeamModel;        // root attribute `model`: which assembly made the matrices
  SparseMatrix M, K, G, A, Kw, Cw, Kcw;  // eqs. 2.1–2.4, n_dofs square
  Eigen::VectorXi contact_dofs;          // loaded DOFs
  Eigen::VectorXi output_dofs;
  std::optional<MirrorMap> mirror;  // the reflection y → −y when the mesh is mirror-symmetric
  // Node coordinates (n_nodes x 3, m; the beam's y = z = 0), node p's DOFs 2p, 2p + 1 (beam: w, θ) or
  // 3p + i (solid: x, y, z); empty when unknown (an artifact of version 1 or 2).
  Eigen::MatrixXd nodes;
  // The steady load per unit V² (eq. 3.12): the wheelset's centrifugal load is V² f_c; empty for the rail.
  Eigen::VectorXd centrifugal_load;
  // D_c (n_c x n_dofs, eq. 3.18): row k gives (d·∇)w at the loaded DOF contact_dofs[k], d the convection
  // direction of G (modal/solid_element.hpp: e_x for the rail, the spin field for the wheelset), so that the
  // material velocity there is ẇ − V D_c q (eq. 3.20); empty (0 x 0) when absent (an artifact before
  // version 5).
  SparseMatrix contact_convection;

  Eigen::Index dof_count() const { return M.rows(); }
};

// Cyclic (or open) assembly of the Hermite beam elements over the mesh (eq. 2.5);
// contact DOF = w of the contact node, output DOFs = w of the output nodes; D_c picks θ = ∂w/∂x of the
// contact node (eq. 3.21: exact, the Hermite field is C¹).
FeModel assemble_beam(const mesher::BeamMesh& mesh, const BeamProperties& properties);

// K_eq(V) = K + Kw − V² A + V Kcw, the whole stiffness of eq. (R) (non-symmetric for V c ≠ 0).
SparseMatrix equivalent_stiffness(const FeModel& fe, double speed);
// C_eq(V) = Cw − 2V G.
SparseMatrix equivalent_damping(const FeModel& fe, double speed);

// Columns of the identity at `dofs` (n_dofs x dofs.size()): unit loads B, or
// transposed, the rows that pick those DOFs out of a displacement vector.
Eigen::MatrixXd unit_columns(Eigen::Index dof_count, const Eigen::VectorXi& dofs);

// The rigid-body fields of the model's nodes (columns, n_dofs x k; docs/formulation.md eq. 2.7c): for a
// solid the translations along x, y, z and the infinitesimal rotations e_i × (x − c) about the centroid c of
// the nodes (k = 6); for the 1D beam the translation w = 1 and the rotation w = x − c, θ = 1 (k = 2); none
// (k = 0) without node coordinates. On a cyclic mesh only some are fields of the closed model (they are
// the reference the modes are measured against, not modes).
Eigen::MatrixXd rigid_body_fields(const FeModel& fe);

// The zero-frequency fields of K + Kw (docs/formulation.md eq. 5.4): an M-orthonormal basis (n x r) of the
// rigid-body motions that K + Kw annihilates (eigenvalues of the 6 x 6 pencil (Rᵀ(K + Kw)R, RᵀMR) within
// eq. 2.7d's limit λ₀ = kZeroEigenvalue ‖K + Kw‖₁/‖M‖₁): the wheelset's spin on its suspension, all six of a
// free body, none of a rail on its bed. Empty (n x 0) without node coordinates.
Eigen::MatrixXd zero_frequency_fields(const FeModel& fe);

// r DOFs at which the r fields (columns) are most independent (a column-pivoted QR of fieldsᵀ, eq. 5.6):
// holding them removes the fields, e.g. the tangential DOF of an outer node for the spin, three corners'
// DOFs (3-2-1) for a free body's six motions.
std::vector<Eigen::Index> independent_dofs(const Eigen::MatrixXd& fields);

// `a` with the couplings of the `held` DOFs dropped (eq. 5.6): their rows and columns removed, but for the
// diagonal entry when `keep_diagonal` (one pivot of the matrix's own scale per held DOF, a stiffness that
// stays positive definite on the complement of the zero-frequency fields).
SparseMatrix without_held_couplings(const SparseMatrix& a, const std::vector<Eigen::Index>& held,
                                    bool keep_diagonal);

// [[A, B], [Bᵀ, 0]] for a sparse A (n x n) and a dense B of a few columns (eq. 5.5: B = M Φ₀ borders a
// stiffness by its zero-frequency fields), zeros of B dropped.
SparseMatrix bordered(const SparseMatrix& a, const Eigen::MatrixXd& b);

// Writes every dataset and the `model`, `n_dofs` root attributes of railmodal.fe.
void write_fe_model(const FeModel& fe, io::ArtifactWriter& writer);
// A railmodal.fe artifact opened for reading, of any version this build reads; errors name the file.
io::ArtifactReader open_fe_artifact(const std::filesystem::path& path);
// Reads and validates railmodal.fe (square matrices of one size, DOF indices in range).
FeModel read_fe_model(const std::filesystem::path& path);
// E, I, ρA, k, c of a 1D-beam FE artifact, from its `parameters` attribute.
BeamProperties read_beam_properties(const std::filesystem::path& fe_path);

}  // namespace railmodal::modal
