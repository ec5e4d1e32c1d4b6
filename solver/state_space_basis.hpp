// The eigenbasis the decoupled integrator steps in (docs/integrators.md
// (4.3)-(4.14)): for a real state matrix A (N x N),
//
//     x = Re( V (weights .* s) ) + Z s_b,      s = W x,   s_b = W_b x,
//
// where V (N x k) holds one eigenvector per real eigenvalue and per conjugate
// pair (weights 1 and 2), W (k x N) the matching biorthonormal rows (left
// eigenvectors biorthonormalised by cluster and refined against the whole
// basis, or the pseudoinverse of V on request), so that s' = lambda s mode by
// mode; Z, W_b span the invariant subspace of the ill-conditioned and
// defective eigenvalues, on which s_b' = T s_b is one small real block.
//
// Conditioning is measured after the diagonal similarity x~ = D x with
// D = `scaling` (energy-like units, (4.10)); V, W, Z, W_b are returned for
// the unscaled x.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <vector>

namespace railmodal::solver {

struct SpectralOptions {
  double max_eigenvalue_condition = 1e6;   // (4.10): above it, an eigenvalue goes to the exact block
  double cluster_tolerance = 1e-8;         // |lambda_i - lambda_j| <= tol * rho(A): one cluster (4.4)
  Eigen::Index max_block_size = 64;        // largest exact block (4.11) before giving up
  double block_residual_tolerance = 1e-6;  // ||A Z - Z T|| / ||A|| accepted for the block
  bool pseudoinverse = false;              // W = pinv(V) (the reference study's variant, (4.14))
};

class StateSpaceBasis {
 public:
  // Throws NumericalError when the eigen-decomposition fails or the
  // ill-conditioned part cannot be integrated as an exact block.
  StateSpaceBasis(const Eigen::MatrixXd& state_matrix, const Eigen::VectorXd& scaling,
                  const SpectralOptions& options);
  // The basis of a block-diagonal state matrix from the bases of its uncoupled blocks (4.2a): part b
  // decomposes the rows and columns `state_coordinates[b]` of the state_size x state_size matrix. Throws
  // NumericalError when the exact blocks together exceed options.max_block_size.
  static StateSpaceBasis direct_sum(const std::vector<StateSpaceBasis>& parts,
                                    const std::vector<std::vector<Eigen::Index>>& state_coordinates,
                                    Eigen::Index state_size, const SpectralOptions& options);

  const Eigen::VectorXcd& eigenvalues() const { return eigenvalues_; }   // k kept eigenvalues
  const Eigen::MatrixXcd& right() const { return right_; }               // V: N x k
  const Eigen::MatrixXcd& left() const { return left_; }                 // W: k x N
  const Eigen::ArrayXd& weights() const { return weights_; }             // 1 (real) or 2 (pair)
  const Eigen::MatrixXd& block_right() const { return block_right_; }    // Z: N x nb
  const Eigen::MatrixXd& block_left() const { return block_left_; }      // W_b: nb x N
  const Eigen::MatrixXd& block_matrix() const { return block_matrix_; }  // T: nb x nb
  // Eigenvalue classes, conditioning, clusters, residuals (docs/integrators.md §4.4).
  const nlohmann::json& diagnostics() const { return diagnostics_; }

 private:
  StateSpaceBasis() = default;

  Eigen::VectorXcd eigenvalues_;
  Eigen::MatrixXcd right_, left_;
  Eigen::ArrayXd weights_;
  Eigen::MatrixXd block_right_, block_left_, block_matrix_;
  nlohmann::json diagnostics_;
};

}  // namespace railmodal::solver
