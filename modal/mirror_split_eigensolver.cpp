#include "modal/mirror_split_eigensolver.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <optional>
#include <tuple>
#include <utility>

#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/log.hpp"
#include "modal/blas.hpp"
#include "modal/eigensolver.hpp"
#include "modal/shifted_pencil.hpp"

namespace railmodal::modal {

namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Index = Eigen::Index;
constexpr std::array<Parity, 2> kParities{Parity::even, Parity::odd};

struct ClassPencil {
  Sparse basis, stiffness, mass;  // T, TᵀKT, TᵀMT
};

// The class solves of the two processes: the even class here, the odd one in a child (fork) whose ω and
// shapes come back through shared memory of the size the inertia count fixed. Processes, not threads:
// MUMPS keeps module-level state (its load balancing) and ARPACK SAVE variables, so two solves cannot share
// one. Each process runs OpenBLAS and Eigen on one thread.
class SharedPairs {
 public:
  SharedPairs(Index rows, Index columns) : rows_(rows), columns_(columns) {
    bytes_ = sizeof(Header) + sizeof(double) * static_cast<std::size_t>(columns * (rows + 1));
    memory_ = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (memory_ == MAP_FAILED) {
      throw NumericalError(
          log::cat("mirror split: no shared memory of ", bytes_ * 1e-9, " GB for the odd class"));
    }
    header() = Header{};
  }
  ~SharedPairs() { munmap(memory_, bytes_); }
  SharedPairs(const SharedPairs&) = delete;
  SharedPairs& operator=(const SharedPairs&) = delete;

  // In the child: the class's pairs, or its failure.
  void store(const EigenPairs& pairs) {
    if (pairs.omega.size() != columns_ || pairs.shapes.rows() != rows_) {
      fail(Failure::numerical, "mirror split: the odd class's modes do not fit the space reserved for them");
      return;
    }
    Eigen::Map<Eigen::VectorXd>(data(), columns_) = pairs.omega;
    Eigen::Map<Eigen::MatrixXd>(data() + columns_, rows_, columns_) = pairs.shapes;
    header().failure = Failure::none;
  }
  enum class Failure { none, input, numerical, other };
  void fail(Failure kind, const std::string& message) {
    header().failure = kind;
    const std::size_t size = std::min(message.size(), sizeof(Header::message) - 1);
    std::copy_n(message.data(), size, header().message);
    header().message[size] = '\0';
  }
  // In the parent, after the child has exited: the pairs, or the child's error rethrown.
  EigenPairs take() const {
    const std::string message = header().message;
    switch (header().failure) {
      case Failure::none:
        return {Eigen::Map<const Eigen::VectorXd>(data(), columns_),
                Eigen::Map<const Eigen::MatrixXd>(data() + columns_, rows_, columns_)};
      case Failure::input:
        throw InputError(message);
      case Failure::numerical:
        throw NumericalError(message);
      default:
        throw NumericalError("mirror split: the odd class's process ended without a result");
    }
  }

 private:
  struct Header {
    Failure failure = Failure::other;  // until the child says otherwise (a crash)
    char message[2048] = {};
  };
  Header& header() const { return *static_cast<Header*>(memory_); }
  double* data() const { return reinterpret_cast<double*>(static_cast<char*>(memory_) + sizeof(Header)); }

  Index rows_, columns_;
  std::size_t bytes_ = 0;
  void* memory_ = nullptr;
};

// fork() for the odd class's process: in the child (0 returned) the parent's signal registrations forgotten
// and the kernel's SIGKILL when the parent dies, whatever ends it (SIGKILL included; a parent that died
// before prctl() shows as another parent: the child ends at once); in the parent the child's pid.
pid_t fork_odd_class() {
  std::cerr.flush();
  const pid_t parent = getpid();
  const pid_t child = fork();
  if (child < 0) throw NumericalError("mirror split: fork failed (no second process for the odd class)");
  if (child == 0) {
    interrupt::forget_inherited();
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) std::_Exit(1);
  }
  return child;
}

