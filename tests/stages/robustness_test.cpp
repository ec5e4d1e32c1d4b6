// The stage tools on the probes of the hardening issue (12, items 2, 6, 7, 9), run as a user runs them:
// each probe is answered by a one-line error naming the file or option and the problem, a non-zero exit
// status, and no artifact (nor temporary file) left behind.
//  - a static correction of other modes or another model (railmodal-solve, railmodal-contact-force);
//  - railmodal-static above the model's critical speed;
//  - durations and steps whose step count or memory no machine has;
//  - SIGINT/SIGTERM, stale temporaries of dead processes, the mirror split's child when its parent dies.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/common/scratch_dir.hpp"
#include "tests/stages/tool_runner.hpp"

namespace railmodal::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Polls `done` every 10 ms until it holds or `seconds` have passed; whether it held.
bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// `argv` started directly (no shell: its pid is the tool's), stderr into `log_file`, environment
// `environment` added to this one's.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log_file,
            const std::vector<std::string>& environment = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int log = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) dup2(log, STDERR_FILENO);
    for (const std::string& entry : environment) putenv(const_cast<char*>(entry.c_str()));
    std::vector<char*> args;
    for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

int wait_for_exit(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// /proc/<pid>/stat: (parent pid, state), or nullopt once the process is gone — also when it goes while its
// file is read (the read then fails with ESRCH, which libstdc++ throws from the stream buffer).
std::optional<std::pair<pid_t, char>> process_status(pid_t pid) {
  std::string text;
  try {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    text.assign(std::istreambuf_iterator<char>(stat), std::istreambuf_iterator<char>());
  } catch (const std::ios_base::failure&) {
    return std::nullopt;
  }
  const std::size_t name_end = text.rfind(')');
  if (name_end == std::string::npos) return std::nullopt;
  std::istringstream fields(text.substr(name_end + 2));
  char state = 0;
  pid_t parent = 0;
  fields >> state >> parent;
  return std::make_pair(parent, state);
}

// Gone: no such process, or a zombie nobody has reaped yet (it runs no more).
bool process_gone(pid_t pid) {
  const auto status = process_status(pid);
  return !status || status->second == 'Z' || status->second == 'X';
}

std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = std::stoi(name);
    const auto status = process_status(pid);
    if (status && status->first == parent) children.push_back(pid);
  }
  return children;
}

// A pid no process has: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  wait_for_exit(pid);
  return pid;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class RobustnessTest : public ScratchDirTest {
 protected:
  ToolRun run(const std::string& command) { return run_command(command + " --quiet", file("stderr.txt")); }
  std::string path(const std::string& name) const { return file(name).string(); }

  // The short cyclic beam of the solve tool's tests, bed stiffness `bed` (N/m²): `name`.fe.h5 and its 40
  // modes `name`.modes.h5.
  void beam(const std::string& name, const std::string& bed = "43.7e6") {
    if (!fs::exists(file("b.mesh.h5"))) {
      ASSERT_EQ(
          run(tool("railmodal-mesh-beam") + " --length 10 --elements 20 -o " + path("b.mesh.h5")).status, 0);
    }
    const ToolRun fe =
        run(tool("railmodal-assemble") + " --mesh " + path("b.mesh.h5") +
            " --young 210e9 --second-moment 3.0383e-5 --mass-per-length 60.21 --bed-stiffness " + bed +
            " --bed-damping 12.6e3 -o " + path(name + ".fe.h5"));
    ASSERT_EQ(fe.status, 0) << fe.errors;
    const ToolRun modes = run(tool("railmodal-eigs") + " --fe " + path(name + ".fe.h5") + " --modes 40 -o " +
                              path(name + ".modes.h5"));
    ASSERT_EQ(modes.status, 0) << modes.errors;
  }
  // railmodal-static of `name`'s FE and modes: 10 modes at `speed`, into `out`.
  ToolRun static_correction(const std::string& name, const std::string& speed, const std::string& out,
                            const std::string& extra = "") {
    return run(tool("railmodal-static") + " --fe " + path(name + ".fe.h5") + " --modes-file " +
               path(name + ".modes.h5") + " --modes 10 --speed " + speed + " " + extra + " -o " + path(out));
  }
  void scenario(const std::string& name, const std::string& end, const std::string& step) {
    write_text(file(name), "speed = 50\n[load]\ntype = \"constant\"\nforce = [-1e4]\n[time]\nend = " + end +
                               "\nstep = " + step + "\n");
  }
  std::string solve(const std::string& scenario_name, const std::string& model, const std::string& out) {
    return tool("railmodal-solve") + " --scenario " + path(scenario_name) + " " + model + " -o " + path(out);
  }
  // The error line: exactly one line, with the tool's error prefix.
  // A refused run: its exit status, and one error line of its own.
  static void expect_refused(const ToolRun& result, const std::string& tool_name, int status = 2) {
    EXPECT_EQ(result.status, status) << result.errors;
    EXPECT_EQ(std::count(result.errors.begin(), result.errors.end(), '\n'), 1) << result.errors;
    EXPECT_TRUE(contains(result.errors, "railmodal-" + tool_name + ": error: ")) << result.errors;
  }
  // Nothing in the scratch directory starting with ".<name>.tmp-".
  bool no_temporary_of(const std::string& name) const {
    for (const std::string& entry : entries())
      if (entry.rfind("." + name + ".tmp-", 0) == 0) return false;
    return true;
  }
};

