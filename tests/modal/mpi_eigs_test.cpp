// The modal stage on MPI (modal/mpi_slicing.hpp; docs/formulation.md §2.6, eqs. 2.6k–2.6n) against the
// serial tool: `mpirun -np 2` and `-np 1` of build/bin/mpi/railmodal-eigs on the mirror-symmetric UIC60 test
// rail (tests/modal/mpi_modes.hpp; four or five slices per class, so both ranks solve slices of both
// classes) against build/bin/railmodal-eigs with the same options. Same ω, same subspaces per cluster of
// (near-)degenerate ω (the cyclic rail's exact pairs), modes as accurate; a failing run ends the whole job
// with a non-zero status and no artifact.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>
#include <utility>

#include "tests/modal/mpi_modes.hpp"

namespace railmodal::modal::mpi_test {
namespace {

using MpiEigs = MpiEigsTest;

TEST_F(MpiEigs, SameModesAsTheSerialTool) {
  ASSERT_NO_FATAL_FAILURE(make_rail_and_serial_modes());
  for (const int ranks : {2, 1}) {
    SCOPED_TRACE(ranks);
    const std::string name = "mpi" + std::to_string(ranks) + ".modes.h5";
    require(mpirun(ranks) + fe_options() + path(name));
    const auto [worst, max_rho] = compared(name);
    // ω: each cluster's mean to 1e-12 (second order in the Ritz vectors' error, the Lanczos's tol 1e-12
    // being first order); each member to 5e-12: inside an exact pair a Ritz value is accurate to first
    // order only, ~ tol (measured up to 1e-12). Both runs factorise each shift alike (MUMPS on one rank).
    EXPECT_LT(worst.mean, 1e-12);
    EXPECT_LT(worst.omega, 5e-12);
    // Subspaces within their Davis–Kahan bounds (measured: 0.13 of them).
    EXPECT_LT(worst.sine_ratio, 1.0);
    // Every mode as accurate as the serial run's (the tool's own gate is the 1e-8 backward error): ρ within
    // 10x of the serial run's worst, both at round-off floors of the lowest modes.
    EXPECT_LT(max_rho, 10.0 * serial_rho_.maxCoeff());
    std::printf(
        "-np %d: omega to %.2e (cluster means %.2e), largest principal angle sine %.2e (%.2f of its "
        "bound), max rho %.2e (serial %.2e)\n",
        ranks, worst.omega, worst.mean, worst.sine, worst.sine_ratio, max_rho, serial_rho_.maxCoeff());
  }
}

// The checks and projections by blocks of rows over the ranks (modal/mpi_row_blocks.hpp, eq. 2.7g) against
// the one-process functions on the same modes (the MPI run's own): 3 ranks (`--spread-checks always`: on one
// machine auto keeps them on rank 0), so the blocks split the class quadrature's DOFs unevenly. Each stored
// sum is the same terms added in another order (each row's products are the serial ones: the same entries in
// the same order), so they agree to the round-off of a sum of n terms, ~ sqrt(n) ε of the largest terms:
// 1e-12 of each matrix's largest entry, and of each per-mode figure (relative). The blocks between the
// classes stay exact zeros (eq. 2.7e).
TEST_F(MpiEigs, ChecksAndProjectionsByRowBlocksAsOnOneProcess) {
  ASSERT_NO_FATAL_FAILURE(make_rail());
  const std::string name = path("mpi3.modes.h5");
  ASSERT_NO_FATAL_FAILURE(require(mpirun(3) + " --spread-checks always" + fe_options() + name));
  const FeModel fe = read_fe_model(path("rail.fe.h5"));
  const SparseMatrix stiffness = base_stiffness(fe, ModalBase::attached);
  const Modes modes = stored(name);
  const EigenPairs pairs{modes.omega, modes.shapes};
  const ReducedModel expected = project(fe, pairs, Eigen::VectorXd::Constant(modes.omega.size(), 0.005));
  const ReducedModel found = read_reduced_model(name, modes.omega.size());
  const Eigen::VectorXi parity = *mode_parities(*fe.mirror, modes.shapes, 1e-12);
  for (const auto& [what, mine, theirs] : {std::tuple{"G", &found.G, &expected.G},
                                           {"A", &found.A, &expected.A},
                                           {"Cw", &found.Cw, &expected.Cw},
                                           {"Kcw", &found.Kcw, &expected.Kcw}}) {
    SCOPED_TRACE(what);
    const double scale = theirs->cwiseAbs().maxCoeff();
    EXPECT_GT(scale, 0.0);
    const double deviation = (*mine - *theirs).cwiseAbs().maxCoeff() / scale;
    EXPECT_LT(deviation, 1e-12);
    std::printf("%s: %.2e of its largest entry\n", what, deviation);
    for (Eigen::Index r = 0; r < parity.size(); ++r) {
      for (Eigen::Index c = 0; c < parity.size(); ++c) {
        if (parity(r) != parity(c)) {
          ASSERT_EQ((*mine)(r, c), 0.0) << r << ", " << c;
        }
      }
    }
  }
  const ModeQuality quality = mode_quality(stiffness, fe.M, pairs, rigid_body_fields(fe));
  const io::ArtifactReader reader = open_modes_artifact(name);
  for (const auto& [what, theirs] : {std::pair{"backward_error", &quality.backward_error},
                                     {"relative_residual", &quality.relative_residual},
                                     {"round_off_floor", &quality.round_off_floor},
                                     {"zero_backward_error", &quality.zero_backward_error}}) {
    SCOPED_TRACE(what);
    const Eigen::VectorXd mine = reader.read_vector(what);
    const double deviation = ((mine - *theirs).cwiseAbs().array() / theirs->cwiseAbs().array()).maxCoeff();
    EXPECT_LT(deviation, 1e-12);
    std::printf("%s: %.2e (relative)\n", what, deviation);
  }
  // c ∈ [0, 1], ~1e-30 for the flexible modes (round-off): absolute.
  EXPECT_LT((reader.read_vector("rigid_content") - quality.rigid_content).cwiseAbs().maxCoeff(), 1e-12);
  // max |ΦᵀMΦ − I|: entries of order ε sqrt(n) themselves, so the two sums' round-off is absolute.
  EXPECT_NEAR(*reader.numeric_attribute("", "max_orthonormality_error"), quality.orthonormality_error, 1e-14);
}

// A failure (here every rank's: a missing FE artifact) ends the job with a non-zero status, no artifact.
TEST_F(MpiEigs, FailureEndsTheJobWithoutArtifact) {
  EXPECT_NE(
      run(mpirun(2) + " --fe " + path("missing.fe.h5") + " " + kEigsOptions + " -o " + path("x.modes.h5")),
      0);
  EXPECT_NE(last_errors_.find("railmodal-eigs: error:"), std::string::npos) << last_errors_;
  EXPECT_FALSE(std::filesystem::exists(file("x.modes.h5")));
}

}  // namespace
}  // namespace railmodal::modal::mpi_test
