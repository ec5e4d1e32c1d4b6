#include "modal/mpi_session.hpp"

#include <cblas.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdlib>
#include <thread>

namespace railmodal::modal::mpi {

Session::Session(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  int ranks_on_node = 1, node_rank = 0;
  MPI_Comm_size(node, &ranks_on_node);
  MPI_Comm_rank(node, &node_rank);
  MPI_Comm_free(&node);
  int first_on_node = node_rank == 0 ? 1 : 0;
  MPI_Allreduce(&first_on_node, &nodes_, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  shared_threads_ = std::max(1, cores / ranks_on_node);
  blas_threads_ = openblas_get_num_threads(), eigen_threads_ = Eigen::nbThreads();
  share_node_cores();
}

Session::~Session() {
  wait_for_all(MPI_COMM_WORLD);
  MPI_Finalize();
}

void Session::use_node_cores() const {
  openblas_set_num_threads(blas_threads_);
  Eigen::setNbThreads(eigen_threads_);
}

void Session::share_node_cores() const {
  openblas_set_num_threads(std::min(shared_threads_, blas_threads_));
  Eigen::setNbThreads(std::min(shared_threads_, eigen_threads_));
}

void Session::abort(int status) const {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::abort();  // not reached: MPI_Abort ends the job
}

void wait_without_polling(MPI_Request& request, std::chrono::microseconds period) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(period);
  }
}

void wait_for_all(MPI_Comm communicator) {
  MPI_Request request;
  MPI_Ibarrier(communicator, &request);
  wait_without_polling(request, std::chrono::milliseconds(2));
}

void send_doubles(const double* data, std::int64_t size, int destination, MPI_Comm communicator) {
  for (std::int64_t offset = 0; offset < size; offset += kMessageDoubles) {
    MPI_Send(data + offset, static_cast<int>(std::min(kMessageDoubles, size - offset)), MPI_DOUBLE,
             destination, 0, communicator);
  }
}

void receive_doubles(double* data, std::int64_t size, int source, MPI_Comm communicator) {
  for (std::int64_t offset = 0; offset < size; offset += kMessageDoubles) {
    MPI_Recv(data + offset, static_cast<int>(std::min(kMessageDoubles, size - offset)), MPI_DOUBLE, source, 0,
             communicator, MPI_STATUS_IGNORE);
  }
}

CommandChannel::CommandChannel(MPI_Comm ranks) {
  MPI_Comm_dup(ranks, &commands_);
}

CommandChannel::~CommandChannel() {
  MPI_Comm_free(&commands_);
}

void CommandChannel::broadcast(Command& command) const {
  MPI_Request request;
  MPI_Ibcast(&command, sizeof(Command), MPI_BYTE, 0, commands_, &request);
  wait_without_polling(request, std::chrono::microseconds(200));
}

MumpsGroup CommandChannel::mumps_group(MPI_Comm ranks, int rank, int target) const {
  int size = 1;
  MPI_Comm_size(ranks, &size);
  auto announce = [this, target](MumpsGroup::Call call, double sigma, Eigen::Index columns) {
    broadcast({Command::Kind::call, call, target, sigma, columns});
  };
  return {static_cast<int>(MPI_Comm_c2f(ranks)), rank, size, announce};
}

}  // namespace railmodal::modal::mpi
