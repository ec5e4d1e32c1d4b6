// What the tests of the modal stage on MPI share (tests/modal/mpi_eigs_test.cpp, mpi_group_test.cpp,
// mpi_static_test.cpp): the mirror-symmetric UIC60 test rail (2 m, 1896 DOFs; 120 modes in slices of 15: four
// or five slices per class) and the serial tool's modes of it, mpirun of an MPI tool (build/bin/mpi/…) with
// the serial tool's options, and the comparison of two runs' modes per cluster of (near-)degenerate ω (the
// cyclic rail's exact pairs).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/artifact.hpp"
#include "modal/eigensolver.hpp"
#include "modal/fe_model.hpp"
#include "modal/reduced_model.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/stages/tool_runner.hpp"

namespace railmodal::modal::mpi_test {

// As tests/modal/rail_modes_test.cpp: uniform layers, so the cyclic rail has exact pairs.
inline const std::string kRailOptions =
    "--section-size 0.07 --length 2 --h0 0.5 --graded-fraction 0 --h-outer 0.5";
inline const std::string kEigsOptions = "--modes 120 --solver slicing --slice-modes 15 --modal-damping 0.005";
// Neighbours nearer than this (relative) are one cluster: the exact pairs, split by the assembly's
// round-off to ~1e-12, and nothing else on this rail (its next-nearest modes are 1e-4 apart).
constexpr double kClusterWidth = 1e-8;

struct Modes {
  Eigen::VectorXd omega;
  Eigen::MatrixXd shapes;
};

inline Modes stored(const std::string& path) {
  const io::ArtifactReader reader = open_modes_artifact(path);
  return {reader.read_vector("omega"), reader.read_matrix("shapes")};
}

// Relative residual ‖(K + Kw)φ − ω² M φ‖ / ‖(K + Kw)φ‖ of every mode (eq. 2.7a).
inline Eigen::VectorXd residuals(const SparseMatrix& stiffness, const SparseMatrix& mass,
                                 const Modes& modes) {
  Eigen::VectorXd rho(modes.omega.size());
  for (Eigen::Index r = 0; r < rho.size(); ++r) {
    const Eigen::VectorXd k_phi = stiffness * modes.shapes.col(r);
    rho(r) = (k_phi - modes.omega(r) * modes.omega(r) * (mass * modes.shapes.col(r))).norm() / k_phi.norm();
  }
  return rho;
}

// Two runs' modes of one pencil, the worst over the clusters.
struct Agreement {
  double omega = 0.0;       // |Δω|/ω of a mode
  double mean = 0.0;        // |Δω|/ω of a cluster's mean
  double sine = 0.0;        // the largest principal angle's sine between a cluster's subspaces
  double sine_ratio = 0.0;  // that sine against its Davis–Kahan bound
  // |Δω|/ω of a mode, and of a cluster's mean, against 5e-12 and 1e-12 plus the round-off ε‖K‖₁/(‖M‖₁λ)
  // of a factorisation of K − σM (eq. 2.6p; mpi_group_test.cpp).
  double omega_ratio = 0.0, mean_ratio = 0.0;
};

inline Agreement compare(const SparseMatrix& stiffness, const SparseMatrix& mass, const Modes& serial,
                         const Modes& other) {
  const Eigen::VectorXd serial_rho = residuals(stiffness, mass, serial),
                        other_rho = residuals(stiffness, mass, other);
  const double round_off = std::numeric_limits<double>::epsilon() * one_norm(stiffness) / one_norm(mass);
  const Eigen::Index m = serial.omega.size();
  Agreement worst;
  for (Eigen::Index first = 0, end = 1; first < m; first = end++) {
    while (end < m && serial.omega(end) - serial.omega(end - 1) <= kClusterWidth * serial.omega(end)) ++end;
    const Eigen::Index size = end - first;
    const double lambda = serial.omega(first) * serial.omega(first);
    const double mean_serial = serial.omega.segment(first, size).mean();
    const double mean = std::abs(other.omega.segment(first, size).mean() - mean_serial) / mean_serial;
    worst.mean = std::max(worst.mean, mean);
    worst.mean_ratio = std::max(worst.mean_ratio, mean / (1e-12 + round_off / lambda));
    for (Eigen::Index r = first; r < end; ++r) {
      const double omega = std::abs(other.omega(r) - serial.omega(r)) / serial.omega(r);
      worst.omega = std::max(worst.omega, omega);
      worst.omega_ratio = std::max(worst.omega_ratio, omega / (5e-12 + round_off / lambda));
    }
    // Subspaces: the largest principal angle between the clusters' M-orthonormal bases, bounded by
    // Davis–Kahan (sin θ ≤ residual / gap for each run) by (ρ_serial + ρ_other) / relative gap to the nearest
    // other mode (ρ in the 2-norm, not the theorem's M⁻¹ norm). sin θ_max = ‖(I − P) B‖_M, P the
    // M-orthogonal projector on the serial cluster A, B the other one's basis (not √(1 − cos²), whose
    // round-off is √ε = 1.5e-8).
    const auto a = serial.shapes.middleCols(first, size), b = other.shapes.middleCols(first, size);
    const Eigen::MatrixXd outside = b - a * (a.transpose() * (mass * b));
    const Eigen::MatrixXd gram = outside.transpose() * (mass * outside);
    const double sine = std::sqrt(
        std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram).eigenvalues().maxCoeff()));
    double gap = std::numeric_limits<double>::infinity();
    if (first > 0) gap = std::min(gap, lambda - serial.omega(first - 1) * serial.omega(first - 1));
    if (end < m) gap = std::min(gap, serial.omega(end) * serial.omega(end) - lambda);
    const double bound =
        (serial_rho.segment(first, size).maxCoeff() + other_rho.segment(first, size).maxCoeff()) /
        (gap / lambda);
    worst.sine = std::max(worst.sine, sine);
    worst.sine_ratio = std::max(worst.sine_ratio, sine / bound);
  }
  return worst;
}

