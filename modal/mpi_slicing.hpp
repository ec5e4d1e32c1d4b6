// The modal stage on MPI (docs/formulation.md §2.6, eqs. 2.6k–2.6n; docs/usage.md, "railmodal-eigs on MPI"):
// the symmetry classes of a mirror-symmetric rail (eq. 2.6i) and the slices of each class's spectrum over the
// ranks of `mpirun -np N build/bin/mpi/railmodal-eigs`. The slice boundaries are placed by inertia counts
// before any mode is solved (every boundary's count proves its slice complete, eq. 2.6d), each rank prefers
// the slices of one class (ranks per class by the classes' mode counts) and takes the remaining slices of
// the other class when its own are handed out (a shared counter per class on rank 0). Each rank factorises
// its shifts with MUMPS on MPI_COMM_SELF, or (--ranks-per-slice G, eq. 2.6o) the ranks work in groups of G,
// each group one worker of that plan whose leader runs the Lanczos and whose ranks factorise and solve
// together with the distributed MUMPS; the modes are merged in ascending ω on rank 0.
#pragma once

#include <optional>

#include "modal/eigensolver.hpp"
#include "modal/mirror_symmetry.hpp"
#include "modal/mpi_session.hpp"
#include "modal/slicing_eigensolver.hpp"

namespace railmodal::modal::mpi {

// InputError unless the job's ranks are a whole number of groups of `ranks_per_slice` (eq. 2.6o).
void require_groups(int ranks_per_slice, const Session& session);

// The lowest modes over the ranks of MPI_COMM_WORLD: every rank calls lowest_modes with the same pencil
// and selection; rank 0 returns the modes (the same as SlicingEigensolver's, by class through
// MirrorSplitEigensolver's when `mirror` is given), the other ranks an empty set. The ranks work in groups of
// `ranks_per_slice` consecutive ranks, each group one worker of the plan whose shifted pencils are
// factorised by the distributed MUMPS on the group's ranks (eq. 2.6o; 1: each rank alone, MPI_COMM_SELF).
class MpiSlicingEigensolver final : public SymmetricEigensolver {
 public:
  MpiSlicingEigensolver(SlicingOptions options, std::optional<MirrorMap> mirror, const Session& session,
                        int ranks_per_slice);
  EigenPairs lowest_modes(const Eigen::SparseMatrix<double>& stiffness,
                          const Eigen::SparseMatrix<double>& mass,
                          const ModeSelection& selection) const override;

 private:
  SlicingOptions options_;
  std::optional<MirrorMap> mirror_;
  const Session& session_;
  int ranks_per_slice_ = 1;
};

}  // namespace railmodal::modal::mpi