// waitpid() through interruptions by the parent's handled signals; the child's status.
int reap(pid_t child) {
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// solve(0) here and solve(1) in a child process at the same time, or one after the other when not
// concurrent; the first failure rethrown after both have ended.
template <class Solve>
std::array<EigenPairs, 2> solve_classes(bool concurrent, Index odd_rows, Index odd_count,
                                        const Solve& solve) {
  std::array<EigenPairs, 2> pairs;
  if (!concurrent) {
    pairs[0] = solve(0);
    pairs[1] = solve(1);
    return pairs;
  }
  SharedPairs odd(odd_rows, odd_count);
  const pid_t child = fork_odd_class();
  if (child == 0) {
    try {
      const blas::SerialKernels serial;
      odd.store(solve(1));
    } catch (const InputError& e) {
      odd.fail(SharedPairs::Failure::input, e.what());
    } catch (const std::exception& e) {
      odd.fail(SharedPairs::Failure::numerical, e.what());
    }
    std::_Exit(0);  // no destructors or atexit handlers of the parent's state
  }
  // The parent's SIGINT/SIGTERM/SIGHUP handlers SIGKILL the child before the parent ends.
  interrupt::ChildProcess registered_child(child);
  std::exception_ptr even_failure;
  try {
    const blas::SerialKernels serial;
    pairs[0] = solve(0);
  } catch (...) {
    even_failure = std::current_exception();
    kill(child, SIGTERM);
  }
  const int status = reap(child);
  registered_child.release();  // reaped: its pid may be another process's from now on
  if (even_failure) std::rethrow_exception(even_failure);
  if (!WIFEXITED(status)) {
    throw NumericalError(log::cat("mirror split: the odd class's process ended by signal ", WTERMSIG(status),
                                  " (out of memory?)"));
  }
  pairs[1] = odd.take();
  return pairs;
}

// Eigenvalues below λ of each class: the inertia of its pencil (eq. 2.6b), one factorisation per class;
// when concurrent, the odd class's in a child process at the same time as the even class's here (MUMPS
// keeps per-process state), asked for each λ and answering its count through a socket pair (a send to a
// child that died fails, where a pipe's write would raise SIGPIPE).
class ClassCounts {
 public:
  ClassCounts(const std::array<ClassPencil, 2>& classes, bool concurrent) {
    for (int c = 0; c < 2; ++c) {
      pencils_[c] = std::make_unique<ShiftedPencil>(classes[c].stiffness, classes[c].mass);
    }
    if (concurrent) start_odd_counter();
  }
  ~ClassCounts() {
    if (child_ <= 0) return;
    close(socket_);  // end of the questions: the child exits
    reap(child_);
    registered_child_.reset();
  }
  ClassCounts(const ClassCounts&) = delete;
  ClassCounts& operator=(const ClassCounts&) = delete;

  std::array<Index, 2> below(double lambda) {
    std::array<Index, 2> counts{};
    if (child_ > 0 && send(socket_, &lambda, sizeof lambda, MSG_NOSIGNAL) != sizeof lambda) {
      throw NumericalError("mirror split: the odd class's counting process is gone");
    }
    counts[0] = count(0, lambda);
    if (child_ > 0) {
      if (recv(socket_, &counts[1], sizeof counts[1], MSG_WAITALL) != sizeof counts[1] || counts[1] < 0) {
        throw NumericalError(log::cat("mirror split: the odd class's inertia count at ",
                                      eigenvalue_hz(lambda),
                                      " Hz failed (a singular pencil, or out of memory)"));
      }
    } else {
      counts[1] = count(1, lambda);
    }
    log::info("inertia: ", counts[0] + counts[1], " eigenvalues below ", eigenvalue_hz(lambda), " Hz (",
              counts[0], " even, ", counts[1], " odd)");
    return counts;
  }

 private:
  Index count(int c, double lambda) {
    pencils_[c]->factorize(lambda);
    return pencils_[c]->negative_pivots();
  }

  void start_odd_counter() {
    int ends[2];
    if (socketpair(AF_UNIX, SOCK_STREAM, 0, ends) != 0) {
      throw NumericalError("mirror split: no socket pair for the counts");
    }
    child_ = fork_odd_class();
    if (child_ == 0) {
      close(ends[0]);
      const blas::SerialKernels serial;
      for (double lambda; recv(ends[1], &lambda, sizeof lambda, MSG_WAITALL) == sizeof lambda;) {
        Index answer = -1;
        try {
          answer = count(1, lambda);
        } catch (const std::exception&) {
        }
        if (send(ends[1], &answer, sizeof answer, MSG_NOSIGNAL) != sizeof answer) break;
      }
      std::_Exit(0);
    }
    close(ends[1]);
    socket_ = ends[0];
    registered_child_ = std::make_unique<interrupt::ChildProcess>(child_);
    serial_ = std::make_unique<blas::SerialKernels>();
  }

  std::array<std::unique_ptr<ShiftedPencil>, 2> pencils_;
  pid_t child_ = -1;
  int socket_ = -1;
  std::unique_ptr<interrupt::ChildProcess> registered_child_;
  std::unique_ptr<blas::SerialKernels> serial_;  // each process on one core while both count
};

}  // namespace

