// Spectrum-slicing shift-invert Lanczos solver (docs/formulation.md §2.6,
// eqs. 2.6a–2.6f) against the dense solver it was not derived from, on the
// cyclic beam (exact pairs) and a free-free beam (two zero modes): same ω,
// residuals and M-orthonormality, single shift = sliced, block Lanczos = ARPACK,
// the inertia count against the dense count, and a sabotaged slice caught by the inertia check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "mesher/beam_mesh.hpp"
#include "modal/eigensolver.hpp"
#include "modal/fe_model.hpp"
#include "modal/slicing_eigensolver.hpp"

namespace railmodal::modal {
namespace {

constexpr double kLength = 42.0;
constexpr Eigen::Index kModes = 300;

struct Reference {
  FeModel fe;
  SparseMatrix stiffness;
  EigenPairs dense;  // all modes
};

const Reference& cyclic_beam() {
  static const Reference reference = [] {
    Reference r{assemble_beam(mesher::uniform_cyclic_mesh(kLength, 400), BeamProperties{}), {}, {}};
    r.stiffness = r.fe.K + r.fe.Kw;
    ModeSelection all;
    all.count = r.fe.dof_count();
    r.dense = DenseEigensolver{}.lowest_modes(r.stiffness, r.fe.M, all);
    return r;
  }();
  return reference;
}

EigenPairs sliced(const Reference& r, Eigen::Index modes_per_slice, Eigen::Index count = kModes) {
  ModeSelection selection;
  selection.count = count;
  return SlicingEigensolver({.modes_per_slice = modes_per_slice})
      .lowest_modes(r.stiffness, r.fe.M, selection);
}

// The dense solver's ω² carries an absolute error ~ c ε λ_max (Cholesky of M,
// tridiagonal QR); the shift-invert ω² the much smaller ~ ε |λ − σ|. Relative to
// ω: δω/ω = δλ/(2λ). 1e-10 unless the dense round-off is larger.
double omega_tolerance(const EigenPairs& dense, Eigen::Index r) {
  const double lambda_max = std::pow(dense.omega.maxCoeff(), 2);
  const double dense_round_off = 10 * std::numeric_limits<double>::epsilon() * lambda_max;
  return std::max(1e-10, dense_round_off / (2 * std::pow(dense.omega(r), 2)));
}

void expect_same_omega(const EigenPairs& expected, const EigenPairs& actual, const EigenPairs& dense) {
  ASSERT_EQ(actual.omega.size(), expected.omega.size());
  for (Eigen::Index r = 0; r < expected.omega.size(); ++r) {
    EXPECT_NEAR(actual.omega(r) / expected.omega(r), 1.0, omega_tolerance(dense, r)) << "mode " << r;
  }
}

TEST(SlicingEigensolver, MatchesTheDenseSolverAcrossSeveralSlices) {
  const Reference& r = cyclic_beam();
  const EigenPairs modes = sliced(r, 60);  // ~5 slices
  const EigenPairs dense{r.dense.omega.head(kModes), r.dense.shapes.leftCols(kModes)};
  expect_same_omega(dense, modes, r.dense);
  const ModeQuality quality = mode_quality(r.stiffness, r.fe.M, modes);
  std::printf("sliced, 300 modes: max backward error %.2e, M-orthonormality error %.2e, omega_300 = %.6e\n",
              quality.max_backward_error, quality.orthonormality_error, modes.omega(kModes - 1));
  // A backward-stable solve gives ~ n ε = 2e-13; 1e-10 leaves room, far below 1e-8 of require_accurate.
  EXPECT_LT(quality.max_backward_error, 1e-10);
  EXPECT_LT(quality.orthonormality_error, 1e-10);
}

// The block Lanczos backend (`--lanczos block`, eq. 2.6g) against ARPACK's (eq. 2.6c): same modes, and the
// same subspace beyond the pairs the boundary may cut (as in SingleShiftEqualsSlicedRun).
TEST(SlicingEigensolver, BlockAndArpackBackendsAgree) {
  const Reference& r = cyclic_beam();
  ModeSelection selection;
  selection.count = kModes;
  using Lanczos = SlicingOptions::Lanczos;
  const EigenPairs arpack = SlicingEigensolver({.modes_per_slice = 60, .lanczos = Lanczos::arpack})
                                .lowest_modes(r.stiffness, r.fe.M, selection);
  for (const Eigen::Index block_size : {4, 16}) {
    const EigenPairs block =
        SlicingEigensolver({.modes_per_slice = 60, .lanczos = Lanczos::block, .block_size = block_size})
            .lowest_modes(r.stiffness, r.fe.M, selection);
    expect_same_omega(arpack, block, r.dense);
    const ModeQuality quality = mode_quality(r.stiffness, r.fe.M, block);
    EXPECT_LT(quality.max_backward_error, 1e-10);  // as in the first test
    EXPECT_LT(quality.orthonormality_error, 1e-10);
    const Eigen::MatrixXd cross =
        block.shapes.leftCols(kModes - 1).transpose() * (r.fe.M * arpack.shapes.leftCols(kModes - 1));
    const Eigen::VectorXd singular = Eigen::JacobiSVD<Eigen::MatrixXd>(cross).singularValues();
    EXPECT_NEAR(singular.minCoeff(), 1.0, 1e-9) << "block size " << block_size;
  }
}

// The merge's final Cholesky–QR (eq. 2.6f) on exact modes mixed by a small E: Φ = Φ₀(I + E) = Φ₀ Q R with
// Q orthogonal. To first order Q = I + E_lower − E_lowerᵀ: in ascending order mode j keeps exactly its
// components on the modes above it (E_kj, k > j), which a symmetric (Löwdin) orthonormalisation would
// halve, and becomes M-orthonormal to round-off.
TEST(SlicingEigensolver, FinalOrthonormalisationIsCholeskyQrInAscendingOrder) {
  const Reference& r = cyclic_beam();
  constexpr Eigen::Index kCount = 120;
  constexpr double kMixing = 1e-7;  // the coupling ~ residual / gap of modes from separate runs, and more
  const Eigen::MatrixXd exact = r.dense.shapes.leftCols(kCount);
  const Eigen::MatrixXd mixing = kMixing * Eigen::MatrixXd::Random(kCount, kCount);
  Eigen::MatrixXd phi = exact * (Eigen::MatrixXd::Identity(kCount, kCount) + mixing);
  m_orthonormalise_ascending(r.fe.M, phi);
  const Eigen::MatrixXd q = exact.transpose() * (r.fe.M * phi);
  // The Gram matrix carries ~ √n ε (800 DOFs) of round-off, the exact modes' own M-orthonormality
  // ~1e-13 (the dense solver's): 1e-12.
  const Eigen::MatrixXd gram = phi.transpose() * (r.fe.M * phi);
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(kCount, kCount)).cwiseAbs().maxCoeff(), 1e-12);
  // Second order in E: ~ kCount kMixing² = 1.2e-12, plus the round-off above.
  double worst = 0.0;
  for (Eigen::Index j = 0; j < kCount; ++j) {
    for (Eigen::Index k = j + 1; k < kCount; ++k) worst = std::max(worst, std::abs(q(k, j) - mixing(k, j)));
  }
  EXPECT_LT(worst, 1e-11);
  Eigen::MatrixXd dependent = exact.leftCols(3);
  dependent.col(2) = dependent.col(1);
  EXPECT_THROW(m_orthonormalise_ascending(r.fe.M, dependent), NumericalError);
}

