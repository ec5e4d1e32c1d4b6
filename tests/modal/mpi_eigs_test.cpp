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
