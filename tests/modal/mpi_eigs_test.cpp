// The modal stage on MPI (modal/mpi_slicing.hpp; docs/formulation.md §2.6, eqs. 2.6k–2.6n) against the
// serial tool: `mpirun -np 2` and `-np 1` of build/bin/mpi/railmodal-eigs on the mirror-symmetric UIC60 test
// rail (2 m, 1896 DOFs; 120 modes in slices of 15: four or five slices per class, so both ranks solve
// slices of both classes) against build/bin/railmodal-eigs with the same options. Same ω, same subspaces
// per cluster of (near-)degenerate ω (the cyclic rail's exact pairs), modes as accurate; a failing
// run ends the whole job with a non-zero status and no artifact.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "common/artifact.hpp"
#include "modal/fe_model.hpp"
#include "modal/reduced_model.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/stages/tool_runner.hpp"

namespace railmodal::modal {
namespace {

// As tests/modal/rail_modes_test.cpp: uniform layers, so the cyclic rail has exact pairs.
const std::string kRailOptions = "--section-size 0.07 --length 2 --h0 0.5 --graded-fraction 0 --h-outer 0.5";
const std::string kEigsOptions = "--modes 120 --solver slicing --slice-modes 15 --modal-damping 0.005";
// Neighbours nearer than this (relative) are one cluster: the exact pairs, split by the assembly's
// round-off to ~1e-12, and nothing else on this rail (its next-nearest modes are 1e-4 apart).
constexpr double kClusterWidth = 1e-8;

class MpiEigs : public testing::ScratchDirTest {
 protected:
  // The command's exit status; its stderr in last_errors_.
  int run(const std::string& command) {
    const testing::ToolRun r = testing::run_command("OMP_NUM_THREADS=1 " + command, file("stderr.txt"));
    last_errors_ = r.errors;
    return r.status;
  }
  void require(const std::string& command) { ASSERT_EQ(run(command), 0) << command << "\n" << last_errors_; }
  static std::string mpirun(int ranks) {
    return std::string(RAILMODAL_MPIEXEC) + " --allow-run-as-root --oversubscribe -np " +
           std::to_string(ranks) + " " + testing::tool("mpi/railmodal-eigs") + " --quiet ";
  }
  std::string path(const std::string& name) const { return file(name).string(); }

