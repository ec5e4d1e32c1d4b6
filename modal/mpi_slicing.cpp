#include "modal/mpi_slicing.hpp"

#include <sys/resource.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "modal/eigensolver.hpp"
#include "modal/mirror_split_eigensolver.hpp"
#include "modal/shifted_pencil.hpp"

namespace railmodal::modal::mpi {

namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Index = Eigen::Index;

// A neighbour of a slice boundary nearer than this (relative) is in the same cluster: its vectors are then
// accurate only as a subspace computed in one run (a Ritz vector's angle error is ~ residual / gap), so the
// two slices are solved again as one (eq. 2.6n).
constexpr double kBoundaryGap = 1e-4;

struct SymmetryClass;

// The ranks of the job in groups of G consecutive ranks (eq. 2.6o), each group one worker of the plan: its
// leader (the group's rank 0) takes part in the plan on the communicator of the leaders and runs the
// Lanczos, and all the group's ranks factorise and solve its shifted pencils with the distributed MUMPS.
class WorkerGroup {
 public:
  WorkerGroup(MPI_Comm world, int ranks_per_slice) : size_(ranks_per_slice) {
    int rank = 0;
    MPI_Comm_rank(world, &rank);
    MPI_Comm_split(world, rank / size_, rank, &ranks_);
    commands_ = std::make_unique<CommandChannel>(ranks_);
    MPI_Comm_split(world, rank % size_ == 0 ? 0 : MPI_UNDEFINED, rank, &leaders_);
  }
  ~WorkerGroup() {
    commands_.reset();
    MPI_Comm_free(&ranks_);
    if (leaders_ != MPI_COMM_NULL) MPI_Comm_free(&leaders_);
  }
  WorkerGroup(const WorkerGroup&) = delete;
  WorkerGroup& operator=(const WorkerGroup&) = delete;

  bool leader() const { return leaders_ != MPI_COMM_NULL; }
  // The communicator of the plan (eqs. 2.6k–2.6n): the leaders.
  MPI_Comm leaders() const { return leaders_; }
  int size() const { return size_; }

  // On the leader: the pencil K − σM of a class over the group's ranks, the others told to build theirs. A
  // leader has one pencil per class (both classes are counted in turn), and so has each of its followers.
  std::unique_ptr<ShiftedPencil> pencil(int symmetry_class, const Sparse& stiffness,
                                        const Sparse& mass) const {
    if (size_ == 1) return std::make_unique<ShiftedPencil>(stiffness, mass);  // MUMPS on MPI_COMM_SELF
    commands_->broadcast({.kind = Command::Kind::open, .target = symmetry_class});
    return std::make_unique<ShiftedPencil>(stiffness, mass,
                                           commands_->mumps_group(ranks_, 0, symmetry_class));
  }
  // On the leader, its pencils released: the other ranks leave follow().
  void stop() const {
    if (size_ > 1) commands_->broadcast({});
  }
  // On the other ranks: the leader's commands carried out on their parts of the class pencils (the same K and
  // M as the leader's), until it stops.
  void follow(const std::vector<SymmetryClass>& classes) const;

 private:
  int size_ = 1;
  MPI_Comm ranks_ = MPI_COMM_NULL, leaders_ = MPI_COMM_NULL;
  std::unique_ptr<CommandChannel> commands_;
};

// One symmetry class (eq. 2.6i), or the whole model: its pencil, its inertia counts known on every rank,
// and this worker's factorisation, made at its first use.
struct SymmetryClass {
  std::string name;
  Sparse basis;  // T_c; empty for the whole model
  Sparse stiffness, mass;
  double lambda_scale = 0.0;       // ‖K‖₁/‖M‖₁ of the class pencil
  std::map<double, Index> counts;  // λ → ν(λ) (eq. 2.6b)
  int index = 0;
  const WorkerGroup* group = nullptr;
  std::unique_ptr<ShiftedPencil> pencil;