// mpirun of the MPI tool and the serial tool in the test's directory.
class MpiEigsTest : public railmodal::testing::ScratchDirTest {
 protected:
  // The test rail's FE artifact (rail.fe.h5).
  void make_rail() {
    require(railmodal::testing::tool("railmodal-mesh-rail") + " --quiet -p " + RAILMODAL_SOURCE_DIR +
            "/mesher/profiles/uic60.toml " + kRailOptions + " -o " + path("rail.mesh.h5"));
    require(railmodal::testing::tool("railmodal-assemble") + " --quiet --mesh " + path("rail.mesh.h5") +
            " -o " + path("rail.fe.h5"));
  }
  // ... and the serial tool's modes of it (serial.modes.h5).
  void make_rail_and_serial_modes() {
    make_rail();
    require(railmodal::testing::tool("railmodal-eigs") + " --quiet" + fe_options() + path("serial.modes.h5"));
    model_ = read_fe_model(path("rail.fe.h5"));
    stiffness_ = base_stiffness(model_, ModalBase::attached);
    serial_ = stored(path("serial.modes.h5"));
    serial_rho_ = residuals(stiffness_, model_.M, serial_);
  }
  // An MPI run's modes artifact against the serial run's: their agreement and the run's worst residual (all
  // infinite, and a failure, if the mode counts differ).
  struct Compared {
    Agreement agreement;
    double max_rho = 0.0;
  };
  Compared compared(const std::string& name) const {
    const Modes modes = stored(path(name));
    EXPECT_EQ(modes.omega.size(), serial_.omega.size());
    if (modes.omega.size() != serial_.omega.size()) {
      const double inf = std::numeric_limits<double>::infinity();
      return {{inf, inf, inf, inf, inf, inf}, inf};
    }
    return {compare(stiffness_, model_.M, serial_, modes), residuals(stiffness_, model_.M, modes).maxCoeff()};
  }

  // The command's exit status; its stderr in last_errors_.
  int run(const std::string& command) {
    const railmodal::testing::ToolRun r =
        railmodal::testing::run_command("OMP_NUM_THREADS=1 " + command, file("stderr.txt"));
    last_errors_ = r.errors;
    return r.status;
  }
  void require(const std::string& command) { ASSERT_EQ(run(command), 0) << command << "\n" << last_errors_; }
  // mpirun of an MPI tool (build/bin/mpi/<tool>), quiet unless asked for its log.
  static std::string mpirun(int ranks, bool quiet = true, const std::string& tool = "railmodal-eigs") {
    return std::string(RAILMODAL_MPIEXEC) + " --allow-run-as-root --oversubscribe -np " +
           std::to_string(ranks) + " " + railmodal::testing::tool("mpi/" + tool) +
           (quiet ? " --quiet " : " ");
  }
  std::string path(const std::string& name) const { return file(name).string(); }
  // The FE artifact and the serial run's options, up to the output path.
  std::string fe_options() const { return " --fe " + path("rail.fe.h5") + " " + kEigsOptions + " -o "; }

  std::string last_errors_;
  FeModel model_;
  SparseMatrix stiffness_;  // K + Kw
  Modes serial_;
  Eigen::VectorXd serial_rho_;
};

}  // namespace railmodal::modal::mpi_test
