// What an interrupted stage tool leaves behind: nothing. On SIGINT, SIGTERM or SIGHUP the handlers
// StageTool::run installs remove every temporary artifact file still registered (ArtifactWriter registers
// its ".<name>.tmp-<pid>-<random>"), SIGKILL every registered child process (the odd class of the mirror
// split, modal/mirror_split_eigensolver.cpp), then re-raise the signal with its default action, so the
// exit status still says "killed by signal" (a shell's $? is 128 + the signal number).
//
// The handler is async-signal-safe: the registries are fixed arrays of preallocated slots (C strings for
// the paths, pids for the children) claimed and released with atomics; the handler only reads them and
// calls unlink(), kill(), sigaction() and raise(). A registration that finds no free slot (more than 64
// artifacts or children open at once) is not recorded: that file survives a signal, as it would without
// this (and the next run for its destination removes it, see io::remove_stale_temporaries).
#pragma once

#include <sys/types.h>

#include <filesystem>

namespace railmodal::interrupt {

// Installs the handlers of SIGINT, SIGTERM and SIGHUP (idempotent).
void install_handlers();

// In a forked child, first thing: forget the registrations inherited from the parent, so that a signal to
// the child neither removes the parent's temporary files nor kills the parent's other children.
void forget_inherited();

// While it lives (until release()), `path` is removed by the handlers.
class TemporaryFile {
 public:
  TemporaryFile() = default;
  explicit TemporaryFile(const std::filesystem::path& path);
  ~TemporaryFile() { release(); }
  TemporaryFile(TemporaryFile&& other) noexcept : slot_(other.slot_) { other.slot_ = -1; }
  TemporaryFile& operator=(TemporaryFile&& other) noexcept;
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  // The file is no longer the handlers' business (renamed into place, or removed).
  void release();

 private:
  int slot_ = -1;
};

// While it lives (until release()), the child `pid` is SIGKILLed by the handlers.
class ChildProcess {
 public:
  explicit ChildProcess(pid_t pid);
  ~ChildProcess() { release(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  void release();

 private:
  int slot_ = -1;
};

}  // namespace railmodal::interrupt