  ShiftedPencil& shifted() {
    if (!pencil) pencil = group->pencil(index, stiffness, mass);
    return *pencil;
  }
};

void WorkerGroup::follow(const std::vector<SymmetryClass>& classes) const {
  int rank = 0;
  MPI_Comm_rank(ranks_, &rank);
  std::vector<std::unique_ptr<ShiftedPencil>> pencils(classes.size());
  for (Command command;;) {
    commands_->broadcast(command);
    const int c = command.target;
    if (command.kind == Command::Kind::stop) return;
    if (command.kind == Command::Kind::open) {
      pencils[c] = std::make_unique<ShiftedPencil>(classes[c].stiffness, classes[c].mass,
                                                   commands_->mumps_group(ranks_, rank, c));
      continue;
    }
    switch (command.call) {
      case MumpsGroup::Call::factorize:
        pencils[c]->factorize(command.sigma);
        break;
      case MumpsGroup::Call::solve:
      case MumpsGroup::Call::solve_transposed:  // K − σM is symmetric: the same solve
        pencils[c]->solve(nullptr, command.columns);
        break;
      case MumpsGroup::Call::release:
        pencils[c].reset();
        break;
    }
  }
}

// On a leader: the group's other ranks follow until the leader's pencils are released, also when it fails.
class Followers {
 public:
  Followers(const WorkerGroup& group, std::vector<SymmetryClass>& classes)
      : group_(group), classes_(classes) {}
  ~Followers() {
    for (SymmetryClass& c : classes_) c.pencil.reset();
    group_.stop();
  }
  Followers(const Followers&) = delete;
  Followers& operator=(const Followers&) = delete;

 private:
  const WorkerGroup& group_;
  std::vector<SymmetryClass>& classes_;
};

// A slice (lower, upper] of a class with the inertia counts at both ends (eq. 2.6d).
struct Slice {
  double lower = 0.0, upper = 0.0;
  Index count_lower = 0, count_upper = 0;
  Index count() const { return count_upper - count_lower; }
};

// User and system time of this process: against the wall time, what a loaded machine took from it.
double processor_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

struct CountTask {
  int symmetry_class = 0;
  double lambda = 0.0;
  int owner = 0;
};

// The inertia count of every task by its owner rank, then known on every rank (eq. 2.6b).
std::vector<Index> count_in_parallel(std::vector<SymmetryClass>& classes, const std::vector<CountTask>& tasks,
                                     MPI_Comm communicator, int rank) {
  std::vector<std::int64_t> counts(tasks.size(), 0);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (tasks[t].owner != rank) continue;
    ShiftedPencil& pencil = classes[tasks[t].symmetry_class].shifted();
    pencil.factorize(tasks[t].lambda);
    counts[t] = pencil.negative_pivots();
  }
  wait_for_all(communicator);
  MPI_Allreduce(MPI_IN_PLACE, counts.data(), static_cast<int>(counts.size()), MPI_INT64_T, MPI_SUM,
                communicator);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    classes[tasks[t].symmetry_class].counts[tasks[t].lambda] = counts[t];
  }
  return {counts.begin(), counts.end()};
}

// The class each rank prefers (eq. 2.6m): ranks 0 … C−1 the classes in turn (they counted them), every
// further rank the class with the most modes per rank so far.
std::vector<int> plan_ranks(const std::vector<Index>& modes, int size) {
  const int classes = static_cast<int>(modes.size());
  std::vector<int> plan(size), ranks(classes, 0);
  for (int r = 0; r < size; ++r) {
    int c = r % classes;
    if (r >= classes) {
      for (int other = 0; other < classes; ++other) {
        if (modes[other] * ranks[c] > modes[c] * ranks[other]) c = other;
      }
    }
    plan[r] = c;
    ++ranks[c];
  }
  return plan;
}

// The ranks that count at the boundaries of class c: those preferring it, or the one that counted its limit.
std::vector<int> counters_of(int c, const std::vector<int>& plan) {
  std::vector<int> ranks;
  for (int r = 0; r < static_cast<int>(plan.size()); ++r) {
    if (plan[r] == c) ranks.push_back(r);
  }
  if (ranks.empty()) ranks.push_back(c % static_cast<int>(plan.size()));
  return ranks;
}

