#include "modal/blas.hpp"

namespace railmodal::modal::blas {

void gemm(CBLAS_TRANSPOSE op, double alpha, const Columns& a, const Columns& b, double beta,
          Eigen::Ref<Eigen::MatrixXd> c) {
  const Eigen::Index inner = op == CblasTrans ? a.rows() : a.cols();
  if (c.size() == 0) return;
  if (inner ==
      0) {  // an empty sum: C = beta C (C may be uninitialised when beta = 0, e.g. Phi^T A Phi of A = 0)
    if (beta == 0.0)
      c.setZero();
    else
      c *= beta;
    return;
  }
  cblas_dgemm(CblasColMajor, op, CblasNoTrans, c.rows(), c.cols(), inner, alpha, a.data(), a.outerStride(),
              b.data(), b.outerStride(), beta, c.data(), c.outerStride());
}

Eigen::MatrixXd transposed_product(const Columns& a, const Columns& b) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(a.cols(), b.cols());
  gemm(CblasTrans, 1.0, a, b, 0.0, c);
  return c;
}

Eigen::MatrixXd product(const Columns& a, const Columns& b) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(a.rows(), b.cols());
  gemm(CblasNoTrans, 1.0, a, b, 0.0, c);
  return c;
}

void subtract_product(Eigen::Ref<Eigen::MatrixXd> y, const Columns& a, const Columns& c) {
  gemm(CblasNoTrans, -1.0, a, c, 1.0, y);
}

void solve_upper_on_right(const Columns& r, Eigen::Ref<Eigen::MatrixXd> y) {
  if (y.size() == 0) return;
  cblas_dtrsm(CblasColMajor, CblasRight, CblasUpper, CblasNoTrans, CblasNonUnit, y.rows(), y.cols(), 1.0,
              r.data(), r.outerStride(), y.data(), y.outerStride());
}

int threads() {
  return openblas_get_num_threads();
}

SerialKernels::SerialKernels()
    : blas_threads_(openblas_get_num_threads()), eigen_threads_(Eigen::nbThreads()) {
  openblas_set_num_threads(1);
  Eigen::setNbThreads(1);
}

SerialKernels::~SerialKernels() {
  openblas_set_num_threads(blas_threads_);
  Eigen::setNbThreads(eigen_threads_);
}

}  // namespace railmodal::modal::blas
