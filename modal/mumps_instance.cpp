#include "modal/mumps_instance.hpp"

#ifdef RAILMODAL_WITH_MPI
#include <mpi.h>
#endif

namespace railmodal::modal {

namespace {

#ifdef RAILMODAL_WITH_MPI
// The MPI MUMPS on this rank alone: each rank factorises its own matrices (modal/mpi_slicing.hpp).
MUMPS_INT own_communicator() {
  return static_cast<MUMPS_INT>(MPI_Comm_c2f(MPI_COMM_SELF));
}
#else
constexpr MUMPS_INT kUseComm = -987654;  // MUMPS's "default communicator" (sequential library)
MUMPS_INT own_communicator() {
  return kUseComm;
}
#endif
constexpr int kWorkspaceRetries = 3;

}  // namespace

MumpsInstance::MumpsInstance(MUMPS_INT sym, const MumpsGroup* group) {
  id.comm_fortran = group ? static_cast<MUMPS_INT>(group->communicator) : own_communicator();
  id.par = 1;
  id.sym = sym;
  call(-1);                                         // initialise
  for (int stream : {1, 2, 3}) icntl(stream) = -1;  // silent: failures become NumericalError
  icntl(4) = 0;
}

MumpsInstance::~MumpsInstance() {
  call(-2);
}

void MumpsInstance::call(MUMPS_INT job) {
  id.job = job;
  dmumps_c(&id);
}

void MumpsInstance::factorize() {
  for (int attempt = 0;; ++attempt) {
    call(2);
    const bool short_workspace = infog(1) == -8 || infog(1) == -9;
    if (!short_workspace || attempt == kWorkspaceRetries) return;
    icntl(14) *= 2;
  }
}

double MumpsInstance::factor_entries() const {
  const MUMPS_INT entries = infog(29);  // negative: millions of entries
  return entries >= 0 ? static_cast<double>(entries) : -1e6 * static_cast<double>(entries);
}

}  // namespace railmodal::modal