// Secant steps on log N against log λ inside the bracket found so far, from λ₀ = λ_scale · target/n, the
// first step with N ∝ λ^(1/2), the count of a waveguide's branches (a rail's; a solid's grows as λ^(3/2)).
// Where a cluster makes N jump past the window, the bracket closes on it and its top is taken (more modes).
std::pair<double, std::vector<Index>> limit_for_count(const std::function<std::vector<Index>(double)>& counts,
                                                      Index target, double lambda_scale, Index dof_count) {
  const Index slack = target / 50 + 8;
  double lambda = lambda_scale * static_cast<double>(target) / static_cast<double>(dof_count);
  double low = 0.0, high = std::numeric_limits<double>::infinity();
  std::vector<Index> high_counts;
  std::optional<std::pair<double, double>> previous;  // (log λ, log N)
  for (int step = 0; step < 200; ++step) {
    const std::vector<Index> below = counts(lambda);
    const Index total = std::accumulate(below.begin(), below.end(), Index{0});
    if (total >= target && total <= target + slack) return {lambda, below};
    if (total < target) {
      low = lambda;
    } else {
      high = lambda, high_counts = below;
    }
    if (std::isfinite(high) && high - low <= 1e-12 * high) return {high, high_counts};
    double next = total == 0 ? 100.0 * lambda : 0.0;
    if (total > 0) {
      const double log_lambda = std::log(lambda), log_count = std::log(static_cast<double>(total));
      double power = 0.5;
      if (previous && previous->second != log_count) {
        power = std::clamp((log_count - previous->second) / (log_lambda - previous->first), 0.25, 4.0);
      }
      previous = {log_lambda, log_count};
      const double aim = static_cast<double>(target) + 0.5 * static_cast<double>(slack);
      next = lambda * std::pow(aim / static_cast<double>(total), 1.0 / power);
    }
    if (!(next > low && next < high)) next = std::isinf(high) ? 100.0 * low : std::sqrt(low * high);
    lambda = next;
  }
  throw NumericalError(log::cat("mirror split: no frequency limit below which the classes have ", target,
                                " to ", target + slack, " modes"));
}

void require_mirror_invariant(const Sparse& stiffness, const Sparse& mass, const MirrorMap& mirror) {
  validate(mirror, stiffness.rows(), "mirror split");
  for (const auto& [matrix, what] : {std::pair{&stiffness, "stiffness"}, std::pair{&mass, "mass"}}) {
    if (const double asymmetry = mirror_asymmetry(*matrix, mirror); !(asymmetry <= kMirrorInvariance)) {
      throw InputError(log::cat(
          "mirror split: the ", what,
          " matrix is not invariant under the mirror map (max |RAR - A| / max |A| = ", asymmetry, ")"));
    }
  }
}

// The classes are M-orthogonal (TᵀMT' = 0 for a mirror-invariant M): no further pass.
EigenPairs merge_class_modes(const std::array<EigenPairs, 2>& found, const Sparse& even_basis,
                             const Sparse& odd_basis, Index m) {
  const std::array<const Sparse*, 2> bases{&even_basis, &odd_basis};
  EigenPairs merged{Eigen::VectorXd(m), Eigen::MatrixXd(even_basis.rows(), m)};
  std::array<Index, 2> next{0, 0};
  for (Index k = 0; k < m; ++k) {
    auto omega_of = [&](int c) {
      return next[c] < found[c].omega.size() ? found[c].omega(next[c])
                                             : std::numeric_limits<double>::infinity();
    };
    const int c = omega_of(0) <= omega_of(1) ? 0 : 1;
    merged.omega(k) = omega_of(c);
    merged.shapes.col(k).noalias() = *bases[c] * found[c].shapes.col(next[c]++);
  }
  return merged;
}

