// Mirror symmetry of the rail about its vertical mid-plane y = 0 (docs/formulation.md §2.6i). A mesh whose
// nodes map onto each other under y → −y gives the DOF reflection R, (R q)_i = s_i q_p(i) (s = −1 on the
// lateral displacements), which commutes with K, M and the bed matrices. The base modes then fall into two
// classes, even (R φ = φ: vertical and longitudinal motion) and odd (R φ = −φ: lateral and torsional), each
// the eigenproblem of its own orthonormal basis T: Tᵀ(K + Kw)T ψ = ω² TᵀMT ψ, φ = T ψ.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <optional>
#include <string>

#include "modal/eigensolver.hpp"

namespace railmodal::modal {

struct MirrorMap {
  Eigen::VectorXi dof;   // p(i): the same component at the mirror-image node; p(p(i)) = i
  Eigen::VectorXi sign;  // s_i = ±1, s_p(i) = s_i

  Eigen::Index dof_count() const { return dof.size(); }
};

// The reflection y → −y of 3D nodes (DOF 3 node + component x, y, z), when every node has an image among
// the nodes within `relative_tolerance` times the largest coordinate; none otherwise.
std::optional<MirrorMap> mirror_map_of_nodes(const Eigen::Ref<const Eigen::MatrixX3d>& xyz,
                                             double relative_tolerance);

// InputError naming `source` unless the map has `dof_count` entries, p is an involution on [0, n) and
// s = ±1 with s_p(i) = s_i.
void validate(const MirrorMap& mirror, Eigen::Index dof_count, const std::string& source);

// max |R A R − A| / max |A|: zero for a matrix the reflection leaves unchanged, round-off for an assembled
// one of a mirror-symmetric mesh.
double mirror_asymmetry(const Eigen::SparseMatrix<double>& a, const MirrorMap& mirror);
// Assembly sums the same element entries in another order for a node and its image: round-off only
// (7.5e-15 measured on the paper rail's K).
inline constexpr double kMirrorInvariance = 1e-12;
// The operators projected by class (G, A, Cw, Kcw, Kw): dropping their blocks between the classes changes the
// reduced matrices by about their defect, so 1e-9 of the largest entry is far below any discretisation error;
// the prestressed wheelset's A − K_σ commutes only to 1.8e-10, the residual of its prestress solve (quick
// pipeline's wheelset; tests/modal/wheelset_assembly_test.cpp).
inline constexpr double kProjectedMirrorInvariance = 1e-9;

enum class Parity { even, odd };
const char* name(Parity parity);

// The class of each mode (column of `shapes`): +1 where R φ = φ, −1 where R φ = −φ, each to `tolerance`
// times max |φ|; none when some mode is of neither class (a whole-model solve mixes degenerate even and odd
// modes).
std::optional<Eigen::VectorXi> mode_parities(const MirrorMap& mirror, const Eigen::MatrixXd& shapes,
                                             double tolerance);

// The pairs and plane DOFs of the reflection, i ≤ p(i), weighted 2 (a pair) and 1 (the plane): for two
// vectors of one class, Σ_i x_i y_i over all DOFs equals this sum over them (the two terms of a pair are
// equal, s_i² = 1; eq. 2.7e).
DofQuadrature class_quadrature(const MirrorMap& mirror);

// ΦᵀXΦ for the modes of a mirror split (`parity` +1 or −1 per mode, mode_parities) and an X that commutes
// with the reflection (eq. 2.7e): each class's block over class_quadrature's DOFs, the blocks between the
// classes exactly zero (X φ keeps φ's parity), each block by `projection` of the modes. NumericalError naming
// `what` when X does not commute with R (mirror_asymmetry above kProjectedMirrorInvariance).
Eigen::MatrixXd project_by_class(const Eigen::SparseMatrix<double>& x, const Eigen::VectorXi& parity,
                                 const MirrorMap& mirror, const std::string& what,
                                 const SparseProjection& projection);

// Orthonormal basis T (n x n_c, sparse) of one class: (e_i + π s_i e_p(i))/√2 for each pair i < p(i) (π = ±1
// the parity), and e_i for a DOF on the plane (p(i) = i) whose sign is the parity's.
Eigen::SparseMatrix<double> class_basis(const MirrorMap& mirror, Parity parity);

// TᵀAT of a symmetric A (K, M; eq. 2.6j), in one pass over the columns of A: no sparse products. Exactly
// symmetric (its upper triangle mirrored).
Eigen::SparseMatrix<double> class_matrix(const Eigen::SparseMatrix<double>& a, const MirrorMap& mirror,
                                         Parity parity);

}  // namespace railmodal::modal
