#include "modal/shifted_pencil.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "modal/eigensolver.hpp"
#include "modal/mumps_instance.hpp"

namespace railmodal::modal {

namespace {

constexpr MUMPS_INT kGeneralSymmetric = 2;  // SYM = 2: LDLᵀ with 1x1 and 2x2 pivots, any inertia

}  // namespace

struct ShiftedPencil::Mumps {
  // Column-major: Eigen's product stays serial. Its OpenMP version (row-major) leaves libgomp threads
  // spinning between products, against the BLAS threads of the factorisation: 5x slower solves.
  Eigen::SparseMatrix<double> mass;
  std::vector<double> k_upper, m_upper, values;  // K, M, K − σM on the upper triangle's entries
  std::vector<MUMPS_INT> rows, columns;          // 1-based coordinates of those entries
  double sigma = 0.0;
  long long factorizations = 0, solves = 0;
  double factorization_seconds = 0.0, solve_seconds = 0.0;

  ShiftedPencil::Group group;  // this rank alone unless the MPI build's group constructor
  std::unique_ptr<MumpsInstance> instance;

  explicit Mumps(ShiftedPencil::Group on = {}) : group(std::move(on)) {}
  void analyse(const Eigen::SparseMatrix<double>& stiffness, const Eigen::SparseMatrix<double>& mass);
};

void ShiftedPencil::Mumps::analyse(const Eigen::SparseMatrix<double>& stiffness,
                                   const Eigen::SparseMatrix<double>& mass) {
  if (group.leader()) this->mass = mass;  // for the Lanczos's products M x, on the leader only
  // K and M on their union pattern (explicit zeros kept), upper triangles, as coordinates; in a group each
  // rank keeps its share of them, entries [e r / G, e (r + 1) / G) (eq. 2.6o).
  const Eigen::SparseMatrix<double> k_union = stiffness + 0.0 * mass, m_union = 0.0 * stiffness + mass;
  Eigen::Index entries = 0;  // in the upper triangle
  for (Eigen::Index j = 0; j < k_union.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator k(k_union, j); k && k.row() <= j; ++k) ++entries;
  }
  const Eigen::Index first = entries * group.rank / group.size, end = entries * (group.rank + 1) / group.size;
  Eigen::Index next = 0;
  for (Eigen::Index j = 0; j < k_union.outerSize(); ++j) {
    Eigen::SparseMatrix<double>::InnerIterator k(k_union, j), mm(m_union, j);
    for (; k; ++k, ++mm) {
      if (k.row() > j) continue;
      const Eigen::Index entry = next++;
      if (entry < first || entry >= end) continue;
      rows.push_back(static_cast<MUMPS_INT>(k.row() + 1));
      columns.push_back(static_cast<MUMPS_INT>(j + 1));
      k_upper.push_back(k.value());
      m_upper.push_back(mm.value());
    }
  }
  values.resize(k_upper.size());

  instance = std::make_unique<MumpsInstance>(kGeneralSymmetric, group.distributed() ? &group : nullptr);
  MumpsInstance& m = *instance;
  m.icntl(13) = 1;  // root front factored like the others, so INFOG(12) counts every negative pivot
  m.icntl(24) = 1;  // detect null pivots: σ on an eigenvalue
  m.id.n = static_cast<MUMPS_INT>(stiffness.rows());
  if (group.distributed()) {
    m.icntl(18) = 3;  // distributed assembled input: pattern at the analysis, values at each factorisation
    m.id.nnz_loc = static_cast<MUMPS_INT8>(values.size());
    m.id.irn_loc = rows.data();
    m.id.jcn_loc = columns.data();
    m.id.a_loc = values.data();
  } else {
    m.id.nnz = static_cast<MUMPS_INT8>(values.size());
    m.id.irn = rows.data();
    m.id.jcn = columns.data();
    m.id.a = values.data();
  }
  m.call(1);  // analysis
  if (m.infog(1) < 0) {
    throw NumericalError(
        log::cat("shifted pencil: MUMPS analysis of K - sigma M failed (INFOG(1) = ", m.infog(1), ")"));
  }
}

ShiftedPencil::ShiftedPencil(const Eigen::SparseMatrix<double>& stiffness,
                             const Eigen::SparseMatrix<double>& mass)
    : mumps_(std::make_unique<Mumps>()) {
  mumps_->analyse(stiffness, mass);
}

#ifdef RAILMODAL_WITH_MPI
ShiftedPencil::ShiftedPencil(const Eigen::SparseMatrix<double>& stiffness,
                             const Eigen::SparseMatrix<double>& mass, Group group)
    : mumps_(std::make_unique<Mumps>(std::move(group))) {
  mumps_->analyse(stiffness, mass);
}
#endif

ShiftedPencil::~ShiftedPencil() {
  mumps_->group.announce_call(Call::release, 0.0, 0);
}

Eigen::Index ShiftedPencil::size() const {
  return mumps_->instance->id.n;
}
double ShiftedPencil::shift() const {
  return mumps_->sigma;
}

void ShiftedPencil::factorize(double sigma) {
  Mumps& m = *mumps_;
  for (size_t e = 0; e < m.values.size(); ++e) m.values[e] = m.k_upper[e] - sigma * m.m_upper[e];
  m.sigma = sigma;
  ++m.factorizations;
  m.group.announce_call(Call::factorize, sigma, 0);
  MumpsInstance& mumps = *m.instance;
  {
    const TimedScope timed(m.factorization_seconds);
    mumps.factorize();
  }
  if (mumps.infog(1) < 0 || mumps.infog(28) > 0) {
    throw NumericalError(log::cat("shifted pencil: LDLT of K - sigma M failed at sigma = ", sigma, " (",
                                  eigenvalue_hz(sigma), " Hz; MUMPS INFOG(1) = ", mumps.infog(1),
                                  ", null pivots ", mumps.infog(28),
                                  "): sigma is an eigenvalue to round-off or memory is short"));
  }
}

Eigen::Index ShiftedPencil::negative_pivots() const {
  return mumps_->instance->infog(12);
}

void ShiftedPencil::solve(double* x, Eigen::Index columns) {
  Mumps& m = *mumps_;
  m.group.announce_call(Call::solve, m.sigma, columns);
  const TimedScope timed(m.solve_seconds);
  MumpsInstance& mumps = *m.instance;
  mumps.solve(m.group.leader() ? x : nullptr, columns);
  if (mumps.infog(1) < 0) {
    throw NumericalError(log::cat("shifted pencil: MUMPS solve failed (INFOG(1) = ", mumps.infog(1), ")"));
  }
  m.solves += columns;
}

void ShiftedPencil::multiply_mass(const double* x, double* y) const {
  const Eigen::Index n = size();
  Eigen::Map<Eigen::VectorXd>(y, n).noalias() = mumps_->mass * Eigen::Map<const Eigen::VectorXd>(x, n);
}

long long ShiftedPencil::factorizations() const {
  return mumps_->factorizations;
}
long long ShiftedPencil::solves() const {
  return mumps_->solves;
}
double ShiftedPencil::factorization_seconds() const {
  return mumps_->factorization_seconds;
}
double ShiftedPencil::solve_seconds() const {
  return mumps_->solve_seconds;
}

double ShiftedPencil::factorization_megabytes_per_rank() const {
  return mumps_->instance->megabytes_per_rank();
}
double ShiftedPencil::factorization_megabytes_total() const {
  return mumps_->instance->megabytes_total();
}

double ShiftedPencil::factor_entries() const {
  return mumps_->instance->factor_entries();
}

}  // namespace railmodal::modal
