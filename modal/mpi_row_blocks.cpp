#include "modal/mpi_row_blocks.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include "common/log.hpp"
#include "modal/mpi_session.hpp"

namespace railmodal::modal::mpi {

namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Index = Eigen::Index;

// Rows [n r / P, n (r + 1) / P) for rank r.
Index block_begin(Index n, int rank, int size) {
  return n * rank / size;
}

// J_r: the rows [begin, end), every column any of the matrices has in them and every row it has in those
// columns (for a matrix whose pattern is not symmetric: the columns' sums of |A − Aᵀ|), ascending.
std::vector<Index> neighbourhood(const std::vector<const Sparse*>& matrices, Index begin, Index end) {
  const Index n = matrices.front()->rows();
  std::vector<bool> held(n, false);
  for (Index i = begin; i < end; ++i) held[i] = true;
  for (const Sparse* a : matrices) {
    for (Index j = 0; j < a->outerSize(); ++j) {
      const bool own_column = j >= begin && j < end;
      for (Sparse::InnerIterator it(*a, j); it; ++it) {
        if (it.row() >= begin && it.row() < end) held[j] = true;
        if (own_column) held[it.row()] = true;
      }
    }
  }
  std::vector<Index> rows;
  for (Index i = 0; i < n; ++i) {
    if (held[i]) rows.push_back(i);
  }
  return rows;
}

// A(J, J), J ascending (`position`: each DOF's place in J, −1 outside): each column's entries kept in A's
// order, so that a product with a row of it adds the same terms in the same order as A's row.
Sparse principal_block(const Sparse& a, const std::vector<Index>& rows, const std::vector<Index>& position) {
  const Index size = static_cast<Index>(rows.size());
  Sparse block(size, size);
  Index entries = 0;
  for (const Index j : rows) entries += a.outerIndexPtr()[j + 1] - a.outerIndexPtr()[j];
  block.reserve(entries);
  for (Index k = 0; k < size; ++k) {
    block.startVec(k);
    for (Sparse::InnerIterator it(a, rows[k]); it; ++it) {
      if (position[it.row()] >= 0) block.insertBack(position[it.row()], k) = it.value();
    }
  }
  block.finalize();
  return block;
}

// out = X(rows, [first, first + out.cols())), rows ascending, copied by runs of consecutive rows.
void copy_rows(const Eigen::MatrixXd& x, const std::vector<Index>& rows, Index first,
               Eigen::Ref<Eigen::MatrixXd> out) {
  for (std::size_t k = 0; k < rows.size();) {
    std::size_t end = k + 1;
    while (end < rows.size() && rows[end] == rows[end - 1] + 1) ++end;
    const Index run = static_cast<Index>(end - k);
    out.middleRows(static_cast<Index>(k), run) = x.block(rows[k], first, run, out.cols());
    k = end;
  }
}

// Sums `size` doubles over the ranks, on rank 0 only (`everywhere`: on every rank), in messages of at most
// kMessageDoubles.
void sum_doubles(double* data, Index size, bool everywhere, MPI_Comm communicator, int rank) {
  for (Index offset = 0; offset < size; offset += kMessageDoubles) {
    const int count = static_cast<int>(std::min<Index>(kMessageDoubles, size - offset));
    if (everywhere) {
      MPI_Allreduce(MPI_IN_PLACE, data + offset, count, MPI_DOUBLE, MPI_SUM, communicator);
    } else {
      MPI_Reduce(rank == 0 ? MPI_IN_PLACE : data + offset, data + offset, count, MPI_DOUBLE, MPI_SUM, 0,
                 communicator);
    }
  }
}

void broadcast_indices(std::vector<Index>& values, MPI_Comm communicator) {
  static_assert(sizeof(Index) == sizeof(std::int64_t));
  std::int64_t size = static_cast<std::int64_t>(values.size());
  MPI_Bcast(&size, 1, MPI_INT64_T, 0, communicator);
  values.resize(size);
  MPI_Bcast(values.data(), static_cast<int>(size), MPI_INT64_T, 0, communicator);
}

}  // namespace