  std::string last_errors_;
};

struct Modes {
  Eigen::VectorXd omega;
  Eigen::MatrixXd shapes;
};

Modes stored(const std::string& path) {
  const io::ArtifactReader reader = open_modes_artifact(path);
  return {reader.read_vector("omega"), reader.read_matrix("shapes")};
}

// Relative residual ‖(K + Kw)φ − ω² M φ‖ / ‖(K + Kw)φ‖ of every mode (eq. 2.7a).
Eigen::VectorXd residuals(const SparseMatrix& stiffness, const SparseMatrix& mass, const Modes& modes) {
  Eigen::VectorXd rho(modes.omega.size());
  for (Eigen::Index r = 0; r < rho.size(); ++r) {
    const Eigen::VectorXd k_phi = stiffness * modes.shapes.col(r);
    rho(r) = (k_phi - modes.omega(r) * modes.omega(r) * (mass * modes.shapes.col(r))).norm() / k_phi.norm();
  }
  return rho;
}

TEST_F(MpiEigs, SameModesAsTheSerialTool) {
  require(testing::tool("railmodal-mesh-rail") + " --quiet -p " + RAILMODAL_SOURCE_DIR +
          "/mesher/profiles/uic60.toml " + kRailOptions + " -o " + path("rail.mesh.h5"));
  require(testing::tool("railmodal-assemble") + " --quiet --mesh " + path("rail.mesh.h5") + " -o " +
          path("rail.fe.h5"));
  const std::string fe = " --fe " + path("rail.fe.h5") + " " + kEigsOptions + " -o ";
  require(testing::tool("railmodal-eigs") + " --quiet" + fe + path("serial.modes.h5"));
  const FeModel model = read_fe_model(path("rail.fe.h5"));
  const SparseMatrix stiffness = base_stiffness(model, ModalBase::attached);
  const Modes serial = stored(path("serial.modes.h5"));
  const Eigen::VectorXd serial_rho = residuals(stiffness, model.M, serial);

  for (const int ranks : {2, 1}) {
    SCOPED_TRACE(ranks);
    const std::string name = "mpi" + std::to_string(ranks) + ".modes.h5";
    require(mpirun(ranks) + fe + path(name));
    const Modes mpi = stored(path(name));
    ASSERT_EQ(mpi.omega.size(), serial.omega.size());
    const Eigen::VectorXd mpi_rho = residuals(stiffness, model.M, mpi);
    const Eigen::Index m = serial.omega.size();
    double worst_omega = 0.0, worst_mean = 0.0, worst_sine = 0.0, worst_ratio = 0.0;
    for (Eigen::Index first = 0, end = 1; first < m; first = end++) {
      while (end < m && serial.omega(end) - serial.omega(end - 1) <= kClusterWidth * serial.omega(end)) ++end;
      const Eigen::Index size = end - first;
      // ω: each cluster's mean to 1e-12 (second order in the Ritz vectors' error, the Lanczos's tol 1e-12
      // being first order); each member to 5e-12: inside an exact pair a Ritz value is accurate to first
      // order only, ~ tol (measured up to 1e-12).
      const double mean_serial = serial.omega.segment(first, size).mean();
      const double mean_mpi = mpi.omega.segment(first, size).mean();
      worst_mean = std::max(worst_mean, std::abs(mean_mpi - mean_serial) / mean_serial);
      for (Eigen::Index r = first; r < end; ++r) {
        worst_omega = std::max(worst_omega, std::abs(mpi.omega(r) - serial.omega(r)) / serial.omega(r));
      }
      // Subspaces: the largest principal angle between the clusters' M-orthonormal bases, bounded by
      // Davis–Kahan (sin θ ≤ residual / gap for each run) by (ρ_serial + ρ_mpi) / relative gap to the nearest
      // other mode (measured: 0.10 of it; ρ in the 2-norm, not the theorem's M⁻¹ norm).
      // sin θ_max = ‖(I − P) B‖_M, P the M-orthogonal projector on the serial cluster A, B the MPI one's
      // basis (not √(1 − cos²), whose round-off is √ε = 1.5e-8).
      const auto a = serial.shapes.middleCols(first, size), b = mpi.shapes.middleCols(first, size);
      const Eigen::MatrixXd outside = b - a * (a.transpose() * (model.M * b));
      const Eigen::MatrixXd gram = outside.transpose() * (model.M * outside);
      const double sine = std::sqrt(
          std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram).eigenvalues().maxCoeff()));
      const double lambda = serial.omega(first) * serial.omega(first);
      double gap = std::numeric_limits<double>::infinity();
      if (first > 0) gap = std::min(gap, lambda - serial.omega(first - 1) * serial.omega(first - 1));
      if (end < m) gap = std::min(gap, serial.omega(end) * serial.omega(end) - lambda);
      const double bound =
          (serial_rho.segment(first, size).maxCoeff() + mpi_rho.segment(first, size).maxCoeff()) /
          (gap / lambda);
      worst_sine = std::max(worst_sine, sine);
      worst_ratio = std::max(worst_ratio, sine / bound);
    }
    EXPECT_LT(worst_mean, 1e-12);
    EXPECT_LT(worst_omega, 5e-12);
    EXPECT_LT(worst_ratio, 1.0);
    // Every mode as accurate as the serial run's (the tool's own gate is the 1e-8 backward error): ρ within
    // 10x of the serial run's worst, both at round-off floors of the lowest modes.
    EXPECT_LT(mpi_rho.maxCoeff(), 10.0 * serial_rho.maxCoeff());
    std::printf(
        "-np %d: omega to %.2e (cluster means %.2e), largest principal angle sine %.2e (%.2f of its "
        "bound), max rho %.2e (serial %.2e)\n",
        ranks, worst_omega, worst_mean, worst_sine, worst_ratio, mpi_rho.maxCoeff(), serial_rho.maxCoeff());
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
}  // namespace railmodal::modal