MirrorSplitEigensolver::MirrorSplitEigensolver(const SymmetricEigensolver& per_class, MirrorMap mirror,
                                               bool concurrent)
    : per_class_(per_class), mirror_(std::move(mirror)), concurrent_(concurrent) {}

EigenPairs MirrorSplitEigensolver::lowest_modes(const Sparse& stiffness, const Sparse& mass,
                                                const ModeSelection& selection) const {
  const Index n = stiffness.rows();
  require_mirror_invariant(stiffness, mass, mirror_);
  validate(selection, n - 1, n);

  // 1. The class pencils TᵀKT, TᵀMT (eqs. 2.6i–2.6j).
  log::Stopwatch clock;
  std::array<ClassPencil, 2> classes;
  for (int c = 0; c < 2; ++c) {
    ClassPencil& p = classes[c];
    p.basis = class_basis(mirror_, kParities[c]);
    p.stiffness = class_matrix(stiffness, mirror_, kParities[c]);
    p.mass = class_matrix(mass, mirror_, kParities[c]);
  }
  log::info("mirror split: ", classes[0].basis.cols(), " even and ", classes[1].basis.cols(),
            " odd DOFs, their pencils in ", clock.lap(), " s");

  // 2. The frequency limit and each class's count below it.
  double lambda_limit = 0.0;
  std::array<Index, 2> counted{};
  {
    ClassCounts counts(classes, concurrent_);
    if (selection.count) {
      const auto [limit, below] = limit_for_count(
          [&](double lambda) {
            const std::array<Index, 2> both = counts.below(lambda);
            return std::vector<Index>(both.begin(), both.end());
          },
          *selection.count, one_norm(stiffness) / one_norm(mass), n);
      lambda_limit = limit, counted = {below[0], below[1]};
    } else {
      lambda_limit = std::pow(2.0 * std::numbers::pi * *selection.max_frequency_hz, 2);
      counted = counts.below(lambda_limit);
    }
  }
  if (counted[0] + counted[1] == 0) {
    throw InputError(log::cat("mode selection: no mode below ", eigenvalue_hz(lambda_limit), " Hz"));
  }

  // 3. Each class's modes below the limit, proven by the per-class solver, then checked against the count.
  // max_frequency_hz rounds λ_limit: the count the classes are held to is this one (checked below).
  std::array<ModeSelection, 2> below;
  for (int c = 0; c < 2; ++c) {
    below[c] = {.count = std::nullopt,
                .max_frequency_hz = eigenvalue_hz(lambda_limit),
                .count_below_max_frequency = counted[c]};
  }
  log::info("mirror split: ", counted[0], " even and ", counted[1], " odd modes below ",
            eigenvalue_hz(lambda_limit), " Hz (counted in ", clock.lap(), " s), the classes solved ",
            concurrent_ ? "in two processes" : "one after the other");
  const std::array<EigenPairs, 2> found =
      solve_classes(concurrent_, classes[1].basis.cols(), counted[1], [&](int c) {
        if (counted[c] == 0)
          return EigenPairs{Eigen::VectorXd(0), Eigen::MatrixXd(classes[c].basis.cols(), 0)};
        const log::Context context(name(kParities[c]));
        EigenPairs pairs = per_class_.lowest_modes(classes[c].stiffness, classes[c].mass, below[c]);
        if (pairs.omega.size() != counted[c]) {
          throw NumericalError(log::cat("mirror split: ", pairs.omega.size(), " ", name(kParities[c]),
                                        " modes found below ", eigenvalue_hz(lambda_limit),
                                        " Hz, the inertia count is ", counted[c]));
        }
        return pairs;
      });

  // 4. Merge in ascending ω, φ = T ψ.
  EigenPairs merged = merge_class_modes(found, classes[0].basis, classes[1].basis,
                                        selection.count.value_or(counted[0] + counted[1]));
  log::info("mirror split: the classes solved in ", clock.lap(), " s, merged");
  return merged;
}

}  // namespace railmodal::modal
