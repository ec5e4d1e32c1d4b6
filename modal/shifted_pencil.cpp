#include "modal/shifted_pencil.hpp"

#include <dmumps_c.h>
#ifdef RAILMODAL_WITH_MPI
#include <mpi.h>
#endif

#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "modal/eigensolver.hpp"

namespace railmodal::modal {

namespace {

#ifdef RAILMODAL_WITH_MPI
// The MPI MUMPS on this rank alone: each rank factorises its own shifts (modal/mpi_slicing.hpp).
MUMPS_INT rank_communicator() {
  return static_cast<MUMPS_INT>(MPI_Comm_c2f(MPI_COMM_SELF));
}
#else
constexpr MUMPS_INT kUseComm = -987654;  // MUMPS's "default communicator" (sequential library)
MUMPS_INT rank_communicator() {
  return kUseComm;
}
#endif
constexpr MUMPS_INT kGeneralSymmetric = 2;  // SYM = 2: LDLᵀ with 1x1 and 2x2 pivots, any inertia
constexpr MUMPS_INT kMetisOrdering = 5;     // the smallest factors on the rail meshes (quick: 2.6e7 entries)
constexpr int kWorkspaceRetries = 3;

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

}  // namespace

struct ShiftedPencil::Mumps {
  DMUMPS_STRUC_C id{};
  // Column-major: Eigen's product stays serial. Its OpenMP version (row-major) leaves libgomp threads
  // spinning between products, against the BLAS threads of the factorisation: 5x slower solves.
  Eigen::SparseMatrix<double> mass;
  std::vector<double> k_upper, m_upper, values;  // K, M, K − σM on the upper triangle's entries
  std::vector<MUMPS_INT> rows, columns;          // 1-based coordinates of those entries
  double sigma = 0.0;
  long long factorizations = 0, solves = 0;
  double factorization_seconds = 0.0, solve_seconds = 0.0;

  ShiftedPencil::Group group;  // this rank alone unless the MPI build's group constructor

  MUMPS_INT& icntl(int i) { return id.icntl[i - 1]; }
  MUMPS_INT infog(int i) const { return id.infog[i - 1]; }
  bool distributed() const { return group.size > 1; }

