// The linear second-order systems the integrators step (docs/integrators.md (4.1)):
//
//     M q'' + C q' + K q = B f(t),      outputs  y = Y q + R f(t)
//
// with f the few loaded-DOF forces (contact), B their load matrix, Y the
// output rows (physical DOFs or mode rows at the contact/output nodes) and R
// an optional static correction (residual flexibility, formulation §5).
// Two realisations: dense (reduced modal models, M = I) and sparse (physical
// FE models). The integrators see only this interface; every operation used
// inside a stepping loop works on preallocated vectors and does not allocate.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <functional>
#include <memory>

namespace railmodal::solver {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using VectorRef = Eigen::Ref<VectorXd>;
using ConstVectorRef = Eigen::Ref<const VectorXd>;

// A factorised square matrix, reused for every solve. Solves reuse internal
// workspace: one object must not be used by several threads at once (nor a
// system, whose mass solve is one).
class FactorisedMatrix {
 public:
  virtual ~FactorisedMatrix() = default;
  virtual void solve_in_place(VectorRef rhs) const = 0;  // rhs <- A^-1 rhs, no allocation
};

class SecondOrderSystem {
 public:
  // Checks B (size x nl), Y (ny x size) and R (ny x nl, or empty); throws
  // InputError naming the matrix otherwise.
  SecondOrderSystem(Index size, MatrixXd load, MatrixXd output_rows, MatrixXd static_correction);
  virtual ~SecondOrderSystem() = default;

  virtual void damping_times(ConstVectorRef v, VectorRef out) const = 0;    // out = C v
  virtual void stiffness_times(ConstVectorRef q, VectorRef out) const = 0;  // out = K q
  virtual void mass_solve_in_place(VectorRef rhs) const = 0;                // rhs <- M^-1 rhs
  // Factorisation of a_m M + a_c C + a_k K (Newmark's effective matrix).
  // Throws NumericalError if the combination is singular.
  virtual std::unique_ptr<FactorisedMatrix> factorise_combination(double a_m, double a_c,
                                                                  double a_k) const = 0;

  // Dense state matrix [[0, I], [-M^-1 K, -M^-1 C]] (2n x 2n), (4.2), built
  // column by column from the operations above.
  MatrixXd state_matrix() const;
  // M^-1 B (n x nl): the load as it enters the accelerations.
  MatrixXd mass_inverse_load() const;

  Index size() const { return size_; }
  const MatrixXd& load() const { return load_; }                            // B: n x nl
  const MatrixXd& output_rows() const { return output_rows_; }              // Y: ny x n
  const MatrixXd& static_correction() const { return static_correction_; }  // R: ny x nl or empty
  Index load_count() const { return load_.cols(); }
  Index output_count() const { return output_rows_.rows(); }

 private:
  Index size_;
  MatrixXd load_, output_rows_, static_correction_;
};

// Reduced modal model or any small dense system. An empty `mass` means M = I
// (M-normalised modes).
class DenseSecondOrderSystem final : public SecondOrderSystem {
 public:
  DenseSecondOrderSystem(MatrixXd mass, MatrixXd damping, MatrixXd stiffness, MatrixXd load,
                         MatrixXd output_rows, MatrixXd static_correction = {});
  void damping_times(ConstVectorRef v, VectorRef out) const override;
  void stiffness_times(ConstVectorRef q, VectorRef out) const override;
  void mass_solve_in_place(VectorRef rhs) const override;
  std::unique_ptr<FactorisedMatrix> factorise_combination(double a_m, double a_c, double a_k) const override;

 private:
  MatrixXd mass_, damping_, stiffness_;
  Eigen::LLT<MatrixXd> mass_factor_;  // unused when mass_ is empty
};

// Physical FE model: sparse M (symmetric positive definite; its lower
// triangle is used), C, K (non-symmetric in the moving frame).
// Factorisations: CHOLMOD for M, UMFPACK for the combinations, both called
// through their reusable-workspace solves so that stepping does not allocate.
class SparseSecondOrderSystem final : public SecondOrderSystem {
 public:
  SparseSecondOrderSystem(Eigen::SparseMatrix<double> mass, Eigen::SparseMatrix<double> damping,
                          Eigen::SparseMatrix<double> stiffness, MatrixXd load, MatrixXd output_rows,
                          MatrixXd static_correction = {});
  ~SparseSecondOrderSystem() override;
  void damping_times(ConstVectorRef v, VectorRef out) const override;
  void stiffness_times(ConstVectorRef q, VectorRef out) const override;
  void mass_solve_in_place(VectorRef rhs) const override;
  std::unique_ptr<FactorisedMatrix> factorise_combination(double a_m, double a_c, double a_k) const override;

 private:
  Eigen::SparseMatrix<double> mass_, damping_, stiffness_;
  std::unique_ptr<FactorisedMatrix> mass_factor_;
};

// Loaded-DOF forces f(t) (size nl), written into a preallocated vector so
// that stepping loops do not allocate. The function must not resize f.
using LoadFunction = std::function<void(double t, VectorXd& f)>;

}  // namespace railmodal::solver