// --- Item 2: the static correction's chain of inputs ---------------------------------------------------

TEST_F(RobustnessTest, SolveRefusesAStaticCorrectionOfOtherModes) {
  beam("b");
  ASSERT_EQ(static_correction("b", "50", "b.static.h5").status, 0);
  // Other modes of the same FE model: 30 instead of 40 stored.
  ASSERT_EQ(
      run(tool("railmodal-eigs") + " --fe " + path("b.fe.h5") + " --modes 30 -o " + path("other.modes.h5"))
          .status,
      0);
  scenario("s.toml", "0.001", "1e-5");
  const ToolRun result = run(solve(
      "s.toml", "--modes-file " + path("other.modes.h5") + " --modes 10 --static " + path("b.static.h5"),
      "r.h5"));
  expect_refused(result, "solve");
  // "b.static.h5 was computed from modes with SHA-256 ab12… (…/b.modes.h5), not from …/other.modes.h5
  // (cd34…)"
  EXPECT_TRUE(contains(result.errors, path("b.static.h5") + " was computed from modes with SHA-256 "))
      << result.errors;
  EXPECT_TRUE(contains(result.errors, "(" + path("b.modes.h5") + "), not from " + path("other.modes.h5")))
      << result.errors;
  EXPECT_FALSE(contains(result.errors, "another FE model")) << result.errors;
  EXPECT_FALSE(fs::exists(file("r.h5")));
}

TEST_F(RobustnessTest, ContactForceRefusesAStaticCorrectionOfAnotherModel) {
  beam("b");
  beam("stiff", "87.4e6");  // another model: twice the bed stiffness
  ASSERT_EQ(static_correction("b", "50", "b.static.h5").status, 0);
  ASSERT_EQ(run(tool("railmodal-roughness") + " --length 10 --speed 50 --time-step 1e-5 -o " +
                path("r.roughness.h5"))
                .status,
            0);
  const ToolRun result =
      run(tool("railmodal-contact-force") + " --modes-file " + path("stiff.modes.h5") +
          " --modes 10 --static " + path("b.static.h5") + " --roughness " + path("r.roughness.h5") +
          " --speed 50 --time-step 1e-5 --duration 0.001 -o " + path("c.h5"));
  expect_refused(result, "contact-force");
  EXPECT_TRUE(contains(result.errors, "not from " + path("stiff.modes.h5"))) << result.errors;
  // Both FE inputs named: the correction's and the modes'.
  EXPECT_TRUE(contains(result.errors, "another FE model")) << result.errors;
  EXPECT_TRUE(contains(result.errors, path("b.fe.h5"))) << result.errors;
  EXPECT_TRUE(contains(result.errors, path("stiff.fe.h5"))) << result.errors;
  EXPECT_FALSE(fs::exists(file("c.h5")));
}