TEST(SlicingEigensolver, KeepsTheExactPairsOfTheCyclicBeam) {
  const EigenPairs modes = sliced(cyclic_beam(), 60);
  // Mode 0 is the single translation; then cos/sin pairs of equal ω (§2.6).
  // Each ω² carries δλ/λ ≲ η (‖K‖/(λ‖M‖) + 1) with backward error η ~ 1e-13 (first test): 1e-10 covers it.
  for (Eigen::Index k = 1; k + 1 < kModes; k += 2) {
    EXPECT_NEAR(modes.omega(k + 1) / modes.omega(k), 1.0, 1e-10) << "pair at mode " << k;
  }
}

TEST(SlicingEigensolver, SingleShiftEqualsSlicedRun) {
  const Reference& r = cyclic_beam();
  const EigenPairs single = sliced(r, 2 * kModes);  // one slice holds all 300
  const EigenPairs slices = sliced(r, 40);
  expect_same_omega(single, slices, r.dense);
  // Same subspace: the modes of one solve are M-orthogonal to the other's beyond
  // their own (pair) cluster, so ΦₛᵀMΦ₁ is block diagonal with orthogonal blocks:
  // its singular values are all 1. Mode 299 opens the pair (299, 300) the count
  // cuts, an arbitrary vector of that pair in each run: compare the first 299.
  const Eigen::MatrixXd cross =
      slices.shapes.leftCols(kModes - 1).transpose() * (r.fe.M * single.shapes.leftCols(kModes - 1));
  const Eigen::VectorXd singular = Eigen::JacobiSVD<Eigen::MatrixXd>(cross).singularValues();
  EXPECT_NEAR(singular.maxCoeff(), 1.0, 1e-9);
  EXPECT_NEAR(singular.minCoeff(), 1.0, 1e-9);
}

