// The group option of the modal stage on MPI (modal/mpi_slicing.hpp; docs/formulation.md eq. 2.6o):
// `mpirun -np 2 … --ranks-per-slice 2` (one group: every pencil factorised and solved by the distributed
// MUMPS on both ranks) and `-np 4 … --ranks-per-slice 2` (two groups sharing the slices and the boundary
// counts, each group's pencils on its two ranks) of build/bin/mpi/railmodal-eigs on the test rail of
// mpi_eigs_test against the serial tool: same ω to the round-off of a factorisation, same subspaces, modes
// as accurate, the same artifact parameters; a rank count that is not a multiple of the group refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "common/artifact.hpp"
#include "common/log.hpp"
#include "tests/modal/mpi_modes.hpp"

namespace railmodal::modal::mpi_test {
namespace {

using MpiGroup = MpiEigsTest;

TEST_F(MpiGroup, SameModesAsTheSerialTool) {
  ASSERT_NO_FATAL_FAILURE(make_rail_and_serial_modes());
  for (const int ranks : {2, 4}) {
    SCOPED_TRACE(ranks);
    const std::string name = "group" + std::to_string(ranks) + ".modes.h5";
    require(mpirun(ranks, false) + "--ranks-per-slice 2" + fe_options() + path(name));
    // The run was in groups (the distributed MUMPS on their ranks).
    EXPECT_NE(last_errors_.find(log::cat("mpi: ", ranks, " ranks in ", ranks / 2, " groups of 2")),
              std::string::npos)
        << last_errors_;
    const auto [worst, max_rho] = compared(name);
    // ω (eq. 2.6p): a group factorises each shift otherwise than one rank (distributed fronts, other pivots
    // and summation orders), a backward error ~ε‖K‖ that moves λ_r by up to ~ε‖K‖₁/‖M‖₁ (first order, φᵀMφ =
    // 1): the gates of mpi_eigs_test (1e-12 for a cluster's mean, 5e-12 for a mode) plus ε‖K‖₁/(‖M‖₁
    // λ_r), 1.6e-8 at the lowest mode (43 Hz), below 1e-12 from 3.7 kHz up. Measured: 7.3e-10 at 43 Hz (0.044
    // of ε‖K‖₁/(‖M‖₁ λ)); at most 0.21 of the allowance for a mode, 0.40 for a cluster's mean.
    // (mpi_eigs_test's 5e-12 alone holds from the 8th mode, 487 Hz, up; the serial run's own ω differ from
    // the Rayleigh quotients of its vectors by 9e-10 at 43 Hz: below that, 1e-12 is reproducibility of one
    // factorisation.)
    EXPECT_LT(worst.mean_ratio, 1.0);
    EXPECT_LT(worst.omega_ratio, 1.0);
    // Subspaces within their Davis–Kahan bounds (measured: 0.16 of them).
    EXPECT_LT(worst.sine_ratio, 1.0);
    // Every mode as accurate as the serial run's: ρ within 10x of the serial run's worst (round-off floors).
    EXPECT_LT(max_rho, 10.0 * serial_rho_.maxCoeff());
    // The same parameters but the output path: the group is how the run is spread, not what it computes.
    nlohmann::json parameters = open_modes_artifact(path(name)).header().parameters,
                   serial_parameters = open_modes_artifact(path("serial.modes.h5")).header().parameters;
    parameters.erase("out"), serial_parameters.erase("out");
    EXPECT_EQ(parameters, serial_parameters);
    std::printf(
        "-np %d --ranks-per-slice 2: omega to %.2e (%.2f of the allowance; cluster means %.2e, %.2f), "
        "largest principal angle sine %.2e (%.2f of its bound), max rho %.2e (serial %.2e)\n",
        ranks, worst.omega, worst.omega_ratio, worst.mean, worst.mean_ratio, worst.sine, worst.sine_ratio,
        max_rho, serial_rho_.maxCoeff());
  }
}

// Three ranks in groups of two: refused before any work, as bad input, with no artifact.
TEST_F(MpiGroup, RanksNotAMultipleOfTheGroupRefused) {
  ASSERT_NO_FATAL_FAILURE(make_rail());
  EXPECT_EQ(run(mpirun(3) + "--ranks-per-slice 2" + fe_options() + path("x.modes.h5")), 2);
  EXPECT_NE(last_errors_.find(
                "error: --ranks-per-slice 2: the job's 3 ranks (mpirun -np) are not a multiple of it"),
            std::string::npos)
      << last_errors_;
  EXPECT_FALSE(std::filesystem::exists(file("x.modes.h5")));
}

}  // namespace
}  // namespace railmodal::modal::mpi_test
