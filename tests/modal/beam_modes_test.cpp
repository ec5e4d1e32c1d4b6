// Base modes of the cyclic beam (docs/formulation.md eq. 2.6) against the
// continuous beam on a Winkler bed, ω² = (EI κ⁴ + k)/ρA at κ = 2πn/L, and the
// projected reduced model (eqs. 2.7, 2.8).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "mesher/beam_mesh.hpp"
#include "modal/eigensolver.hpp"
#include "modal/reduced_model.hpp"

namespace railmodal::modal {
namespace {

constexpr double kLength = 42.0;

struct CyclicBeam {
  FeModel fe;
  EigenPairs modes;
};

CyclicBeam solve_cyclic_beam(int elements) {
  CyclicBeam beam{assemble_beam(mesher::uniform_cyclic_mesh(kLength, elements), BeamProperties{}), {}};
  ModeSelection all;
  all.count = beam.fe.dof_count();
  beam.modes = DenseEigensolver{}.lowest_modes(beam.fe.K + beam.fe.Kw, beam.fe.M, all);
  return beam;
}

// Relative error of the bending part of ω² for the pair of wavenumber index n:
// the bed term k/ρA is exact (Kw = (k/ρA) M), so the error is the element's.
double bending_error(const EigenPairs& modes, int n) {
  const BeamProperties p;
  const double kappa = 2.0 * std::numbers::pi * n / kLength;
  const double exact = p.bending_stiffness() * std::pow(kappa, 4) / p.mass_per_length;
  const double computed = std::pow(modes.omega(2 * n), 2) - p.bed_stiffness / p.mass_per_length;
  return computed / exact - 1.0;
}

TEST(BeamModes, TranslationModeSitsOnTheBed) {
  const CyclicBeam beam = solve_cyclic_beam(100);
  const BeamProperties p;
  // n = 0: rigid translation on the bed, ω² = k/ρA, the one single mode.
  EXPECT_NEAR(std::pow(beam.modes.omega(0), 2), p.bed_stiffness / p.mass_per_length,
              1e-10 * p.bed_stiffness / p.mass_per_length);
}

TEST(BeamModes, LowModesComeInPairsWithTheHermiteDispersionError) {
  const CyclicBeam beam = solve_cyclic_beam(100);
  const double h = kLength / 100;
  // Dense solver round-off in ω²: ~ ε ω²_max (absolute), i.e. relative to the
  // bending part of pair n: ε ω²_max / (EI κ⁴/ρA).
  const BeamProperties p;
  const double round_off_omega2 =
      50 * std::numeric_limits<double>::epsilon() * std::pow(beam.modes.omega.maxCoeff(), 2);
  for (int n = 1; n <= 10; ++n) {
    const double omega2_a = std::pow(beam.modes.omega(2 * n - 1), 2),
                 omega2_b = std::pow(beam.modes.omega(2 * n), 2);
    // cos and sin waves of one wavenumber: a double eigenvalue of the cyclic mesh.
    EXPECT_NEAR(omega2_a, omega2_b, round_off_omega2) << "pair " << n;
    // Bloch analysis of the Hermite cubic element on a uniform mesh: the
    // discrete ω² exceeds the exact bending term by (κh)⁴/720 (its h⁴ error),
    // less a higher-order term that is under 2 % of it for κh ≤ 0.63 (n ≤ 10).
    const double kappa = 2.0 * std::numbers::pi * n / kLength;
    const double predicted = std::pow(kappa * h, 4) / 720.0;
    const double slack = round_off_omega2 / (p.bending_stiffness() * std::pow(kappa, 4) / p.mass_per_length);
    const double error = bending_error(beam.modes, n);
    EXPECT_LE(error, predicted + slack) << "pair " << n;
    EXPECT_GE(error, 0.97 * predicted - slack) << "pair " << n;
    std::printf(
        "[measured] pair n=%2d  f=%8.3f Hz  relative error of the bending part %.3e (predicted %.3e)\n", n,
        beam.modes.omega(2 * n) / (2.0 * std::numbers::pi), error, predicted);
  }
}

TEST(BeamModes, BendingErrorConvergesAtFourthOrder) {
  const CyclicBeam coarse = solve_cyclic_beam(50), fine = solve_cyclic_beam(100);
  const int n = 8;  // κh = 1.2 on the coarse mesh: error well above round-off on both meshes
  const double ratio = bending_error(coarse.modes, n) / bending_error(fine.modes, n);
  std::printf("[measured] error ratio h / (h/2) for pair %d: %.3f (h^4 rate: 16)\n", n, ratio);
  // 2⁴ = 16, less the higher-order term (≈ 3 % at κh = 1.2, see the Bloch estimate).
  EXPECT_NEAR(ratio, 16.0, 0.8);
}

TEST(BeamModes, ModesAreAccurateAndMassOrthonormal) {
  const CyclicBeam beam = solve_cyclic_beam(100);
  const ModeQuality quality = mode_quality(beam.fe.K + beam.fe.Kw, beam.fe.M, beam.modes);
  std::printf("[measured] max backward error %.2e, M-orthonormality error %.2e\n", quality.max_backward_error,
              quality.orthonormality_error);
  // A backward-stable dense solver: backward error and orthonormality of a few n ε (n = 200).
  EXPECT_LE(quality.max_backward_error, 1e-12);
  EXPECT_LE(quality.orthonormality_error, 1e-12);
  // A wrong pair must show: a perturbed ω gives a residual far above that.
  EigenPairs wrong = beam.modes;
  wrong.omega(3) *= 1.001;
  EXPECT_GT(mode_quality(beam.fe.K + beam.fe.Kw, beam.fe.M, wrong).backward_error(3), 1e-6);
}

// The relative residual ρ = ‖Kφ − ω²Mφ‖/‖Kφ‖ catches what the backward error misses: a low mode carrying
// 1e-9 of a high one has η ~ 1e-9 λ_high/λ_max, far below 1e-8, but ρ ~ 1e-9 λ_high/λ_low ≫ 1e-8.
TEST(BeamModes, RelativeResidualCatchesAnUnconvergedLowMode) {
  const CyclicBeam beam = solve_cyclic_beam(100);
  const SparseMatrix stiffness = beam.fe.K + beam.fe.Kw;
  const ModeQuality exact = mode_quality(stiffness, beam.fe.M, beam.modes);
  EXPECT_NO_THROW(require_accurate(exact));
  for (Eigen::Index r = 0; r < exact.relative_residual.size(); ++r) {
    EXPECT_LE(exact.relative_residual(r), std::max(1e-8, 100 * exact.round_off_floor(r))) << "mode " << r;
  }
  EigenPairs polluted = beam.modes;
  const Eigen::Index high = polluted.omega.size() - 1;
  polluted.shapes.col(3) += 1e-9 * polluted.shapes.col(high);
  const ModeQuality quality = mode_quality(stiffness, beam.fe.M, polluted);
  EXPECT_LT(quality.max_backward_error, 1e-8);
  EXPECT_GT(quality.relative_residual(3), 1e-7);
  try {
    require_accurate(quality);
    FAIL() << "an unconverged mode passed";
  } catch (const NumericalError& error) {
    EXPECT_NE(std::string(error.what()).find("mode 3 has relative residual"), std::string::npos)
        << error.what();
  }
}

TEST(BeamModes, SelectionByCountOrFrequency) {
  const FeModel fe = assemble_beam(mesher::uniform_cyclic_mesh(kLength, 20), BeamProperties{});
  const DenseEigensolver solver;
  ModeSelection by_count;
  by_count.count = 7;
  const EigenPairs first = solver.lowest_modes(fe.K + fe.Kw, fe.M, by_count);
  ASSERT_EQ(first.omega.size(), 7);
  EXPECT_EQ(first.shapes.cols(), 7);
  ModeSelection by_frequency;
  by_frequency.max_frequency_hz = first.omega(6) / (2.0 * std::numbers::pi) * (1.0 + 1e-9);
  EXPECT_EQ(solver.lowest_modes(fe.K + fe.Kw, fe.M, by_frequency).omega.size(), 7);
  ModeSelection none;
  EXPECT_THROW(solver.lowest_modes(fe.K + fe.Kw, fe.M, none), InputError);
  ModeSelection too_many;
  too_many.count = fe.dof_count() + 1;
  EXPECT_THROW(solver.lowest_modes(fe.K + fe.Kw, fe.M, too_many), InputError);
  ModeSelection too_low;
  too_low.max_frequency_hz = 1.0;  // below the bed translation mode (135 Hz)
  EXPECT_THROW(solver.lowest_modes(fe.K + fe.Kw, fe.M, too_low), InputError);
}

TEST(BeamModes, RejectsAnUnsymmetricPencil) {
  const FeModel fe = assemble_beam(mesher::uniform_cyclic_mesh(kLength, 20), BeamProperties{});
  ModeSelection all;
  all.count = 4;
  EXPECT_THROW(DenseEigensolver{}.lowest_modes(fe.K + fe.Kcw, fe.M, all), NumericalError);
}

// With every mode kept, Φ is square and ΦᵀMΦ = I, so Φ⁻¹ = ΦᵀM and the
// projections invert exactly: M Φ X̃ Φᵀ M = X for every projected X.
TEST(BeamModes, FullProjectionInvertsExactly) {
  const CyclicBeam beam = solve_cyclic_beam(40);
  const ReducedModel model = project(beam.fe, beam.modes, Eigen::VectorXd::Zero(beam.modes.omega.size()));
  const Eigen::MatrixXd m(beam.fe.M), phi = beam.modes.shapes;
  const auto back = [&](const Eigen::MatrixXd& reduced) -> Eigen::MatrixXd {
    return m * phi * reduced * phi.transpose() * m;
  };
  // Round-off grows with cond(Φ) ~ sqrt(cond M) (rotations vs translations): a few 1e-12.
  EXPECT_LE((back(model.G) - Eigen::MatrixXd(beam.fe.G)).norm(), 1e-10 * Eigen::MatrixXd(beam.fe.G).norm());
  EXPECT_LE((back(model.A) - Eigen::MatrixXd(beam.fe.A)).norm(), 1e-10 * Eigen::MatrixXd(beam.fe.A).norm());
  EXPECT_LE((back(model.Cw) - Eigen::MatrixXd(beam.fe.Cw)).norm(),
            1e-10 * Eigen::MatrixXd(beam.fe.Cw).norm());
  EXPECT_LE((back(model.Kcw) - Eigen::MatrixXd(beam.fe.Kcw)).norm(),
            1e-10 * Eigen::MatrixXd(beam.fe.Kcw).norm());
  // Skew G stays skew, symmetric A symmetric.
  EXPECT_LE((model.G + model.G.transpose()).norm(), 1e-12 * model.G.norm());
  EXPECT_LE((model.A - model.A.transpose()).norm(), 1e-12 * model.A.norm());
}

TEST(BeamModes, ModalMatricesAtSpeedFollowEquation28) {
  const CyclicBeam beam = solve_cyclic_beam(20);
  const Eigen::VectorXd zeta = Eigen::VectorXd::Constant(beam.modes.omega.size(), 0.02);
  const ReducedModel model = project(beam.fe, beam.modes, zeta);
  const double v = 83.3;
  // Projection commutes with the speed combination: K̃(V) = Φᵀ K_eq(V) Φ, C̃(V) = Φᵀ C_eq(V) Φ + C_ζ,
  // computed here from the physical matrices, not from the stored projections.
  const Eigen::MatrixXd& phi = beam.modes.shapes;
  const Eigen::MatrixXd k_expected =
      phi.transpose() * Eigen::MatrixXd(equivalent_stiffness(beam.fe, v)) * phi;
  Eigen::MatrixXd c_expected = phi.transpose() * Eigen::MatrixXd(equivalent_damping(beam.fe, v)) * phi;
  c_expected.diagonal() += 2.0 * zeta.cwiseProduct(beam.modes.omega);
  EXPECT_LE((modal_stiffness(model, v) - k_expected).norm(), 1e-10 * k_expected.norm());
  EXPECT_LE((modal_damping(model, v) - c_expected).norm(), 1e-10 * c_expected.norm());
  // Truncation is the leading block.
  const ReducedModel first = model.leading(5);
  EXPECT_EQ(first.mode_count(), 5);
  EXPECT_EQ(modal_stiffness(first, v), modal_stiffness(model, v).topLeftCorner(5, 5));
  EXPECT_THROW(model.leading(0), InputError);
  EXPECT_THROW(model.leading(model.mode_count() + 1), InputError);
}

}  // namespace
}  // namespace railmodal::modal
