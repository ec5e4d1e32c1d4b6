#include "modal/sparse_lu.hpp"

#include <stdexcept>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "modal/mumps_instance.hpp"

namespace railmodal::modal {

namespace {

constexpr MUMPS_INT kUnsymmetric = 0;  // SYM = 0: LU with partial (threshold) pivoting

}  // namespace

struct SparseLU::Mumps {
  MumpsGroup group;
  std::vector<MUMPS_INT> rows, columns;  // 1-based coordinates of the entries (on the leader)
  std::vector<double> values;
  double factorization_seconds = 0.0;
  std::unique_ptr<MumpsInstance> instance;

  explicit Mumps(MumpsGroup on) : group(std::move(on)) {}
  void factorize(const Eigen::SparseMatrix<double>& matrix);
};

void SparseLU::Mumps::factorize(const Eigen::SparseMatrix<double>& matrix) {
  if (group.leader() && matrix.rows() != matrix.cols())
    throw InputError(log::cat("sparse LU: ", matrix.rows(), " x ", matrix.cols(), " matrix is not square"));
  group.announce_call(MumpsGroup::Call::factorize, 0.0, 0);
  instance = std::make_unique<MumpsInstance>(kUnsymmetric, group.distributed() ? &group : nullptr);
  MumpsInstance& m = *instance;
  m.icntl(24) = 1;  // detect null pivots: a singular K_eq (V critical)
  if (group.leader()) {
    rows.reserve(static_cast<size_t>(matrix.nonZeros()));
    columns.reserve(rows.capacity());
    values.reserve(rows.capacity());
    for (Eigen::Index j = 0; j < matrix.outerSize(); ++j) {
      for (Eigen::SparseMatrix<double>::InnerIterator a(matrix, j); a; ++a) {
        rows.push_back(static_cast<MUMPS_INT>(a.row() + 1));
        columns.push_back(static_cast<MUMPS_INT>(j + 1));
        values.push_back(a.value());
      }
    }
    m.id.n = static_cast<MUMPS_INT>(matrix.rows());
    m.id.nnz = static_cast<MUMPS_INT8>(values.size());
    m.id.irn = rows.data();
    m.id.jcn = columns.data();
    m.id.a = values.data();
  }
  const TimedScope timed(factorization_seconds);
  m.call(1);  // analysis (centralised input, ICNTL(18) = 0: the leader's entries)
  if (m.infog(1) >= 0) m.factorize();
  if (m.infog(1) < 0 || m.infog(28) > 0) {
    throw NumericalError(log::cat("sparse LU: MUMPS could not factorise the matrix (INFOG(1) = ", m.infog(1),
                                  ", null pivots ", m.infog(28),
                                  "): singular to round-off, or memory is short"));
  }
  // The factors hold what the solves need (no iterative refinement, ICNTL(10) = 0, which would read A).
  rows = {}, columns = {}, values = {};
  m.id.irn = m.id.jcn = nullptr, m.id.a = nullptr;
}

SparseLU::SparseLU(const Eigen::SparseMatrix<double>& matrix)
    : mumps_(std::make_unique<Mumps>(MumpsGroup{})) {
  mumps_->factorize(matrix);
}

SparseLU::SparseLU(const Eigen::SparseMatrix<double>& matrix, MumpsGroup group)
    : mumps_(std::make_unique<Mumps>(std::move(group))) {
#ifndef RAILMODAL_WITH_MPI
  if (mumps_->group.distributed()) throw std::logic_error("sparse LU: a group of ranks needs the MPI build");
#endif
  mumps_->factorize(matrix);
}

SparseLU::~SparseLU() {
  mumps_->group.announce_call(MumpsGroup::Call::release, 0.0, 0);
}

void SparseLU::solve(double* x, Eigen::Index columns, bool transposed) {
  Mumps& m = *mumps_;
  m.group.announce_call(transposed ? MumpsGroup::Call::solve_transposed : MumpsGroup::Call::solve, 0.0,
                        columns);
  MumpsInstance& mumps = *m.instance;
  mumps.icntl(9) = transposed ? 0 : 1;  // ICNTL(9) = 1: A x = b; otherwise Aᵀ x = b
  mumps.solve(m.group.leader() ? x : nullptr, columns);
  if (mumps.infog(1) < 0)
    throw NumericalError(log::cat("sparse LU: MUMPS solve failed (INFOG(1) = ", mumps.infog(1), ")"));
}

SparseLU::Cost SparseLU::cost() const {
  const MumpsInstance& m = *mumps_->instance;
  return {mumps_->factorization_seconds, m.factor_entries(), m.megabytes_per_rank(), m.megabytes_total()};
}

}  // namespace railmodal::modal
