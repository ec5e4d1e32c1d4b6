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
// ICNTL(7) = 5 asks for METIS, the smallest factors on the rail meshes where MUMPS has it (quick rail: 2.6e7
// entries). Debian's MUMPS 5.5 is built without METIS and then makes its own choice (INFOG(7): SCOTCH on the
// rails' pencils and K_eq, AMF on small matrices), whose SCOTCH orderings can differ between identical runs
// (docs/validation.md, "The static stage on MPI").
constexpr MUMPS_INT kMetisOrdering = 5;

}  // namespace

MumpsInstance::MumpsInstance(MUMPS_INT sym, const MumpsGroup* group) {
  id.comm_fortran = group ? static_cast<MUMPS_INT>(group->communicator) : own_communicator();
  id.par = 1;
  id.sym = sym;
  call(-1);                                         // initialise
  for (int stream : {1, 2, 3}) icntl(stream) = -1;  // silent: failures become NumericalError
  icntl(4) = 0;
  icntl(7) = kMetisOrdering;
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

void MumpsInstance::solve(double* x, Eigen::Index columns) {
  id.rhs = x;
  id.nrhs = static_cast<MUMPS_INT>(columns);
  id.lrhs = id.n;
  call(3);
}

double MumpsInstance::factor_entries() const {
  const MUMPS_INT entries = infog(29);  // negative: millions of entries
  return entries >= 0 ? static_cast<double>(entries) : -1e6 * static_cast<double>(entries);
}

}  // namespace railmodal::modal
