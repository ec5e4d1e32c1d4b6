// The static stage on MPI (docs/formulation.md eq. 5.21): `mpirun -np N build/bin/mpi/railmodal-static`,
// K_eq's LU spread over the ranks by the distributed MUMPS, on the test rail of mpi_eigs_test at 300 km/h
// against the serial tool: the same correction, series and convective rows to the round-off of two
// factorisations, the same artifact parameters; a failure on rank 0 while the other ranks wait for its solves
// ends the job.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "common/artifact.hpp"
#include "common/log.hpp"
#include "modal/static_correction.hpp"
#include "tests/modal/mpi_modes.hpp"

namespace railmodal::modal::mpi_test {
namespace {

using MpiStatic = MpiEigsTest;

constexpr double kSpeed = 83.333333333333;  // m/s, 300 km/h
const std::string kStaticOptions = " --modes 60 --speed 83.333333333333 -o ";

// The `parameters` of a static artifact.
nlohmann::json parameters_of(const std::string& path) {
  return io::ArtifactReader(path, kStaticSchema, kStaticSchemaVersion, kStaticSchemaVersion)
      .header()
      .parameters;
}

TEST_F(MpiStatic, SameCorrectionAsTheSerialTool) {
  ASSERT_NO_FATAL_FAILURE(make_rail_and_serial_modes());
  const std::string inputs = " --fe " + path("rail.fe.h5") + " --modes-file " + path("serial.modes.h5");
  require(railmodal::testing::tool("railmodal-static") + " --quiet" + inputs + kStaticOptions +
          path("serial.static.h5"));
  const StaticCorrection serial = read_static_correction(path("serial.static.h5"));
  ASSERT_TRUE(serial.has_series() && serial.has_convection());
  // Two LUs of K_eq with other pivots and summation orders (fronts over other ranks) each solve to a
  // backward error ~ε, so their fields may differ by up to ~2 κ₁(K_eq) ε relative; R, its series and the
  // convective rows are formed from them by the same dense arithmetic on rank 0. κ₁ from a dense LU's
  // estimate (the test rail: 1896 unknowns).
  const double condition =
      1.0 /
      Eigen::PartialPivLU<Eigen::MatrixXd>(Eigen::MatrixXd(equivalent_stiffness(model_, kSpeed))).rcond();
  const double allowance = 2.0 * condition * std::numeric_limits<double>::epsilon();
  std::printf("kappa_1(K_eq) %.2e: allowance %.2e\n", condition, allowance);
  for (const int ranks : {1, 2, 3}) {
    SCOPED_TRACE(ranks);
    const std::string name = "np" + std::to_string(ranks) + ".static.h5";
    require(mpirun(ranks, false, "railmodal-static") + inputs + kStaticOptions + path(name));
    if (ranks > 1) {
      EXPECT_NE(last_errors_.find(log::cat("mpi: K_eq's LU over ", ranks, " ranks")), std::string::npos)
          << last_errors_;
    }
    const StaticCorrection spread = read_static_correction(path(name));
    // Every matrix the artifact holds, relative to its norm (measured: bit-identical but R₂, 1.6e-19).
    const std::vector<std::pair<const char*, std::pair<const Eigen::MatrixXd*, const Eigen::MatrixXd*>>>
        parts = {
            {"R", {&serial.contact, &spread.contact}},
            {"R_oc", {&serial.output, &spread.output}},
            {"(K_eq^-1 B)_c", {&serial.full_contact, &spread.full_contact}},
            {"(K_eq^-1 B)_o", {&serial.full_output, &spread.full_output}},
            {"modal", {&serial.modal_contact, &spread.modal_contact}},
            {"D_c X", {&serial.contact_convection, &spread.contact_convection}},
            {"D_c K_eq^-1 B", {&serial.full_contact_convection, &spread.full_contact_convection}},
            {"R_1", {&serial.first_order, &spread.first_order}},
            {"R_2", {&serial.second_order, &spread.second_order}},
        };
    for (const auto& [part, pair] : parts) {
      ASSERT_EQ(pair.second->rows(), pair.first->rows()) << part;
      ASSERT_EQ(pair.second->cols(), pair.first->cols()) << part;
      if (pair.first->size() == 0) continue;  // no output DOFs on the test rail
      const double difference = (*pair.second - *pair.first).norm() / pair.first->norm();
      std::printf("-np %d: %s differs by %.2e\n", ranks, part, difference);
      EXPECT_LT(difference, allowance) << part;
    }
    nlohmann::json parameters = parameters_of(path(name)),
                   serial_parameters = parameters_of(path("serial.static.h5"));
    parameters.erase("out"), serial_parameters.erase("out");
    EXPECT_EQ(parameters, serial_parameters);
  }
}

// Above the critical speed: refused on rank 0 after rank 1's check, while rank 1 waits for the LU's commands;
// the job ends with the serial tool's status and message (the same bracket of the lowest critical speed),
// and no artifact.
TEST_F(MpiStatic, RefusalOnRankZeroEndsTheWaitingRanks) {
  ASSERT_NO_FATAL_FAILURE(make_rail_and_serial_modes());
  const std::string inputs = " --fe " + path("rail.fe.h5") + " --modes-file " + path("serial.modes.h5") +
                             " --modes 60 --speed 5000 -o ";
  // The refusal's sentence, "--speed 5000 m/s is above ... (n critical speeds below V".
  const auto refusal = [this]() {
    const std::size_t start = last_errors_.find("--speed 5000 m/s is above the lowest critical speed");
    return start == std::string::npos ? std::string()
                                      : last_errors_.substr(start, last_errors_.find(')', start) - start);
  };
  EXPECT_EQ(
      run(railmodal::testing::tool("railmodal-static") + " --quiet" + inputs + path("serial.static.h5")), 2);
  const std::string serial = refusal();
  ASSERT_FALSE(serial.empty()) << last_errors_;
  EXPECT_EQ(run(mpirun(2, true, "railmodal-static") + inputs + path("x.static.h5")), 2);
  EXPECT_EQ(refusal(), serial) << last_errors_;
  EXPECT_FALSE(std::filesystem::exists(file("x.static.h5")));
}

}  // namespace
}  // namespace railmodal::modal::mpi_test