// One projection of rank 0's: which matrix (−1: none, serve() ends), the modes J (all when empty) and the
// quadrature (all DOFs, weight 1, when empty).
struct RowBlocks::Request {
  std::int64_t matrix = -1;
  std::vector<Index> modes;
  DofQuadrature quadrature;

  // From rank 0 to the others, which wait for it without polling (rank 0 works alone between requests).
  void broadcast(MPI_Comm communicator, int rank) {
    MPI_Request header;
    MPI_Ibcast(&matrix, 1, MPI_INT64_T, 0, communicator, &header);
    wait_without_polling(header, std::chrono::milliseconds(1));
    if (matrix < 0) return;
    broadcast_indices(modes, communicator);
    broadcast_indices(quadrature.dofs, communicator);
    if (rank != 0) quadrature.weights.resize(quadrature.dofs.size());
    MPI_Bcast(quadrature.weights.data(), static_cast<int>(quadrature.weights.size()), MPI_DOUBLE, 0,
              communicator);
  }
};

RowBlocks::RowBlocks(MPI_Comm communicator, std::vector<const Sparse*> matrices, const EigenPairs& modes)
    : communicator_(communicator), matrices_(std::move(matrices)) {
  MPI_Comm_rank(communicator_, &rank_);
  MPI_Comm_size(communicator_, &size_);
  wait_for_all(communicator_);  // rank 0 merges the modes meanwhile: the others sleep
  const Index n = matrices_.front()->rows();
  begin_ = block_begin(n, rank_, size_), count_ = block_begin(n, rank_ + 1, size_) - begin_;
  neighbourhood_ = neighbourhood(matrices_, begin_, begin_ + count_);
  own_offset_ =
      std::lower_bound(neighbourhood_.begin(), neighbourhood_.end(), begin_) - neighbourhood_.begin();
  std::vector<Index> position(n, -1);
  for (std::size_t k = 0; k < neighbourhood_.size(); ++k) position[neighbourhood_[k]] = static_cast<Index>(k);
  // Each matrix's block, and its norms and symmetry from the ranks' columns (the whole matrix's, exactly).
  std::vector<std::array<double, 3>> norms;
  for (const Sparse* a : matrices_) {
    blocks_.push_back(principal_block(*a, neighbourhood_, position));
    norms.push_back(symmetry_norms(blocks_.back(), own_offset_, count_));
  }
  MPI_Allreduce(MPI_IN_PLACE, norms.data(), static_cast<int>(3 * norms.size()), MPI_DOUBLE, MPI_MAX,
                communicator_);
  for (const std::array<double, 3>& norm : norms) {
    one_norms_.push_back(norm[0]);
    symmetries_.push_back(symmetry_of(norm));
  }
  log::info("mpi: rank ", rank_, " checks and projects DOFs [", begin_, ", ", begin_ + count_, ") with ",
            static_cast<Index>(neighbourhood_.size()) - count_, " neighbouring DOFs");
  log::Stopwatch clock;

  // ω to every rank, and to each its rows J_r of Φ, sent by rank 0 in column blocks of at most
  // kMessageDoubles.
  std::int64_t m = rank_ == 0 ? modes.omega.size() : 0;
  MPI_Bcast(&m, 1, MPI_INT64_T, 0, communicator_);
  modes_.omega = rank_ == 0 ? modes.omega : Eigen::VectorXd(m);
  MPI_Bcast(modes_.omega.data(), static_cast<int>(m), MPI_DOUBLE, 0, communicator_);
  const Index held = static_cast<Index>(neighbourhood_.size());
  modes_.shapes.resize(held, m);
  const Index width = std::max<Index>(1, kMessageDoubles / std::max<Index>(1, n));
  if (rank_ != 0) {
    std::int64_t rows = held;
    MPI_Send(&rows, 1, MPI_INT64_T, 0, 0, communicator_);
    MPI_Send(neighbourhood_.data(), static_cast<int>(held), MPI_INT64_T, 0, 0, communicator_);
    for (Index c = 0; c < m; c += width) {
      const Index columns = std::min(width, m - c);
      receive_doubles(modes_.shapes.middleCols(c, columns).data(), held * columns, 0, communicator_);
    }
    return;
  }
  copy_rows(modes.shapes, neighbourhood_, 0, modes_.shapes);
  std::vector<double> buffer;  // one for all the messages: fresh pages cost more than the copy
  for (int source = 1; source < size_; ++source) {
    std::int64_t rows = 0;
    MPI_Recv(&rows, 1, MPI_INT64_T, source, 0, communicator_, MPI_STATUS_IGNORE);
    std::vector<Index> theirs(rows);
    MPI_Recv(theirs.data(), static_cast<int>(rows), MPI_INT64_T, source, 0, communicator_, MPI_STATUS_IGNORE);
    buffer.resize(std::max<std::size_t>(buffer.size(), rows * std::min(width, m)));
    for (Index c = 0; c < m; c += width) {
      Eigen::Map<Eigen::MatrixXd> block(buffer.data(), rows, std::min(width, m - c));
      copy_rows(modes.shapes, theirs, c, block);
      send_doubles(block.data(), block.size(), source, communicator_);
    }
  }
  log::info("mpi: the modes' rows sent to the ranks in ", clock.lap(), " s");
}

