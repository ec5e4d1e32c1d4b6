// OpenBLAS level-3 kernels on Eigen column-major blocks: the tall products with mode sets and Krylov bases
// (n x m by n x b) run at twice the speed of Eigen's portable kernel (built without AVX) and on
// OpenBLAS's threads, not Eigen's OpenMP ones, which on a loaded machine wait for each other.
#pragma once

#include <cblas.h>

#include <Eigen/Dense>

namespace railmodal::modal::blas {

using Columns = Eigen::Ref<const Eigen::MatrixXd>;

// C ← α op(A) B + β C; an empty product leaves C.
void gemm(CBLAS_TRANSPOSE op, double alpha, const Columns& a, const Columns& b, double beta,
          Eigen::Ref<Eigen::MatrixXd> c);

// Aᵀ B and A B.
Eigen::MatrixXd transposed_product(const Columns& a, const Columns& b);
Eigen::MatrixXd product(const Columns& a, const Columns& b);

// Y ← Y − A C.
void subtract_product(Eigen::Ref<Eigen::MatrixXd> y, const Columns& a, const Columns& c);

// Y ← Y R⁻¹ in place, R upper triangular (square, Y's column count).
void solve_upper_on_right(const Columns& r, Eigen::Ref<Eigen::MatrixXd> y);

// OpenBLAS's thread count (OPENBLAS_NUM_THREADS, else the cores).
int threads();

// OpenBLAS and Eigen on one thread each while it lives (work split between threads of the caller's own),
// the previous thread counts restored after. Both settings are process-wide: one at a time.
class SerialKernels {
 public:
  SerialKernels();
  ~SerialKernels();
  SerialKernels(const SerialKernels&) = delete;
  SerialKernels& operator=(const SerialKernels&) = delete;

 private:
  int blas_threads_, eigen_threads_;
};

}  // namespace railmodal::modal::blas