// λ with ν(λ) ≈ target inside (lower, upper] from the counts known (eq. 2.6k): log ν linear in log λ between
// the known counts around it, ν ∝ λ^(1/2) below the lowest positive one (a waveguide's branches).
double boundary_guess(const std::map<double, Index>& counts, double target, const Slice& slice) {
  std::pair<double, double> below{slice.lower, static_cast<double>(slice.count_lower)},
      above{slice.upper, static_cast<double>(slice.count_upper)};
  for (const auto& [lambda, count] : counts) {
    if (!(lambda > slice.lower && lambda < slice.upper)) continue;
    if (count < target) below = {lambda, static_cast<double>(count)};
    if (count > target && lambda < above.first) above = {lambda, static_cast<double>(count)};
  }
  double guess = 0.0;
  if (below.second > 0.0 && below.first > 0.0) {
    const double power = std::log(above.second / below.second) / std::log(above.first / below.first);
    guess = below.first * std::pow(target / below.second, 1.0 / power);
  } else {
    guess = above.first * std::pow(target / above.second, 2.0);
  }
  // Inside the bracket whatever the round-off of the interpolation.
  if (!(guess > below.first && guess < above.first)) guess = 0.5 * (below.first + above.first);
  return guess;
}

// The slices of every class (eqs. 2.6k–2.6l): in (σ₀, λ*] boundaries b_k aimed at the counts
// t_k = k n_c / K_c, K_c = max(1, round(n_c / nev)), each guessed from the counts known (so a miss is a
// secant step of the next guess) and counted by the class's ranks at the same time, until |ν(b_k) − t_k| ≤
// nev/4 (at most five rounds); then the counted λ nearest each target in count, and a slice below nev/2
// merged with its smaller neighbour when the two hold at most 3/2 nev.
std::vector<std::vector<Slice>> place_slices(std::vector<SymmetryClass>& classes, double lambda_limit,
                                             const std::vector<Index>& counted, const std::vector<int>& plan,
                                             Index nev, MPI_Comm communicator, int rank) {
  const int class_count = static_cast<int>(classes.size());
  const double tolerance = 0.25 * static_cast<double>(nev);
  std::vector<std::vector<double>> targets(class_count);
  std::vector<Slice> whole(class_count);
  std::vector<CountTask> tasks;
  std::vector<std::size_t> next_counter(class_count, 0);
  auto owner = [&](int c) {
    const std::vector<int> ranks = counters_of(c, plan);
    return ranks[next_counter[c]++ % ranks.size()];
  };
  for (int c = 0; c < class_count; ++c) {
    // σ₀ < 0 below every eigenvalue (eq. 2.6e), counted with the first boundaries.
    whole[c] = {-1e-8 * classes[c].lambda_scale, lambda_limit, 0, counted[c]};
    tasks.push_back({c, whole[c].lower, owner(c)});
    const Index parts =
        std::max<Index>(1, std::lround(static_cast<double>(counted[c]) / static_cast<double>(nev)));
    for (Index k = 1; k < parts; ++k) {
      targets[c].push_back(static_cast<double>(k * counted[c]) / static_cast<double>(parts));
    }
  }
  // The counted λ in (σ₀, λ*) whose count is nearest the target.
  auto nearest_counted = [&](int c, double target) {
    std::optional<std::pair<double, Index>> best;
    for (const auto& [lambda, count] : classes[c].counts) {
      if (!(lambda > whole[c].lower && lambda < whole[c].upper)) continue;
      if (!best || std::abs(static_cast<double>(count) - target) <
                       std::abs(static_cast<double>(best->second) - target)) {
        best = {lambda, count};
      }
    }
    return best;
  };
  for (int round = 0; round < 6; ++round) {
    for (int c = 0; c < class_count; ++c) {
      for (const double target : targets[c]) {
        const auto best = nearest_counted(c, target);
        if (round > 0 && best && std::abs(static_cast<double>(best->second) - target) <= tolerance) continue;
        tasks.push_back({c, boundary_guess(classes[c].counts, target, whole[c]), owner(c)});
      }
    }
    if (tasks.empty()) break;
    const std::vector<Index> found = count_in_parallel(classes, tasks, communicator, rank);
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const int c = tasks[t].symmetry_class;
      if (tasks[t].lambda == whole[c].lower && found[t] != 0) {
        throw NumericalError(log::cat("slicing eigensolver: ", found[t], " eigenvalues below ",
                                      whole[c].lower,
                                      " (the stiffness matrix is not positive semi-definite)"));
      }
    }
    tasks.clear();
  }
  std::vector<std::vector<Slice>> slices(class_count);
  for (int c = 0; c < class_count; ++c) {
    std::map<double, Index> boundaries{{whole[c].lower, 0}, {whole[c].upper, counted[c]}};
    for (const double target : targets[c]) {
      if (const auto best = nearest_counted(c, target)) boundaries.insert(*best);
    }
    std::vector<Slice>& list = slices[c];
    for (auto b = boundaries.begin(); std::next(b) != boundaries.end(); ++b) {
      const Slice slice{b->first, std::next(b)->first, b->second, std::next(b)->second};
      if (slice.count() > 0 || list.empty()) {
        list.push_back(slice);
      } else {
        list.back().upper = slice.upper;  // no mode in it: part of the slice below
      }
    }
    const double smallest = 0.5 * static_cast<double>(nev), largest = 1.5 * static_cast<double>(nev);
    for (std::size_t k = 0; k < list.size() && list.size() > 1;) {
      const bool thin = static_cast<double>(list[k].count()) < smallest;
      const std::size_t neighbour = k == 0 ? 1
                                    : k + 1 == list.size() || list[k - 1].count() <= list[k + 1].count()
                                        ? k - 1
                                        : k + 1;
      const std::size_t first = std::min(k, neighbour);
      if (!thin || static_cast<double>(list[k].count() + list[neighbour].count()) > largest) {
        ++k;
        continue;
      }
      list[first].upper = list[first + 1].upper, list[first].count_upper = list[first + 1].count_upper;
      list.erase(list.begin() + static_cast<std::ptrdiff_t>(first) + 1);
      k = first;
    }
    Index largest_slice = 0;
    for (const Slice& slice : list) largest_slice = std::max(largest_slice, slice.count());
    if (rank == 0) {
      log::info("mpi: ", classes[c].name, " class, ", counted[c], " modes in ", list.size(),
                " slices (at most ", largest_slice, " modes)");
    }
  }
  return slices;
}

