// The ranks that factorise one sparse matrix together with the distributed MUMPS (docs/formulation.md
// eqs. 2.6o and 5.21): a shifted pencil of the modal stage (modal/shifted_pencil.hpp) or the static stage's
// K_eq (modal/sparse_lu.hpp). Every rank of the group makes the same collective calls, the destructor
// included; the right-hand sides and solutions live on the group's rank 0, the leader. `announce` runs on the
// leader before each collective call, so that the other ranks can be told to make it.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace railmodal::modal {

struct MumpsGroup {
  // The collective calls: a factorisation (of K − σM at `shift`, or of the LU's matrix), a solve with the
  // matrix or its transpose for `columns` right-hand sides, the release of the factors.
  enum class Call { factorize, solve, solve_transposed, release };
  int communicator = 0;  // Fortran handle of the group's communicator (MPI_Comm_c2f)
  int rank = 0, size = 1;
  std::function<void(Call, double shift, Eigen::Index columns)> announce;

  bool distributed() const { return size > 1; }
  bool leader() const { return rank == 0; }
  // On the leader of a group of several ranks: the others are told to make the same call.
  void announce_call(Call call, double shift, Eigen::Index columns) const {
    if (distributed() && leader() && announce) announce(call, shift, columns);
  }
};

}  // namespace railmodal::modal
