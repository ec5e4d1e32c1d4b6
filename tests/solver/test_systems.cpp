// Dense and sparse realisations of the second-order system
// (docs/integrators.md §4.1), the static correction in the outputs, input
// errors and the discrepancy measure.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <vector>

#include "common/error.hpp"
#include "solver/integrators.hpp"
#include "solver_test_support.hpp"

namespace railmodal::solver {
namespace {

using SparseMatrixD = Eigen::SparseMatrix<double>;

// A 12-DOF chain: consistent-mass-like tridiagonal M, springs K plus a
// non-symmetric convective term, Rayleigh damping plus a skew gyroscopic
// term, as the moving-frame rail gives (formulation (R)).
struct ChainMatrices {
  SparseMatrixD mass, damping, stiffness;
  MatrixXd load, outputs;
};

ChainMatrices chain(Index n) {
  std::vector<Eigen::Triplet<double>> m, c, k;
  for (Index i = 0; i < n; ++i) {
    m.emplace_back(i, i, 4.0);
    k.emplace_back(i, i, 2.0e4);
    c.emplace_back(i, i, 0.4);
    if (i + 1 < n) {
      m.emplace_back(i, i + 1, 1.0);
      m.emplace_back(i + 1, i, 1.0);
      k.emplace_back(i, i + 1, -1.0e4 + 300.0);
      k.emplace_back(i + 1, i, -1.0e4 - 300.0);
      c.emplace_back(i, i + 1, 2.0);
      c.emplace_back(i + 1, i, -2.0);
    }
  }
  ChainMatrices chain;
  chain.mass.resize(n, n);
  chain.damping.resize(n, n);
  chain.stiffness.resize(n, n);
  chain.mass.setFromTriplets(m.begin(), m.end());
  chain.damping.setFromTriplets(c.begin(), c.end());
  chain.stiffness.setFromTriplets(k.begin(), k.end());
  chain.load = test::random_matrix(n, 2, 41);
  chain.outputs = test::random_matrix(3, n, 42);
  return chain;
}

const LoadFunction chain_load = [](double t, VectorXd& f) { f << std::sin(40.0 * t), 1.0 + 2.0 * t; };

// The same model through CHOLMOD/UMFPACK and through dense LLT/LU: the
// schemes do identical arithmetic on M^-1 K etc. up to the factorisations'
// rounding (~1e-15 relative for these well-conditioned matrices), amplified
// at most by the eigenvector conditioning: 1e-10 is generous.
TEST(SparseSystem, MatchesDenseSystemForAllSchemes) {
  const auto m = chain(12);
  const SparseSecondOrderSystem sparse(m.mass, m.damping, m.stiffness, m.load, m.outputs);
  const DenseSecondOrderSystem dense(MatrixXd(m.mass), MatrixXd(m.damping), MatrixXd(m.stiffness), m.load,
                                     m.outputs);
  EXPECT_LT((sparse.state_matrix() - dense.state_matrix()).norm(), 1e-12 * dense.state_matrix().norm());
  const TimeGrid grid{0.5, 1e-3, 5e-3};
  const InitialState initial{test::random_matrix(12, 1, 43), VectorXd()};
  const std::vector<std::pair<const char*, std::function<IntegrationResult(const SecondOrderSystem&)>>>
      schemes = {
          {"decoupled", [&](const auto& s) { return integrate_decoupled(s, chain_load, grid, {}, initial); }},
          {"newmark", [&](const auto& s) { return integrate_newmark(s, chain_load, grid, initial); }},
          {"dormand-prince",
           [&](const auto& s) { return integrate_dormand_prince(s, chain_load, grid, {}, initial); }}};
  for (const auto& [name, integrate] : schemes) {
    const auto a = integrate(sparse), b = integrate(dense);
    for (Index row = 0; row < 3; ++row)
      EXPECT_LT(discrepancy(test::output_series(a, row), test::output_series(b, row)), 1e-10)
          << name << " output " << row;
  }
}

// Two coupled chains (8 and 4 DOFs: mass, damping and stiffness couplings inside each) whose coordinates
// are interleaved by a permutation, as a rail's even and odd modes are in frequency order (4.2a).
struct DirectSum {
  ChainMatrices matrices;
  std::vector<Index> first, second;  // the coordinates of each chain, ascending
};

DirectSum interleaved_chains() {
  const ChainMatrices a = chain(8), b = chain(4);
  const std::vector<Index> first = {0, 1, 3, 4, 6, 7, 9, 10}, second = {2, 5, 8, 11};
  const auto place = [](const SparseMatrixD& block, const std::vector<Index>& at, MatrixXd& whole) {
    whole(at, at) = MatrixXd(block);
  };
  MatrixXd mass = MatrixXd::Zero(12, 12), damping = mass, stiffness = mass;
  place(a.mass, first, mass);
  place(b.mass, second, mass);
  place(a.damping, first, damping);
  place(0.5 * b.damping, second, damping);
  place(a.stiffness, first, stiffness);
  place(3.0 * b.stiffness, second, stiffness);
  DirectSum sum{{mass.sparseView(), damping.sparseView(), stiffness.sparseView(),
                 test::random_matrix(12, 2, 44), test::random_matrix(3, 12, 45)},
                first,
                second};
  return sum;
}

// The dense system finds the two chains from the exact zeros; stepped block by block (two dgeev's, Newmark's
// per-block H_b of (4.16a)), every scheme agrees with the sparse realisation of the same matrices, which
// decomposes and factorises the whole (one block): an identity between two formulations, to the rounding
// of the factorisations as in MatchesDenseSystemForAllSchemes.
TEST(UncoupledBlocks, BlockByBlockMatchesTheWholeSystemForAllSchemes) {
  const DirectSum sum = interleaved_chains();
  const auto& m = sum.matrices;
  const SparseSecondOrderSystem whole(m.mass, m.damping, m.stiffness, m.load, m.outputs);
  const DenseSecondOrderSystem blocks(MatrixXd(m.mass), MatrixXd(m.damping), MatrixXd(m.stiffness), m.load,
                                      m.outputs);
  ASSERT_EQ(whole.uncoupled_blocks().size(), 1u);
  const UncoupledBlocks found = blocks.uncoupled_blocks();
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0], sum.first);
  EXPECT_EQ(found[1], sum.second);
  EXPECT_LT((whole.state_matrix() - blocks.state_matrix()).norm(), 1e-12 * whole.state_matrix().norm());
  const TimeGrid grid{0.5, 1e-3, 5e-3};
  const InitialState initial{test::random_matrix(12, 1, 46), test::random_matrix(12, 1, 47)};
  const auto decoupled = integrate_decoupled(blocks, chain_load, grid, {}, initial);
  EXPECT_EQ(decoupled.diagnostics["uncoupled_blocks"], nlohmann::json({16, 8}))
      << decoupled.diagnostics.dump(2);
  EXPECT_EQ(decoupled.diagnostics["decoupled_coordinates"], 12);
  EXPECT_LT(decoupled.diagnostics["biorthogonality_residual"].get<double>(), 1e-12);
  const std::vector<std::pair<IntegrationResult, IntegrationResult>> runs = {
      {integrate_decoupled(whole, chain_load, grid, {}, initial), decoupled},
      {integrate_newmark(whole, chain_load, grid, initial),
       integrate_newmark(blocks, chain_load, grid, initial)},
      {integrate_dormand_prince(whole, chain_load, grid, {}, initial),
       integrate_dormand_prince(blocks, chain_load, grid, {}, initial)}};
  for (const auto& [reference, blockwise] : runs)
    for (Index row = 0; row < 3; ++row)
      EXPECT_LT(discrepancy(test::output_series(blockwise, row), test::output_series(reference, row)), 1e-10)
          << reference.diagnostics["scheme"] << " output " << row;
}

