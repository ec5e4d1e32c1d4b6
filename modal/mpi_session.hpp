// What the modal and static stages on MPI share (docs/usage.md, "The modal and static stages on MPI"): the
// job's MPI session, waits that leave the core to a rank still working, and the channel on which a group's
// leader tells its other ranks which collective MUMPS call to make next (modal/mumps_group.hpp).
#pragma once

#include <mpi.h>

#include <chrono>
#include <cstdint>

#include "modal/mumps_group.hpp"

namespace railmodal::modal::mpi {

// MPI for a tool's main(): MPI_Init_thread, and OpenBLAS and Eigen on the cores of the node shared by its
// ranks (MUMPS's fronts and the Lanczos's GEMMs on max(1, cores / ranks on the node) threads each); at the
// end a barrier that waits without polling (a rank done early leaves its core to rank 0), then MPI_Finalize.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  // The nodes (shared-memory machines) the ranks run on.
  int nodes() const { return nodes_; }
  // The tool's failure ends the job: MPI_Abort with its exit status (after the tool logged the error), so
  // that no rank waits on it and no artifact is written.
  [[noreturn]] void abort(int status) const;
  // OpenBLAS and Eigen back on the threads they had before the ranks shared the node: rank 0 alone works on
  // (merge, checks, projection, write), the others wait without polling.
  void use_node_cores() const;
  // OpenBLAS and Eigen on this rank's share of the node's cores again, as when the session began: all ranks
  // work (the distributed checks and projections, modal/mpi_row_blocks.hpp).
  void share_node_cores() const;

 private:
  int rank_ = 0, size_ = 1, nodes_ = 1;
  int blas_threads_ = 1, eigen_threads_ = 1;  // before the ranks shared the node
  int shared_threads_ = 1;                    // this rank's share of the node's cores
};

// Until `request` completes, without OpenMPI's busy polling of a blocking call: a waiting rank would take the
// core of a rank still factorising (2 ranks on this 2-core machine).
void wait_without_polling(MPI_Request& request, std::chrono::microseconds period);
// Until every rank of the communicator has come here.
void wait_for_all(MPI_Comm communicator);

// MPI counts are int: large arrays travel in messages of at most 2^27 doubles (1 GiB) each.
inline constexpr std::int64_t kMessageDoubles = std::int64_t{1} << 27;
// `size` doubles to or from one rank, in messages of at most kMessageDoubles.
void send_doubles(const double* data, std::int64_t size, int destination, MPI_Comm communicator);
void receive_doubles(double* data, std::int64_t size, int source, MPI_Comm communicator);

// What a group's leader tells the group's other ranks to do (eqs. 2.6o, 5.21): build their part of a matrix
// (`target`: a symmetry class's pencil), make one of its collective MUMPS calls, or stop.
struct Command {
  enum class Kind : int { open, call, stop };
  Kind kind = Kind::stop;
  MumpsGroup::Call call = MumpsGroup::Call::release;
  int target = 0;
  double sigma = 0.0;
  std::int64_t columns = 0;
};

// The leader's commands to the ranks of a communicator, on a duplicate of it (apart from MUMPS's own
// messages); a rank waiting for its next command sleeps in 0.2 ms steps (a solve on the test rail takes
// ~0.1 ms).
class CommandChannel {
 public:
  explicit CommandChannel(MPI_Comm ranks);
  ~CommandChannel();
  CommandChannel(const CommandChannel&) = delete;
  CommandChannel& operator=(const CommandChannel&) = delete;

  // On the leader (rank 0 of the communicator): sends `command`; on the others: receives it.
  void broadcast(Command& command) const;
  void broadcast(Command&& command) const { broadcast(command); }
  // The MUMPS group of the communicator's ranks for one matrix (`target`), whose leader announces each
  // collective call on this channel; `rank` is this process's rank in the communicator.
  MumpsGroup mumps_group(MPI_Comm ranks, int rank, int target) const;

 private:
  MPI_Comm commands_ = MPI_COMM_NULL;
};

}  // namespace railmodal::modal::mpi