// The next slice of each class: a counter per class in a window on rank 0, taken by MPI_Fetch_and_op, so
// that a rank whose own class is handed out takes the other class's slices as soon as it is free.
class SliceCounters {
 public:
  SliceCounters(int classes, MPI_Comm communicator) {
    int rank = 0;
    MPI_Comm_rank(communicator, &rank);
    const MPI_Aint bytes = rank == 0 ? static_cast<MPI_Aint>(classes * sizeof(std::int64_t)) : 0;
    MPI_Win_allocate(bytes, sizeof(std::int64_t), MPI_INFO_NULL, communicator, &counters_, &window_);
    if (rank == 0) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window_);
      std::fill_n(counters_, classes, 0);
      MPI_Win_unlock(0, window_);
    }
    MPI_Barrier(communicator);
  }
  ~SliceCounters() { MPI_Win_free(&window_); }
  SliceCounters(const SliceCounters&) = delete;
  SliceCounters& operator=(const SliceCounters&) = delete;

  // The index of the next slice of class c to solve (past the end: all handed out).
  Index take(int c) {
    const std::int64_t one = 1;
    std::int64_t taken = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, window_);
    MPI_Fetch_and_op(&one, &taken, MPI_INT64_T, 0, c, MPI_SUM, window_);
    MPI_Win_unlock(0, window_);
    return taken;
  }

 private:
  std::int64_t* counters_ = nullptr;
  MPI_Win window_ = MPI_WIN_NULL;
};

struct SolvedSlice {
  int symmetry_class = 0;
  Index index = 0;
  Pairs modes;
};