// By content: a copied (or renamed) modes file is the same modes.
TEST_F(RobustnessTest, AcceptsTheStaticCorrectionWithACopyOfItsModes) {
  beam("b");
  ASSERT_EQ(static_correction("b", "50", "b.static.h5").status, 0);
  fs::copy_file(file("b.modes.h5"), file("copy.modes.h5"));
  scenario("s.toml", "0.001", "1e-5");
  const ToolRun result = run(
      solve("s.toml", "--modes-file " + path("copy.modes.h5") + " --modes 10 --static " + path("b.static.h5"),
            "r.h5"));
  EXPECT_EQ(result.status, 0) << result.errors;
}

// --- Item 6: the critical speed -------------------------------------------------------------------------

// The lowest critical speed of the cyclic 10 m beam: the closed form of the infinite beam is 744.8 m/s;
// the cyclic beam has only the wavenumbers 2πn/L, the lowest critical speed at n = 3, 762 m/s (continuum).
TEST_F(RobustnessTest, StaticRefusesASpeedAboveTheCriticalSpeed) {
  beam("b");
  const ToolRun result = static_correction("b", "1000", "b.static.h5");
  expect_refused(result, "static");
  EXPECT_TRUE(contains(result.errors, "--speed 1000 m/s is above the lowest critical speed"))
      << result.errors;
  EXPECT_TRUE(contains(result.errors, "--allow-supercritical")) << result.errors;
  double low = 0, high = 0;
  const std::size_t between = result.errors.find(", between ");
  ASSERT_NE(between, std::string::npos) << result.errors;
  ASSERT_EQ(std::sscanf(result.errors.c_str() + between, ", between %lf and %lf m/s", &low, &high), 2);
  EXPECT_GT(low, 744.0);
  EXPECT_LT(high, 800.0);
  EXPECT_LE(high - low, 0.01 * high);
  EXPECT_TRUE(no_temporary_of("b.static.h5"));
  EXPECT_FALSE(fs::exists(file("b.static.h5")));

  // Asked for: computed, with the warning.
  const ToolRun allowed = static_correction("b", "1000", "b.static.h5", "--allow-supercritical");
  EXPECT_EQ(allowed.status, 0) << allowed.errors;
  EXPECT_TRUE(contains(allowed.errors, "warning: --speed 1000 m/s is above the lowest critical speed"))
      << allowed.errors;
  // Below it: no word.
  const ToolRun below = static_correction("b", "700", "slow.static.h5");
  EXPECT_EQ(below.status, 0) << below.errors;
  EXPECT_FALSE(contains(below.errors, "critical")) << below.errors;
}

// --- Item 7: step counts and memory ---------------------------------------------------------------------

TEST_F(RobustnessTest, SolveRefusesARunOfTooManySteps) {
  beam("b");
  scenario("long.toml", "1e7", "1e-9");  // 1e16 steps
  const ToolRun result =
      run(solve("long.toml", "--modes-file " + path("b.modes.h5") + " --modes 10", "r.h5"));
  expect_refused(result, "solve");
  EXPECT_TRUE(
      contains(result.errors, path("long.toml") + ": time.end / time.step: the run would take 1.0e+16 steps"))
      << result.errors;
  EXPECT_TRUE(contains(result.errors, " of memory for its 1.0e+16 samples")) << result.errors;
  EXPECT_FALSE(fs::exists(file("r.h5")));
}

