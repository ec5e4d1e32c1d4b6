// Sparse direct factorisations behind FactorisedMatrix: CHOLMOD (symmetric
// positive definite) and UMFPACK (general square). Both solve through the
// libraries' reusable-workspace entry points (cholmod_solve2,
// umfpack_di_wsolve), so a solve inside a stepping loop does not allocate.
#pragma once

#include <Eigen/Sparse>
#include <memory>
#include <string>

#include "solver/second_order_system.hpp"

namespace railmodal::solver {

// Cholesky factorisation of the lower triangle of `spd`. Throws
// NumericalError naming `what` if the matrix is not positive definite.
std::unique_ptr<FactorisedMatrix> factorise_cholmod(const Eigen::SparseMatrix<double>& spd,
                                                    const std::string& what);

// LU factorisation of a general square matrix. Throws NumericalError naming
// `what` if the matrix is singular.
std::unique_ptr<FactorisedMatrix> factorise_umfpack(const Eigen::SparseMatrix<double>& matrix,
                                                    const std::string& what);

}  // namespace railmodal::solver