// Every rank's slices on rank 0, by class and index.
std::vector<std::vector<Pairs>> gather_slices(std::vector<SolvedSlice>& solved,
                                              const std::vector<std::vector<Slice>>& slices,
                                              MPI_Comm communicator, int rank, int size) {
  std::int64_t local = static_cast<std::int64_t>(solved.size());
  std::vector<std::int64_t> per_rank(size);
  MPI_Gather(&local, 1, MPI_INT64_T, per_rank.data(), 1, MPI_INT64_T, 0, communicator);
  if (rank != 0) {
    for (SolvedSlice& s : solved) {
      const std::int64_t header[4] = {s.symmetry_class, s.index, s.modes.vectors.rows(),
                                      s.modes.lambda.size()};
      MPI_Send(header, 4, MPI_INT64_T, 0, 0, communicator);
      send_doubles(s.modes.lambda.data(), s.modes.lambda.size(), 0, communicator);
      send_doubles(s.modes.vectors.data(), s.modes.vectors.size(), 0, communicator);
      s.modes = Pairs{};
    }
    return {};
  }
  std::vector<std::vector<Pairs>> all(slices.size());
  for (std::size_t c = 0; c < slices.size(); ++c) all[c].resize(slices[c].size());
  for (SolvedSlice& s : solved) all[s.symmetry_class][s.index] = std::move(s.modes);
  for (int source = 1; source < size; ++source) {
    for (std::int64_t i = 0; i < per_rank[source]; ++i) {
      std::int64_t header[4];
      MPI_Recv(header, 4, MPI_INT64_T, source, 0, communicator, MPI_STATUS_IGNORE);
      Pairs& modes = all[header[0]][header[1]];
      modes = {Eigen::VectorXd(header[3]), Eigen::MatrixXd(header[2], header[3])};
      receive_doubles(modes.lambda.data(), modes.lambda.size(), source, communicator);
      receive_doubles(modes.vectors.data(), modes.vectors.size(), source, communicator);
    }
  }
  return all;
}

// A class's modes on rank 0, ascending and M-orthonormal (eq. 2.6f); two slices whose neighbours across
// their boundary are one cluster solved again as one (eq. 2.6n).
EigenPairs class_modes(SymmetryClass& symmetry_class, std::vector<Slice> slices, std::vector<Pairs> parts,
                       const SlicingOptions& options) {
  for (std::size_t k = 1; k < parts.size();) {
    const Eigen::VectorXd &below = parts[k - 1].lambda, &above = parts[k].lambda;
    if (below.size() == 0 || above.size() == 0 ||
        !(above(0) - below(below.size() - 1) <= kBoundaryGap * std::abs(above(0)))) {
      ++k;
      continue;
    }
    log::info("mpi: ", symmetry_class.name, " class, modes at ", eigenvalue_hz(below(below.size() - 1)),
              " and ", eigenvalue_hz(above(0)),
              " Hz on either side of a slice boundary: the two slices solved again as one");
    Slice& joined = slices[k - 1];
    joined.upper = slices[k].upper, joined.count_upper = slices[k].count_upper;
    parts[k - 1] =
        slice_modes(symmetry_class.shifted(), symmetry_class.mass, joined.lower, joined.count_lower,
                    joined.upper, joined.count_upper, symmetry_class.lambda_scale, options);
    parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(k));
    slices.erase(slices.begin() + static_cast<std::ptrdiff_t>(k));
  }
  Index total = 0;
  for (const Pairs& part : parts) total += part.lambda.size();
  Pairs all{Eigen::VectorXd(total), Eigen::MatrixXd(symmetry_class.mass.rows(), total)};
  Index offset = 0;
  for (Pairs& part : parts) {
    all.lambda.segment(offset, part.lambda.size()) = part.lambda;
    all.vectors.middleCols(offset, part.lambda.size()) = part.vectors;
    offset += part.lambda.size();
    part = Pairs{};  // one copy of the modes at a time
  }
  m_orthonormalise_ascending(symmetry_class.mass, all.vectors);
  return {all.lambda.cwiseMax(0.0).cwiseSqrt(), std::move(all.vectors)};
}

}  // namespace

void require_groups(int ranks_per_slice, const Session& session) {
  if (!(ranks_per_slice >= 1) || session.size() % ranks_per_slice != 0) {
    throw InputError(log::cat("--ranks-per-slice ", ranks_per_slice, ": the job's ", session.size(),
                              " ranks (mpirun -np) are not a multiple of it"));
  }
}