TEST_F(RobustnessTest, SolveRefusesAResultLargerThanTheMemory) {
  beam("b");
  scenario("big.toml", "1e5", "1e-5");  // 1e10 steps, allowed, but 1e10 samples of 1 output: 320 GB
  const ToolRun result = run(solve("big.toml", "--fe " + path("b.fe.h5"), "r.h5"));
  expect_refused(result, "solve");
  EXPECT_TRUE(contains(result.errors, "the run would take 1.0e+10 steps and 320 GB of memory"))
      << result.errors;
  EXPECT_FALSE(fs::exists(file("r.h5")));
}

TEST_F(RobustnessTest, ContactForceRefusesARunOfTooManySteps) {
  beam("b");
  ASSERT_EQ(run(tool("railmodal-roughness") + " --length 10 --speed 50 --time-step 1e-5 -o " +
                path("r.roughness.h5"))
                .status,
            0);
  const ToolRun result = run(tool("railmodal-contact-force") + " --modes-file " + path("b.modes.h5") +
                             " --modes 10 --roughness " + path("r.roughness.h5") +
                             " --speed 50 --time-step 1e-9 --duration 1e7 -o " + path("c.h5"));
  expect_refused(result, "contact-force");
  EXPECT_TRUE(contains(result.errors, "--duration / --time-step: the run would take 1.0e+16 steps"))
      << result.errors;
  EXPECT_FALSE(fs::exists(file("c.h5")));
}

TEST_F(RobustnessTest, RoughnessRefusesAProfileLargerThanTheMemory) {
  const ToolRun result =
      run(tool("railmodal-roughness") + " --length 1e9 --dx 1e-4 -o " + path("r.roughness.h5"));
  expect_refused(result, "roughness");
  EXPECT_TRUE(contains(result.errors, "--length / --dx: the profile would have 1.0e+13 samples"))
      << result.errors;
  EXPECT_FALSE(fs::exists(file("r.roughness.h5")));
}

// Where no size check comes first, std::bad_alloc is reported as what the tool ran out of memory doing.
TEST_F(RobustnessTest, OutOfMemoryIsNamedNotBadAlloc) {
  const ToolRun result = run("ulimit -v 400000; " + tool("railmodal-mesh-beam") +
                             " --length 10 --elements 100000000 -o " + path("m.mesh.h5"));
  expect_refused(result, "mesh-beam", 1);
  EXPECT_TRUE(contains(result.errors, "error: out of memory while meshing the beam")) << result.errors;
  EXPECT_FALSE(contains(result.errors, "bad_alloc")) << result.errors;
  EXPECT_TRUE(entries().size() == 1u);  // stderr.txt
}

// --- Item 9: signals, stale temporaries, the mirror split's child ---------------------------------------

class InterruptTest : public RobustnessTest, public ::testing::WithParamInterface<int> {};

// Signalled while its temporary file exists: the file is removed, the exit status says killed by the
// signal, and no artifact appears.
TEST_P(InterruptTest, RemovesTheTemporaryFileAndDiesOfTheSignal) {
  const int signal_number = GetParam();
  const pid_t pid =
      spawn({tool("railmodal-test-interrupted-writer"), "-o", path("x.h5")}, file("stderr.txt"));
  ASSERT_TRUE(wait_until([&] { return !no_temporary_of("x.h5"); }, 20.0)) << read_text(file("stderr.txt"));
  kill(pid, signal_number);
  const int status = wait_for_exit(pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << status;
  EXPECT_TRUE(no_temporary_of("x.h5"));
  EXPECT_FALSE(fs::exists(file("x.h5")));
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptTest, ::testing::Values(SIGTERM, SIGINT),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGTERM ? "SIGTERM" : "SIGINT");
                         });