// A coupling entry of round-off size is still a coupling: only exact zeros split the system.
TEST(UncoupledBlocks, ATinyCouplingJoinsTheBlocks) {
  const DirectSum sum = interleaved_chains();
  MatrixXd stiffness(sum.matrices.stiffness);
  stiffness(0, 2) = 1e-300;
  const DenseSecondOrderSystem joined(MatrixXd(sum.matrices.mass), MatrixXd(sum.matrices.damping), stiffness,
                                      sum.matrices.load, sum.matrices.outputs);
  EXPECT_EQ(joined.uncoupled_blocks().size(), 1u);
}

TEST(SparseSystem, RejectsIndefiniteMass) {
  auto m = chain(4);
  m.mass.coeffRef(2, 2) = -1.0;
  EXPECT_THROW(SparseSecondOrderSystem(m.mass, m.damping, m.stiffness, m.load, m.outputs), NumericalError);
}

// y = Y q + R f: the outputs with a static correction differ from those
// without by exactly R f(t) at every sample, for every scheme.
TEST(StaticCorrection, AddsRTimesLoad) {
  const test::Oscillator o{30.0, 0.1};
  const MatrixXd r = MatrixXd::Constant(1, 1, 0.25);
  const DenseSecondOrderSystem plain = test::oscillator_system(o);
  const DenseSecondOrderSystem corrected(MatrixXd(), MatrixXd::Constant(1, 1, 2.0 * o.zeta * o.omega),
                                         MatrixXd::Constant(1, 1, o.omega * o.omega), MatrixXd::Ones(1, 1),
                                         MatrixXd::Ones(1, 1), r);
  const LoadFunction load = test::ramp_load(2.0, 8.0);
  const TimeGrid grid{1.0, 1e-3, 1e-2};
  const auto check = [&](const IntegrationResult& with, const IntegrationResult& without) {
    for (Index i = 0; i < with.time.size(); ++i)
      EXPECT_NEAR(with.outputs(0, i) - without.outputs(0, i), 0.25 * (2.0 + 8.0 * with.time(i)), 1e-12);
  };
  check(integrate_decoupled(corrected, load, grid, {}), integrate_decoupled(plain, load, grid, {}));
  check(integrate_newmark(corrected, load, grid), integrate_newmark(plain, load, grid));
  check(integrate_dormand_prince(corrected, load, grid, {}), integrate_dormand_prince(plain, load, grid, {}));
}