MpiSlicingEigensolver::MpiSlicingEigensolver(SlicingOptions options, std::optional<MirrorMap> mirror,
                                             const Session& session, int ranks_per_slice)
    : options_(options), mirror_(std::move(mirror)), session_(session), ranks_per_slice_(ranks_per_slice) {
  if (options_.modes_per_slice < 1) throw InputError("slicing eigensolver: modes per slice must be positive");
  if (options_.block_size < 1) throw InputError("slicing eigensolver: the block size must be positive");
  require_groups(ranks_per_slice_, session_);
}

EigenPairs MpiSlicingEigensolver::lowest_modes(const Sparse& stiffness, const Sparse& mass,
                                               const ModeSelection& selection) const {
  const Index n = stiffness.rows();
  require_sliceable(stiffness, mass, selection);
  if (mirror_) require_mirror_invariant(stiffness, mass, *mirror_);
  log::Stopwatch clock;
  const WorkerGroup group(MPI_COMM_WORLD, ranks_per_slice_);

  // 1. The class pencils (eqs. 2.6i–2.6j), or the whole model, on every rank (a group's ranks factorise
  //    them together, eq. 2.6o).
  std::vector<SymmetryClass> classes;
  auto add_class = [&](std::string class_name, Sparse basis, Sparse class_stiffness, Sparse class_mass) {
    const double lambda_scale = one_norm(class_stiffness) / one_norm(class_mass);
    const int index = static_cast<int>(classes.size());
    classes.push_back({std::move(class_name),
                       std::move(basis),
                       std::move(class_stiffness),
                       std::move(class_mass),
                       lambda_scale,
                       {},
                       index,
                       &group,
                       nullptr});
  };
  if (mirror_) {
    for (const Parity parity : {Parity::even, Parity::odd}) {
      add_class(name(parity), class_basis(*mirror_, parity), class_matrix(stiffness, *mirror_, parity),
                class_matrix(mass, *mirror_, parity));
    }
  } else {
    add_class("whole", Sparse(), stiffness, mass);
  }
  if (!group.leader()) {
    group.follow(classes);
    return {Eigen::VectorXd(0), Eigen::MatrixXd(n, 0)};
  }
  const Followers followers(group, classes);
  const MPI_Comm communicator = group.leaders();
  int rank = 0, size = 1;
  MPI_Comm_rank(communicator, &rank);
  MPI_Comm_size(communicator, &size);
  if (rank == 0 && group.size() > 1) {
    log::info("mpi: ", size * group.size(), " ranks in ", size, " groups of ", group.size(),
              ", each slice's pencil factorised by its group (distributed MUMPS)");
  }
  const int class_count = static_cast<int>(classes.size());

  // 2. The frequency limit λ* and each class's count below it, class c counted on rank c mod N.
  auto counts_below = [&](double lambda) {
    std::vector<CountTask> tasks;
    for (int c = 0; c < class_count; ++c) tasks.push_back({c, lambda, c % size});
    const std::vector<Index> below = count_in_parallel(classes, tasks, communicator, rank);
    if (rank == 0) {
      std::string by_class;
      for (int c = 0; c < class_count; ++c) {
        by_class +=
            log::cat(c == 0 ? " (" : ", ", below[c], " ", classes[c].name, c + 1 == class_count ? ")" : "");
      }
      log::info("inertia: ", std::accumulate(below.begin(), below.end(), Index{0}), " eigenvalues below ",
                eigenvalue_hz(lambda), " Hz", by_class);
    }
    return below;
  };
  double lambda_limit = 0.0;
  std::vector<Index> counted;
  if (selection.count) {
    std::tie(lambda_limit, counted) =
        limit_for_count(counts_below, *selection.count, one_norm(stiffness) / one_norm(mass), n);
  } else {
    lambda_limit = std::pow(2.0 * std::numbers::pi * *selection.max_frequency_hz, 2);
    counted = counts_below(lambda_limit);
  }
  const Index total = std::accumulate(counted.begin(), counted.end(), Index{0});
  if (total == 0)
    throw InputError(log::cat("mode selection: no mode below ", eigenvalue_hz(lambda_limit), " Hz"));
  const double counting_seconds = clock.lap();
  if (rank == 0) {
    log::info("mpi: ", total, " modes below ", eigenvalue_hz(lambda_limit), " Hz on ", size,
              " ranks (counted in ", counting_seconds, " s)");
  }

  // 3. The rank plan and the slices, their boundaries counted before any mode is solved (eqs. 2.6k–2.6m).
  const std::vector<int> plan = plan_ranks(counted, size);
  const std::vector<std::vector<Slice>> slices =
      place_slices(classes, lambda_limit, counted, plan, options_.modes_per_slice, communicator, rank);
  const double placing_seconds = clock.lap();
  if (rank == 0) log::info("mpi: slice boundaries placed in ", placing_seconds, " s");

  // 4. The slices: this rank's class first, then the others' that are left (eq. 2.6m); each class's from the
  //    top down, the longest first (solves per mode grow up the spectrum: quick rail 4.0 in the lowest
  //    slices, 7.7-11 in the highest), so that the last slices handed out are the short ones.
  std::vector<SolvedSlice> solved;
  double busy = 0.0;
  {
    SliceCounters counters(class_count, communicator);
    for (int step = 0; step < class_count; ++step) {
      const int c = (plan[rank] + step) % class_count;
      const Index slice_count = static_cast<Index>(slices[c].size());
      for (Index taken; (taken = counters.take(c)) < slice_count;) {
        const Index k = slice_count - 1 - taken;
        for (int other = 0; other < class_count; ++other) {
          if (other != c) classes[other].pencil.reset();  // its slices are all handed out
        }
        log::Stopwatch slice_clock;
        const Slice& slice = slices[c][k];
        ShiftedPencil& pencil = classes[c].shifted();
        const long long solves = pencil.solves();
        solved.push_back({c, k,
                          slice_modes(pencil, classes[c].mass, slice.lower, slice.count_lower, slice.upper,
                                      slice.count_upper, classes[c].lambda_scale, options_)});
        const double seconds = slice_clock.lap();
        busy += seconds;
        log::info("mpi: rank ", rank, ", ", classes[c].name, " slice ", k + 1, " of ", slices[c].size(), " [",
                  eigenvalue_hz(slice.lower), ", ", eigenvalue_hz(slice.upper), "] Hz: ", slice.count(),
                  " modes, ", pencil.solves() - solves, " solves, ", seconds, " s; factorisation ",
                  pencil.factorization_megabytes_per_rank(), " MB per rank at most, ",
                  pencil.factorization_megabytes_total(), " MB on the ", group.size(), " ranks of its group");
      }
    }
    wait_for_all(communicator);  // before the window's collective MPI_Win_free
  }
  log::info("mpi: rank ", rank, " solved ", solved.size(), " slices in ", busy, " s, done at ", clock.lap(),
            " s (", processor_seconds(), " s of processor time since the start)");

  // 5. The modes on rank 0, ascending within each class (eq. 2.6f), then merged (eq. 2.6i).
  std::vector<std::vector<Pairs>> parts = gather_slices(solved, slices, communicator, rank, size);
  if (rank != 0) return {Eigen::VectorXd(0), Eigen::MatrixXd(n, 0)};
  session_.use_node_cores();  // the other ranks are done
  std::vector<EigenPairs> found;
  for (int c = 0; c < class_count; ++c) {
    found.push_back(class_modes(classes[c], slices[c], std::move(parts[c]), options_));
    if (found.back().omega.size() != counted[c]) {
      throw NumericalError(log::cat("mpi: ", found.back().omega.size(), " ", classes[c].name,
                                    " modes found below ", eigenvalue_hz(lambda_limit),
                                    " Hz, the inertia count is ", counted[c]));
    }
  }
  const Index m = selection.count.value_or(total);
  EigenPairs modes;
  if (class_count == 2) {
    modes =
        merge_class_modes({std::move(found[0]), std::move(found[1])}, classes[0].basis, classes[1].basis, m);
  } else {
    modes = {found[0].omega.head(m), found[0].shapes.leftCols(m)};
  }
  log::info("mpi: modes gathered and merged in ", clock.lap(), " s");
  return modes;
}

}  // namespace railmodal::modal::mpi