// The temporary of a dead process (SIGKILL, a crash) goes at the next run for the same destination, named
// in a warning; a live process's temporary and another destination's stay.
TEST_F(RobustnessTest, NextRunRemovesTheStaleTemporaryOfADeadProcess) {
  const std::string dead = "." + std::string("m.mesh.h5") + ".tmp-" + std::to_string(dead_pid()) + "-1a2b3c";
  const std::string live = ".m.mesh.h5.tmp-" + std::to_string(getpid()) + "-4d5e6f";
  const std::string other = ".n.mesh.h5.tmp-" + std::to_string(dead_pid()) + "-789a";
  for (const std::string& name : {dead, live, other}) write_text(file(name), "partial");
  const ToolRun result =
      run(tool("railmodal-mesh-beam") + " --length 10 --elements 20 -o " + path("m.mesh.h5"));
  EXPECT_EQ(result.status, 0) << result.errors;
  EXPECT_FALSE(fs::exists(file(dead)));
  EXPECT_TRUE(contains(result.errors, "warning: removed '" + path(dead) + "'")) << result.errors;
  EXPECT_TRUE(fs::exists(file(live)));
  EXPECT_TRUE(fs::exists(file(other)));
  EXPECT_TRUE(fs::exists(file("m.mesh.h5")));
}

// The mirror split of railmodal-eigs runs the odd class in a child process: whatever ends the parent ends
// the child within a second (SIGKILL: the kernel's parent-death signal; SIGTERM: the parent's handler).
class MirrorSplitInterruptTest : public RobustnessTest, public ::testing::WithParamInterface<int> {
 protected:
  void SetUp() override {
    RobustnessTest::SetUp();
    const ToolRun mesh = run(tool("railmodal-mesh-rail") + " -p " + std::string(RAILMODAL_SOURCE_DIR) +
                             "/mesher/profiles/uic60.toml --section-size 0.03 --length 2 --h0 0.25 "
                             "--graded-fraction 0 --h-outer 0.25 -o " +
                             path("rail.mesh.h5"));
    ASSERT_EQ(mesh.status, 0) << mesh.errors;
    const ToolRun fe =
        run(tool("railmodal-assemble") + " --mesh " + path("rail.mesh.h5") + " -o " + path("rail.fe.h5"));
    ASSERT_EQ(fe.status, 0) << fe.errors;
  }
};

TEST_P(MirrorSplitInterruptTest, EndingTheParentEndsTheOddClassChild) {
  const int signal_number = GetParam();
  // Two BLAS threads: the split runs the classes in two processes (blas::threads() >= 2).
  const pid_t parent = spawn({tool("railmodal-eigs"), "--fe", path("rail.fe.h5"), "--modes", "400",
                              "--solver", "slicing", "--symmetry", "auto", "-o", path("rail.modes.h5")},
                             file("eigs.txt"), {"OPENBLAS_NUM_THREADS=2", "OMP_NUM_THREADS=1"});
  // The class solves' child (the counts' child before it has ended by then): after the split's message.
  std::vector<pid_t> children;
  ASSERT_TRUE(wait_until(
      [&] {
        children = children_of(parent);
        const bool solving = read_text(file("eigs.txt")).find("in two processes") != std::string::npos;
        return (solving && !children.empty()) || process_gone(parent);
      },
      60.0))
      << read_text(file("eigs.txt"));
  ASSERT_EQ(children.size(), 1u) << "the parent ended before it forked:\n" << read_text(file("eigs.txt"));
  const pid_t child = children[0];
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // well inside the child's solve
  ASSERT_FALSE(process_gone(child)) << read_text(file("eigs.txt"));
  kill(parent, signal_number);
  const int status = wait_for_exit(parent);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << status;
  EXPECT_TRUE(wait_until([&] { return process_gone(child); }, 1.0)) << "the odd class's process runs on";
  if (!process_gone(child)) kill(child, SIGKILL);
  EXPECT_TRUE(no_temporary_of("rail.modes.h5"));
  EXPECT_FALSE(fs::exists(file("rail.modes.h5")));
}

INSTANTIATE_TEST_SUITE_P(Signals, MirrorSplitInterruptTest, ::testing::Values(SIGKILL, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGKILL ? "SIGKILL" : "SIGTERM");
                         });

}  // namespace
}  // namespace railmodal::testing