TEST(SystemInput, RejectsInconsistentShapes) {
  EXPECT_THROW(DenseSecondOrderSystem(MatrixXd(), MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 2),
                                      MatrixXd::Zero(3, 1), MatrixXd::Zero(1, 2)),
               InputError);
  EXPECT_THROW(DenseSecondOrderSystem(MatrixXd(), MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 2),
                                      MatrixXd::Zero(2, 1), MatrixXd::Zero(1, 2), MatrixXd::Zero(2, 2)),
               InputError);
  EXPECT_THROW(DenseSecondOrderSystem(-MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 2),
                                      MatrixXd::Zero(2, 1), MatrixXd::Zero(1, 2)),
               InputError);
}

TEST(SystemInput, RejectsBadGridInitialStateAndLoadSize) {
  const auto system = test::oscillator_system({10.0, 0.1});
  const LoadFunction load = test::ramp_load(1.0, 0.0);
  EXPECT_THROW(integrate_newmark(system, load, {1.0, 1e-3, 1.5e-3}), InputError);
  EXPECT_THROW(integrate_newmark(system, load, {1.0, 0.0, 1e-2}), InputError);
  EXPECT_THROW(integrate_dormand_prince(system, load, {1e-3, 0.0, 1e-2}, {}), InputError);
  EXPECT_THROW(integrate_newmark(system, load, {1.0, 1e-3, 1e-2}, {VectorXd::Ones(2), VectorXd()}),
               InputError);
  const LoadFunction wrong_size = [](double, VectorXd& f) { f = VectorXd::Ones(2); };
  EXPECT_THROW(integrate_decoupled(system, wrong_size, {1.0, 1e-3, 1e-2}, {}), InputError);
  DormandPrinceOptions negative;
  negative.relative_tolerance = -1.0;
  EXPECT_THROW(integrate_dormand_prince(system, load, {1.0, 0.0, 1e-2}, negative), InputError);
}

// Output grid (4.25): samples at i dt_out up to the last one <= t_end, every
// k-th step.
TEST(OutputGrid, SamplesEveryKthStepUpToEnd) {
  const auto r =
      integrate_newmark(test::oscillator_system({10.0, 0.1}), test::ramp_load(1.0, 0.0), {1.004, 1e-3, 1e-2});
  ASSERT_EQ(r.time.size(), 101);
  EXPECT_EQ(r.steps, 1000);
  EXPECT_NEAR(r.time(100), 1.0, 1e-12);
  EXPECT_GE(r.setup_seconds, 0.0);
  EXPECT_GT(r.stepping_seconds, 0.0);
}

TEST(Discrepancy, RelativeTwoNorm) {
  const VectorXd reference = (VectorXd(3) << 3.0, 0.0, 4.0).finished();
  const VectorXd u = (VectorXd(3) << 3.0, 1.0, 4.0).finished();
  EXPECT_DOUBLE_EQ(discrepancy(u, reference), 0.2);
  EXPECT_THROW(discrepancy(u, VectorXd::Zero(3)), InputError);
  EXPECT_THROW(discrepancy(u, VectorXd::Zero(2)), InputError);
}

}  // namespace
}  // namespace railmodal::solver
