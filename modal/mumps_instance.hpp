// One MUMPS instance (DMUMPS_STRUC_C) and what every caller of MUMPS shares: the communicator of this
// process alone, silent output, the fill-reducing ordering, the factorisation with workspace growth, the
// solve, timing. Internal to the libraries
// that call MUMPS (railmodal_mumps, railmodal_mumps_mpi: modal/CMakeLists.txt), built once per MUMPS build.
#pragma once

#include <dmumps_c.h>

#include <Eigen/Core>
#include <chrono>

#include "modal/mumps_group.hpp"

namespace railmodal::modal {

class MumpsInstance {
 public:
  // SYM (0: LU; 2: LDLᵀ of a general symmetric matrix), on `group`'s communicator, or on this process alone
  // (MPI_COMM_SELF in the MPI build) when it is null. The host takes part in the factorisation (PAR = 1).
  MumpsInstance(MUMPS_INT sym, const MumpsGroup* group);
  ~MumpsInstance();
  MumpsInstance(const MumpsInstance&) = delete;
  MumpsInstance& operator=(const MumpsInstance&) = delete;

  MUMPS_INT& icntl(int i) { return id.icntl[i - 1]; }
  MUMPS_INT infog(int i) const { return id.infog[i - 1]; }
  void call(MUMPS_INT job);
  // JOB = 3 for `columns` right-hand sides: x (n x columns, column-major) on the host, overwritten by the
  // solutions (centralised); the other ranks of a group pass null. INFOG(1) < 0 on failure.
  void solve(double* x, Eigen::Index columns);
  // JOB = 2, the workspace estimated by the analysis grown and the call repeated when it was short (INFOG(1)
  // = -8 or -9, delayed pivots); INFOG is known on every rank of a group, which all retry together.
  void factorize();
  // Entries of the factors (8 bytes each), and MUMPS's memory (MB) for them on the rank that needs the most
  // (INFOG(18)) and over all the ranks (INFOG(19)).
  double factor_entries() const;
  double megabytes_per_rank() const { return infog(18); }
  double megabytes_total() const { return infog(19); }

  DMUMPS_STRUC_C id{};
};

// Adds the seconds of its lifetime to `total`.
class TimedScope {
 public:
  explicit TimedScope(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~TimedScope() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  TimedScope(const TimedScope&) = delete;
  TimedScope& operator=(const TimedScope&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace railmodal::modal
