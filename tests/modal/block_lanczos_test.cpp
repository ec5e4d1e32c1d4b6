// Block shift-invert Lanczos (docs/formulation.md §2.6, eq. 2.6g) on a pencil with exactly repeated
// eigenvalues: trilinear (Q1) elements of the Laplacian on the unit cube, N³ interior nodes, whose
// eigenvalues λ = μ_i + μ_j + μ_k come in multiplicities 1, 3 and 6 (cube symmetry), against the dense
// solver and that closed form: the nev nearest the shift with full multiplicity, residuals,
// M-orthonormality, a basis that fills the whole space, and reproducible runs.
#include <gtest/gtest.h>

#include <unsupported/Eigen/KroneckerProduct>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "common/error.hpp"
#include "modal/block_lanczos.hpp"
#include "modal/eigensolver.hpp"
#include "modal/shifted_pencil.hpp"
#include "tests/modal/tridiagonal.hpp"

namespace railmodal::modal {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

using railmodal::testing::tridiagonal;

// K = L⊗M₁⊗M₁ + M₁⊗L⊗M₁ + M₁⊗M₁⊗L, M = M₁⊗M₁⊗M₁ with L = tridiag(−1, 2, −1), M₁ = tridiag(1, 4, 1)/6,
// and the exact spectrum μ_i + μ_j + μ_k, μ_i = 6(1 − cos θ_i)/(2 + cos θ_i), θ_i = iπ/(N + 1).
struct Cube {
  Sparse stiffness, mass;
  std::vector<double> exact;  // ascending
};

Cube q1_cube(int n) {
  const Sparse l = tridiagonal(n, -1.0, 2.0), m1 = tridiagonal(n, 1.0 / 6, 4.0 / 6);
  Cube cube;
  cube.stiffness = Sparse(Eigen::kroneckerProduct(l, Eigen::kroneckerProduct(m1, m1))) +
                   Sparse(Eigen::kroneckerProduct(m1, Eigen::kroneckerProduct(l, m1))) +
                   Sparse(Eigen::kroneckerProduct(m1, Eigen::kroneckerProduct(m1, l)));
  cube.mass = Eigen::kroneckerProduct(m1, Eigen::kroneckerProduct(m1, m1));
  std::vector<double> mu(n);
  for (int i = 0; i < n; ++i) {
    const double c = std::cos((i + 1) * std::numbers::pi / (n + 1));
    mu[i] = 6 * (1 - c) / (2 + c);
  }
  for (double a : mu)
    for (double b : mu)
      for (double c : mu) cube.exact.push_back(a + b + c);
  std::sort(cube.exact.begin(), cube.exact.end());
  return cube;
}

// A shift in the middle of the first gap between distinct eigenvalues from index k on: never (near) an
// eigenvalue, where K − σM is singular and OP's θ_max unbounded.
double shift_in_gap(const std::vector<double>& exact, size_t k) {
  while (exact[k + 1] - exact[k] < 1e-3 * exact[k]) ++k;
  return 0.5 * (exact[k] + exact[k + 1]);
}

// The nev eigenvalues nearest σ, ascending.
std::vector<double> nearest(std::vector<double> lambda, double sigma, Eigen::Index nev) {
  std::stable_sort(lambda.begin(), lambda.end(),
                   [&](double a, double b) { return std::abs(a - sigma) < std::abs(b - sigma); });
  lambda.resize(nev);
  std::sort(lambda.begin(), lambda.end());
  return lambda;
}

// Groups values equal to 1e-9 relative (the exact multiplicities are exact to round-off, the gaps
// between distinct values of the cube are > 1e-4 relative): value → multiplicity.
std::map<double, int> multiplicities(const std::vector<double>& ascending) {
  std::map<double, int> groups;
  double head = -1.0;
  for (double value : ascending) {
    if (groups.empty() || value - head > 1e-9 * std::abs(value)) head = value;
    ++groups[head];
  }
  return groups;
}

struct Solution {
  Pairs pairs;
  long long solves = 0;
};

Solution run(const Cube& cube, double sigma, Eigen::Index nev, Eigen::Index block_size) {
  ShiftedPencil pencil(cube.stiffness, cube.mass);
  pencil.factorize(sigma);
  Solution result{block_nearest_eigenpairs(pencil, cube.mass, nev, {.block_size = block_size}), 0};
  result.solves = pencil.solves();
  return result;
}

// Backward error of each pair (§2.7) and max |ΦᵀMΦ − I|.
void expect_accurate(const Cube& cube, const Pairs& pairs) {
  const double k_norm = one_norm(cube.stiffness), m_norm = one_norm(cube.mass);
  for (Eigen::Index r = 0; r < pairs.lambda.size(); ++r) {
    const Eigen::VectorXd phi = pairs.vectors.col(r);
    const double lambda = pairs.lambda(r);
    const double backward = (cube.stiffness * phi - lambda * (cube.mass * phi)).norm() /
                            ((k_norm + std::abs(lambda) * m_norm) * phi.norm());
    // tol = 1e-12 on ‖OP y − θ y‖ / |θ| bounds the backward error by ~1e-12 (κ of the shift aside);
    // 1e-10 leaves room and is far below the 1e-8 acceptance of require_accurate.
    EXPECT_LT(backward, 1e-10) << "pair " << r << ", lambda = " << lambda;
  }
  const Eigen::MatrixXd gram = pairs.vectors.transpose() * (cube.mass * pairs.vectors);
  // Full reorthogonalisation keeps the basis M-orthonormal to ~ n ε.
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(BlockLanczos, FindsTheNearestEigenvaluesWithFullMultiplicity) {
  const Cube cube = q1_cube(10);  // 1000 DOFs
  ModeSelection all;
  all.count = cube.stiffness.rows();
  const Eigen::VectorXd dense = DenseEigensolver{}.lowest_modes(cube.stiffness, cube.mass, all).omega;
  std::vector<double> dense_lambda(dense.size());
  for (Eigen::Index r = 0; r < dense.size(); ++r) dense_lambda[r] = dense(r) * dense(r);
  // σ inside the spectrum (two-sided: eigenvalues nearest it on both sides).
  const double sigma = shift_in_gap(cube.exact, 299);
  constexpr Eigen::Index kNev = 120;
  const std::vector<double> expected = nearest(cube.exact, sigma, kNev);
  const std::vector<double> from_dense = nearest(dense_lambda, sigma, kNev);
  const Solution result =
      run(cube, sigma, kNev, 8);  // the block (8) is wider than the largest multiplicity (6)
  ASSERT_EQ(result.pairs.lambda.size(), kNev);
  std::vector<double> found(result.pairs.lambda.data(), result.pairs.lambda.data() + kNev);
  for (Eigen::Index r = 0; r < kNev; ++r) {
    // Shift-invert λ carry ~ ε |λ − σ| / tol-level errors, the dense ones ~ ε λ_max: 1e-10 covers both.
    EXPECT_NEAR(found[r] / expected[r], 1.0, 1e-10) << "mode " << r;
    EXPECT_NEAR(found[r] / from_dense[r], 1.0, 1e-10) << "mode " << r;
  }
  const std::map<double, int> exact_groups = multiplicities(expected), found_groups = multiplicities(found);
  EXPECT_EQ(found_groups.size(), exact_groups.size());
  int sixfold = 0;
  for (auto e = exact_groups.begin(), f = found_groups.begin();
       e != exact_groups.end() && f != found_groups.end(); ++e, ++f) {
    EXPECT_EQ(f->second, e->second) << "multiplicity at lambda = " << e->first;
    sixfold += e->second == 6;
  }
  EXPECT_GT(sixfold, 0) << "the window holds no sixfold eigenvalue: the test would not test";
  expect_accurate(cube, result.pairs);
}

TEST(BlockLanczos, ABasisFillingTheSpaceGivesEveryPair) {
  const Cube cube = q1_cube(5);  // 125 DOFs, nev + two blocks > n: the basis spans the space
  const double sigma = shift_in_gap(cube.exact, 9);
  constexpr Eigen::Index kNev = 120;
  const Solution result = run(cube, sigma, kNev, 8);
  const std::vector<double> expected = nearest(cube.exact, sigma, kNev);
  ASSERT_EQ(result.pairs.lambda.size(), kNev);
  for (Eigen::Index r = 0; r < kNev; ++r) {
    EXPECT_NEAR(result.pairs.lambda(r) / expected[r], 1.0, 1e-10) << "mode " << r;  // as above
  }
  expect_accurate(cube, result.pairs);
  // One pass over the space: the start block put into the range of OP, then the columns of the basis, no
  // restart.
  EXPECT_LE(result.solves, cube.stiffness.rows() + 8);
}

// A lower bound the nev nearest do not reach: nev grows in the same Krylov space until they do (eq. 2.6c),
// and what comes back is still exactly the nearest set, every eigenvalue between the bound and σ in it.
TEST(BlockLanczos, GrowsInPlaceUntilTheNearestReachTheBound) {
  const Cube cube = q1_cube(10);
  const double sigma = shift_in_gap(cube.exact, 299);
  constexpr Eigen::Index kNev = 40;
  // The reach of about 100 nearest, in the gap below the lowest of them (a bound on an eigenvalue would count
  // its computed copies on either side by round-off).
  const double reach = nearest(cube.exact, sigma, 100).front();
  const auto lowest = std::lower_bound(cube.exact.begin(), cube.exact.end(), reach * (1.0 - 1e-9));
  const double bound = 0.5 * (*std::prev(lowest) + *lowest);
  ShiftedPencil pencil(cube.stiffness, cube.mass);
  pencil.factorize(sigma);
  const Pairs pairs = block_nearest_eigenpairs(pencil, cube.mass, kNev, {}, bound);
  const Eigen::Index found = pairs.lambda.size();
  EXPECT_GT(found, kNev);
  EXPECT_LE(found, 200) << "grown past the bound's need (by halves from 40: at most 3 growths to 135)";
  const std::vector<double> expected = nearest(cube.exact, sigma, found);
  for (Eigen::Index r = 0; r < found; ++r) {
    EXPECT_NEAR(pairs.lambda(r) / expected[r], 1.0, 1e-10) << "mode " << r;  // as above
  }
  const auto between = [&](const auto& values) {
    return std::count_if(values.begin(), values.end(), [&](double l) { return l >= bound && l <= sigma; });
  };
  EXPECT_EQ(between(std::vector<double>(pairs.lambda.data(), pairs.lambda.data() + found)),
            between(cube.exact));
  expect_accurate(cube, pairs);
  // Without a bound: exactly the nev asked for.
  ShiftedPencil unbounded(cube.stiffness, cube.mass);
  unbounded.factorize(sigma);
  EXPECT_EQ(block_nearest_eigenpairs(unbounded, cube.mass, kNev).lambda.size(), kNev);
}

TEST(BlockLanczos, RunsAreReproducible) {
  const Cube cube = q1_cube(8);
  const double sigma = shift_in_gap(cube.exact, 99);
  const Solution first = run(cube, sigma, 60, 8), second = run(cube, sigma, 60, 8);
  EXPECT_EQ(first.solves, second.solves);
  ASSERT_EQ(first.pairs.lambda.size(), second.pairs.lambda.size());
  // The seeded start block and a fixed sequence of operations: the same numbers bit for bit.
  EXPECT_EQ((first.pairs.lambda - second.pairs.lambda).cwiseAbs().maxCoeff(), 0.0);
}

TEST(BlockLanczos, RejectsBadArguments) {
  const Cube cube = q1_cube(3);
  ShiftedPencil pencil(cube.stiffness, cube.mass);
  pencil.factorize(1.0);
  EXPECT_THROW(block_nearest_eigenpairs(pencil, cube.mass, 0), InputError);
  EXPECT_THROW(block_nearest_eigenpairs(pencil, cube.mass, 27), InputError);
  EXPECT_THROW(block_nearest_eigenpairs(pencil, cube.mass, 5, {.block_size = 0}), InputError);
}

}  // namespace
}  // namespace railmodal::modal