  void call(MUMPS_INT job) {
    id.job = job;
    dmumps_c(&id);
  }
  // On the leader of a group: the other ranks are told to make the same collective call.
  void announce(ShiftedPencil::Call what, double shift, Eigen::Index columns) const {
    if (distributed() && group.rank == 0) group.announce(what, shift, columns);
  }
  void analyse(const Eigen::SparseMatrix<double>& stiffness, const Eigen::SparseMatrix<double>& mass);
};

void ShiftedPencil::Mumps::analyse(const Eigen::SparseMatrix<double>& stiffness,
                                   const Eigen::SparseMatrix<double>& mass) {
  if (group.rank == 0) this->mass = mass;  // for the Lanczos's products M x, on the leader only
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

  id.par = 1;  // the host (rank 0) factorises too
  id.sym = kGeneralSymmetric;
  call(-1);                                         // initialise
  for (int stream : {1, 2, 3}) icntl(stream) = -1;  // silent: failures become NumericalError
  icntl(4) = 0;
  icntl(7) = kMetisOrdering;
  icntl(13) = 1;  // root front factored like the others, so INFOG(12) counts every negative pivot
  icntl(24) = 1;  // detect null pivots: σ on an eigenvalue
  id.n = static_cast<MUMPS_INT>(stiffness.rows());
  if (distributed()) {
    icntl(18) = 3;  // distributed assembled input: pattern at the analysis, values at each factorisation
    id.nnz_loc = static_cast<MUMPS_INT8>(values.size());
    id.irn_loc = rows.data();
    id.jcn_loc = columns.data();
    id.a_loc = values.data();
  } else {
    id.nnz = static_cast<MUMPS_INT8>(values.size());
    id.irn = rows.data();
    id.jcn = columns.data();
    id.a = values.data();
  }
  call(1);  // analysis
  if (infog(1) < 0) {
    const int error = infog(1);
    call(-2);
    throw NumericalError(
        log::cat("shifted pencil: MUMPS analysis of K - sigma M failed (INFOG(1) = ", error, ")"));
  }
}

ShiftedPencil::ShiftedPencil(const Eigen::SparseMatrix<double>& stiffness,
                             const Eigen::SparseMatrix<double>& mass)
    : mumps_(std::make_unique<Mumps>()) {
  mumps_->id.comm_fortran = rank_communicator();
  mumps_->analyse(stiffness, mass);
}

#ifdef RAILMODAL_WITH_MPI
ShiftedPencil::ShiftedPencil(const Eigen::SparseMatrix<double>& stiffness,
                             const Eigen::SparseMatrix<double>& mass, Group group)
    : mumps_(std::make_unique<Mumps>()) {
  mumps_->group = std::move(group);
  mumps_->id.comm_fortran = static_cast<MUMPS_INT>(mumps_->group.communicator);
  mumps_->analyse(stiffness, mass);
}
#endif

ShiftedPencil::~ShiftedPencil() {
  mumps_->announce(Call::release, 0.0, 0);
  mumps_->call(-2);
}

Eigen::Index ShiftedPencil::size() const {
  return mumps_->id.n;
}
double ShiftedPencil::shift() const {
  return mumps_->sigma;
}

void ShiftedPencil::factorize(double sigma) {
  Mumps& m = *mumps_;
  for (size_t e = 0; e < m.values.size(); ++e) m.values[e] = m.k_upper[e] - sigma * m.m_upper[e];
  m.sigma = sigma;
  ++m.factorizations;
  m.announce(Call::factorize, sigma, 0);
  const TimedScope timed(m.factorization_seconds);
  for (int attempt = 0;; ++attempt) {
    m.call(2);
    // -8/-9: the workspace estimated from the analysis was short (delayed 2x2 pivots): grow it. INFOG is
    // known on every rank of a group, which all retry together.
    const bool short_workspace = m.infog(1) == -8 || m.infog(1) == -9;
    if (!short_workspace || attempt == kWorkspaceRetries) break;
    m.icntl(14) *= 2;
  }
  if (m.infog(1) < 0 || m.infog(28) > 0) {
    throw NumericalError(log::cat("shifted pencil: LDLT of K - sigma M failed at sigma = ", sigma, " (",
                                  eigenvalue_hz(sigma), " Hz; MUMPS INFOG(1) = ", m.infog(1),
                                  ", null pivots ", m.infog(28),
                                  "): sigma is an eigenvalue to round-off or memory is short"));
  }
}

Eigen::Index ShiftedPencil::negative_pivots() const {
  return mumps_->infog(12);
}

void ShiftedPencil::solve(double* x, Eigen::Index columns) {
  Mumps& m = *mumps_;
  m.announce(Call::solve, m.sigma, columns);
  const TimedScope timed(m.solve_seconds);
  m.id.rhs = m.group.rank == 0 ? x : nullptr;  // centralised right-hand sides and solution
  m.id.nrhs = static_cast<MUMPS_INT>(columns);
  m.id.lrhs = m.id.n;
  m.call(3);
  if (m.infog(1) < 0) {
    throw NumericalError(log::cat("shifted pencil: MUMPS solve failed (INFOG(1) = ", m.infog(1), ")"));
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
  return mumps_->infog(18);
}
double ShiftedPencil::factorization_megabytes_total() const {
  return mumps_->infog(19);
}

double ShiftedPencil::factor_entries() const {
  const MUMPS_INT entries = mumps_->infog(29);  // negative: millions of entries
  return entries >= 0 ? static_cast<double>(entries) : -1e6 * static_cast<double>(entries);
}

}  // namespace railmodal::modal