ModeQuality RowBlocks::quality(const Sparse& stiffness, const Sparse& mass,
                               const Eigen::MatrixXd& rigid_fields) const {
  const int k = index_of(stiffness), m = index_of(mass);
  const QualityRows rows{
      own_offset_,
      count_,
      one_norm(stiffness),
      one_norm(mass),
      symmetries_[k],
      symmetries_[m],
      mass_times_rigid_basis(mass, rigid_fields).middleRows(begin_, count_),
      [this](double* sums, Index size) { sum_doubles(sums, size, true, communicator_, rank_); }};
  return mode_quality(blocks_[k], blocks_[m], modes_, rows);
}

int RowBlocks::index_of(const Sparse& a) const {
  const auto found = std::find(matrices_.begin(), matrices_.end(), &a);
  if (found == matrices_.end()) throw std::logic_error("RowBlocks: a matrix it was not given");
  return static_cast<int>(found - matrices_.begin());
}

// This rank's sum of eq. 2.7g: the quadrature's DOFs (all, weight 1, when empty) among its rows I_r.
Eigen::MatrixXd RowBlocks::project_block(const Request& request) const {
  DofQuadrature own;
  auto add = [&](Index dof, double weight) {
    if (dof < begin_ || dof >= begin_ + count_) return;
    own.dofs.push_back(own_offset_ + dof - begin_);  // I_r is contiguous in J_r
    own.weights.push_back(weight);
  };
  if (request.quadrature.dofs.empty()) {
    for (Index i = begin_; i < begin_ + count_; ++i) add(i, 1.0);
  } else {
    for (std::size_t k = 0; k < request.quadrature.dofs.size(); ++k)
      add(request.quadrature.dofs[k], request.quadrature.weights[k]);
  }
  const Index m = request.modes.empty() ? modes_.shapes.cols() : static_cast<Index>(request.modes.size());
  Eigen::MatrixXd sum = own.dofs.empty() ? Eigen::MatrixXd::Zero(m, m)
                                         : project_sparse(blocks_[request.matrix], modes_.shapes,
                                                          request.modes, own, symmetries_[request.matrix]);
  sum_doubles(sum.data(), sum.size(), false, communicator_, rank_);
  return sum;
}

SparseProjection RowBlocks::projection() const {
  return [this](const Sparse& a, const std::vector<Index>& modes, const DofQuadrature& quadrature) {
    Request request{index_of(a), modes, quadrature};
    request.broadcast(communicator_, rank_);
    return project_block(request);
  };
}

void RowBlocks::stop() const {
  Request().broadcast(communicator_, rank_);
}

void RowBlocks::serve() const {
  for (Request request;; request = Request()) {
    request.broadcast(communicator_, rank_);
    if (request.matrix < 0) return;
    project_block(request);
  }
}

}  // namespace railmodal::modal::mpi
