#include "solver/second_order_system.hpp"

#include <limits>
#include <string>

#include "common/error.hpp"
#include "solver/sparse_factorisations.hpp"

namespace railmodal::solver {
namespace {

std::string shape_of(Index rows, Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

void require_shape(const std::string& what, Index rows, Index cols, Index expected_rows,
                   Index expected_cols) {
  if (rows != expected_rows || cols != expected_cols)
    throw InputError("second-order system: " + what + " is " + shape_of(rows, cols) + ", expected " +
                     shape_of(expected_rows, expected_cols));
}

template <typename Matrix>
void require_operator_shapes(Index n, const Matrix& stiffness, const Matrix& damping) {
  require_shape("stiffness K", stiffness.rows(), stiffness.cols(), n, n);
  require_shape("damping C", damping.rows(), damping.cols(), n, n);
}

// Dense LU with an allocation-free solve: the row permutation goes through a
// preallocated scratch vector, the triangular solves work in place.
class DenseLuFactor final : public FactorisedMatrix {
 public:
  explicit DenseLuFactor(const MatrixXd& matrix) : lu_(matrix), scratch_(matrix.rows()) {
    if (!(lu_.rcond() > std::numeric_limits<double>::epsilon()))
      throw NumericalError(
          "dense system: the combination a_m M + a_c C + a_k K is singular (reciprocal "
          "condition estimate " +
          std::to_string(lu_.rcond()) + ")");
  }
  void solve_in_place(VectorRef rhs) const override {
    scratch_.noalias() = lu_.permutationP() * rhs;
    lu_.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(scratch_);
    lu_.matrixLU().triangularView<Eigen::Upper>().solveInPlace(scratch_);
    rhs = scratch_;
  }

 private:
  Eigen::PartialPivLU<MatrixXd> lu_;
  mutable VectorXd scratch_;
};

}  // namespace

SecondOrderSystem::SecondOrderSystem(Index size, MatrixXd load, MatrixXd output_rows,
                                     MatrixXd static_correction)
    : size_(size),
      load_(std::move(load)),
      output_rows_(std::move(output_rows)),
      static_correction_(std::move(static_correction)) {
  require_shape("load matrix B", load_.rows(), load_.cols(), size_, load_.cols());
  require_shape("output rows Y", output_rows_.rows(), output_rows_.cols(), output_rows_.rows(), size_);
  if (static_correction_.size() != 0)
    require_shape("static correction R", static_correction_.rows(), static_correction_.cols(),
                  output_rows_.rows(), load_.cols());
}

MatrixXd SecondOrderSystem::state_matrix() const {
  const Index n = size_;
  MatrixXd a = MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  VectorXd unit = VectorXd::Zero(n), column(n);
  for (Index j = 0; j < n; ++j) {
    unit(j) = 1.0;
    stiffness_times(unit, column);
    mass_solve_in_place(column);
    a.col(j).tail(n) = -column;
    damping_times(unit, column);
    mass_solve_in_place(column);
    a.col(n + j).tail(n) = -column;
    unit(j) = 0.0;
  }
  return a;
}

MatrixXd SecondOrderSystem::mass_inverse_load() const {
  MatrixXd result = load_;
  for (Index j = 0; j < result.cols(); ++j) mass_solve_in_place(result.col(j));
  return result;
}

// ---- dense ----

DenseSecondOrderSystem::DenseSecondOrderSystem(MatrixXd mass, MatrixXd damping, MatrixXd stiffness,
                                               MatrixXd load, MatrixXd output_rows,
                                               MatrixXd static_correction)
    : SecondOrderSystem(stiffness.rows(), std::move(load), std::move(output_rows),
                        std::move(static_correction)),
      mass_(std::move(mass)),
      damping_(std::move(damping)),
      stiffness_(std::move(stiffness)) {
  require_operator_shapes(size(), stiffness_, damping_);
  if (mass_.size() == 0) return;
  require_shape("mass M", mass_.rows(), mass_.cols(), size(), size());
  mass_factor_.compute(mass_);
  if (mass_factor_.info() != Eigen::Success)
    throw InputError("dense system: mass M is not symmetric positive definite (Cholesky failed)");
}

void DenseSecondOrderSystem::damping_times(ConstVectorRef v, VectorRef out) const {
  out.noalias() = damping_ * v;
}

void DenseSecondOrderSystem::stiffness_times(ConstVectorRef q, VectorRef out) const {
  out.noalias() = stiffness_ * q;
}

void DenseSecondOrderSystem::mass_solve_in_place(VectorRef rhs) const {
  if (mass_.size() != 0) mass_factor_.solveInPlace(rhs);
}

std::unique_ptr<FactorisedMatrix> DenseSecondOrderSystem::factorise_combination(double a_m, double a_c,
                                                                                double a_k) const {
  MatrixXd combination = a_c * damping_ + a_k * stiffness_;
  if (mass_.size() == 0)
    combination.diagonal().array() += a_m;
  else
    combination += a_m * mass_;
  return std::make_unique<DenseLuFactor>(combination);
}

// ---- sparse ----

SparseSecondOrderSystem::SparseSecondOrderSystem(Eigen::SparseMatrix<double> mass,
                                                 Eigen::SparseMatrix<double> damping,
                                                 Eigen::SparseMatrix<double> stiffness, MatrixXd load,
                                                 MatrixXd output_rows, MatrixXd static_correction)
    : SecondOrderSystem(stiffness.rows(), std::move(load), std::move(output_rows),
                        std::move(static_correction)),
      mass_(std::move(mass)),
      damping_(std::move(damping)),
      stiffness_(std::move(stiffness)) {
  require_operator_shapes(size(), stiffness_, damping_);
  require_shape("mass M", mass_.rows(), mass_.cols(), size(), size());
  mass_factor_ = factorise_cholmod(mass_, "sparse system: mass M");
}

SparseSecondOrderSystem::~SparseSecondOrderSystem() = default;

void SparseSecondOrderSystem::damping_times(ConstVectorRef v, VectorRef out) const {
  out.noalias() = damping_ * v;
}

void SparseSecondOrderSystem::stiffness_times(ConstVectorRef q, VectorRef out) const {
  out.noalias() = stiffness_ * q;
}

void SparseSecondOrderSystem::mass_solve_in_place(VectorRef rhs) const {
  mass_factor_->solve_in_place(rhs);
}

std::unique_ptr<FactorisedMatrix> SparseSecondOrderSystem::factorise_combination(double a_m, double a_c,
                                                                                 double a_k) const {
  const Eigen::SparseMatrix<double> combination = a_m * mass_ + a_c * damping_ + a_k * stiffness_;
  return factorise_umfpack(combination, "sparse system: a_m M + a_c C + a_k K");
}

}  // namespace railmodal::solver