TEST(SlicingEigensolver, InertiaCountEqualsTheDenseCount) {
  const Reference& r = cyclic_beam();
  const Eigen::VectorXd lambda = r.dense.omega.array().square();
  auto dense_count = [&](double sigma) { return (lambda.array() < sigma).count(); };
  // Between a pair and the next mode, just below and above a pair. The dense
  // λ are accurate to ~1e-6 relative here (ε‖K‖‖M⁻¹‖ of its Cholesky of M, with
  // the h²-scaled rotation DOFs), so σ keeps 1e-4 from them.
  // k even: mode k closes a pair (or is the translation), mode k + 1 opens the next.
  for (const Eigen::Index k : {0, 2, 10, 12, 100, 298, 500}) {
    for (const double sigma :
         {0.5 * (lambda(k) + lambda(k + 1)), lambda(k + 1) * (1 - 1e-4), lambda(k) * (1 + 1e-4)}) {
      EXPECT_EQ(count_eigenvalues_below(r.stiffness, r.fe.M, sigma), dense_count(sigma))
          << "sigma = " << sigma << " near mode " << k;
    }
  }
  EXPECT_EQ(count_eigenvalues_below(r.stiffness, r.fe.M, -1.0), 0);
  EXPECT_EQ(count_eigenvalues_below(r.stiffness, r.fe.M, 2 * lambda.maxCoeff()), r.fe.dof_count());
}

TEST(SlicingEigensolver, SabotagedSliceIsCaughtByTheInertiaCount) {
  const Reference& r = cyclic_beam();
  ModeSelection selection;
  selection.count = kModes;
  const SlicingEigensolver solver({.modes_per_slice = 60, .sabotage_slice = 1});
  try {
    solver.lowest_modes(r.stiffness, r.fe.M, selection);
    FAIL() << "a mode dropped from slice 2 went unnoticed";
  } catch (const NumericalError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("slice 2"), std::string::npos) << message;
    EXPECT_NE(message.find("inertia count"), std::string::npos) << message;
  }
}

TEST(SlicingEigensolver, SelectsByMaximumFrequency) {
  const Reference& r = cyclic_beam();
  const double f_max = 0.5 * (r.dense.omega(200) + r.dense.omega(201)) / (2 * std::numbers::pi);
  ModeSelection selection;
  selection.max_frequency_hz = f_max;
  const EigenPairs modes =
      SlicingEigensolver({.modes_per_slice = 70}).lowest_modes(r.stiffness, r.fe.M, selection);
  EXPECT_EQ(modes.omega.size(), 201);
}

// Free-free Euler–Bernoulli beam (no bed, open mesh): two rigid-body modes
// (translation, rotation) at ω = 0, then ω₃ = (β₁/L)² √(EI/ρA), β₁ = 4.730041.
TEST(SlicingEigensolver, FreeFreeBeamHasTwoZeroModes) {
  constexpr int kElements = 200;
  constexpr double kSegment = 6.0;
  mesher::BeamMesh mesh;
  mesh.x = Eigen::VectorXd::LinSpaced(kElements + 1, -kSegment / 2, kSegment / 2);
  mesh.elements.resize(kElements, 2);
  for (int e = 0; e < kElements; ++e) mesh.elements.row(e) << e, e + 1;
  mesh.contact_node = kElements / 2;
  mesh.length = kSegment;
  mesh.cyclic = false;
  BeamProperties free;
  free.bed_stiffness = free.bed_damping = 0.0;
  const FeModel fe = assemble_beam(mesh, free);
  const SparseMatrix stiffness = fe.K + fe.Kw;
  ModeSelection selection;
  selection.count = 40;
  const EigenPairs modes =
      SlicingEigensolver({.modes_per_slice = 15}).lowest_modes(stiffness, fe.M, selection);
  const double omega_1 =
      std::pow(4.730040745 / kSegment, 2) * std::sqrt(free.bending_stiffness() / free.mass_per_length);
  // Zero modes: |ω²| ~ ε ‖K‖/‖M‖ round-off, i.e. ω below ~1e-4 ω₁ here.
  EXPECT_LT(modes.omega(0), 1e-4 * omega_1);
  EXPECT_LT(modes.omega(1), 1e-4 * omega_1);
  // 200 Hermite elements: the first flexible mode is converged far below 1e-8.
  EXPECT_NEAR(modes.omega(2) / omega_1, 1.0, 1e-8);
  ModeSelection all;
  all.count = fe.dof_count();
  const EigenPairs dense = DenseEigensolver{}.lowest_modes(stiffness, fe.M, all);
  for (Eigen::Index k = 2; k < 40; ++k) {
    EXPECT_NEAR(modes.omega(k) / dense.omega(k), 1.0, omega_tolerance(dense, k)) << "mode " << k;
  }
  const ModeQuality quality = mode_quality(stiffness, fe.M, modes);
  EXPECT_LT(quality.max_backward_error, 1e-10);
  EXPECT_LT(quality.orthonormality_error, 1e-10);
}

}  // namespace
}  // namespace railmodal::modal
