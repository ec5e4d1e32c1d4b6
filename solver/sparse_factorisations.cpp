#include "solver/sparse_factorisations.hpp"

#include <cholmod.h>
#include <umfpack.h>

#include <limits>
#include <vector>

#include "common/error.hpp"

namespace railmodal::solver {
namespace {

using SparseMatrixD = Eigen::SparseMatrix<double>;

// Non-owning CHOLMOD views of Eigen storage (compressed, column-major, int).
cholmod_sparse lower_triangle_view(SparseMatrixD& matrix) {
  cholmod_sparse view{};
  view.nrow = static_cast<size_t>(matrix.rows());
  view.ncol = static_cast<size_t>(matrix.cols());
  view.nzmax = static_cast<size_t>(matrix.nonZeros());
  view.p = matrix.outerIndexPtr();
  view.i = matrix.innerIndexPtr();
  view.x = matrix.valuePtr();
  view.stype = -1;  // symmetric, lower triangle stored/used
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

cholmod_dense vector_view(double* data, Index size) {
  cholmod_dense view{};
  view.nrow = view.nzmax = view.d = static_cast<size_t>(size);
  view.ncol = 1;
  view.x = data;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  return view;
}

class CholmodFactor final : public FactorisedMatrix {
 public:
  CholmodFactor(const SparseMatrixD& spd, const std::string& what) {
    SparseMatrixD matrix = spd;
    matrix.makeCompressed();
    cholmod_start(&common_);
    common_.print = 0;  // failures are reported by the exception below
    // Supernodal is always LL' and stops at a non-positive pivot; the
    // simplicial default is LDL', which factors indefinite matrices too.
    common_.supernodal = CHOLMOD_SUPERNODAL;
    cholmod_sparse view = lower_triangle_view(matrix);
    factor_ = cholmod_analyze(&view, &common_);
    const bool factorised = factor_ != nullptr && cholmod_factorize(&view, factor_, &common_) != 0;
    if (!factorised || factor_->minor < factor_->n) {
      const std::string detail =
          factorised ? "leading minor " + std::to_string(factor_->minor + 1) + " is not positive"
                     : "CHOLMOD status " + std::to_string(common_.status);
      release();
      throw NumericalError(what +
                           ": Cholesky factorisation failed, the matrix is not symmetric positive "
                           "definite (" +
                           detail + ")");
    }
  }
  ~CholmodFactor() override { release(); }
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  // cholmod_solve2 allocates x_, y_, e_ on the first call and reuses them.
  void solve_in_place(VectorRef rhs) const override {
    cholmod_dense b = vector_view(rhs.data(), rhs.size());
    if (!cholmod_solve2(CHOLMOD_A, factor_, &b, nullptr, &x_, nullptr, &y_, &e_, &common_))
      throw NumericalError("CHOLMOD solve failed (status " + std::to_string(common_.status) + ")");
    rhs = Eigen::Map<const VectorXd>(static_cast<const double*>(x_->x), rhs.size());
  }

 private:
  void release() {
    cholmod_free_dense(&x_, &common_);
    cholmod_free_dense(&y_, &common_);
    cholmod_free_dense(&e_, &common_);
    cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }

  mutable cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  mutable cholmod_dense* x_ = nullptr;
  mutable cholmod_dense* y_ = nullptr;
  mutable cholmod_dense* e_ = nullptr;
};

class UmfpackFactor final : public FactorisedMatrix {
 public:
  UmfpackFactor(const SparseMatrixD& matrix, const std::string& what) : matrix_(matrix) {
    matrix_.makeCompressed();
    const int n = static_cast<int>(matrix_.rows());
    umfpack_di_defaults(control_);
    void* symbolic = nullptr;
    int status = umfpack_di_symbolic(n, n, matrix_.outerIndexPtr(), matrix_.innerIndexPtr(),
                                     matrix_.valuePtr(), &symbolic, control_, info_);
    if (status == UMFPACK_OK)
      status = umfpack_di_numeric(matrix_.outerIndexPtr(), matrix_.innerIndexPtr(), matrix_.valuePtr(),
                                  symbolic, &numeric_, control_, info_);
    umfpack_di_free_symbolic(&symbolic);
    if (status != UMFPACK_OK || !(info_[UMFPACK_RCOND] > std::numeric_limits<double>::epsilon())) {
      umfpack_di_free_numeric(&numeric_);
      throw NumericalError(what +
                           ": LU factorisation failed, the matrix is singular or nearly so (UMFPACK "
                           "status " +
                           std::to_string(status) + ", reciprocal condition estimate " +
                           std::to_string(info_[UMFPACK_RCOND]) + ")");
    }
    index_workspace_.resize(static_cast<size_t>(n));
    workspace_.resize(5 * matrix_.rows());  // 5 n: with iterative refinement (umfpack_wsolve.h)
    rhs_copy_.resize(matrix_.rows());
  }
  ~UmfpackFactor() override { umfpack_di_free_numeric(&numeric_); }
  UmfpackFactor(const UmfpackFactor&) = delete;
  UmfpackFactor& operator=(const UmfpackFactor&) = delete;

  // umfpack_di_wsolve needs distinct right-hand side and solution arrays.
  void solve_in_place(VectorRef rhs) const override {
    rhs_copy_ = rhs;
    const int status = umfpack_di_wsolve(UMFPACK_A, matrix_.outerIndexPtr(), matrix_.innerIndexPtr(),
                                         matrix_.valuePtr(), rhs.data(), rhs_copy_.data(), numeric_, control_,
                                         info_, index_workspace_.data(), workspace_.data());
    if (status != UMFPACK_OK)
      throw NumericalError("UMFPACK solve failed (status " + std::to_string(status) + ")");
  }

 private:
  SparseMatrixD matrix_;  // kept for iterative refinement
  void* numeric_ = nullptr;
  double control_[UMFPACK_CONTROL];
  mutable double info_[UMFPACK_INFO];
  mutable std::vector<int> index_workspace_;
  mutable VectorXd workspace_, rhs_copy_;
};

}  // namespace

std::unique_ptr<FactorisedMatrix> factorise_cholmod(const SparseMatrixD& spd, const std::string& what) {
  return std::make_unique<CholmodFactor>(spd, what);
}

std::unique_ptr<FactorisedMatrix> factorise_umfpack(const SparseMatrixD& matrix, const std::string& what) {
  return std::make_unique<UmfpackFactor>(matrix, what);
}

}  // namespace railmodal::solver
