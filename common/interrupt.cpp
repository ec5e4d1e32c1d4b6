#include "common/interrupt.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <string>

namespace railmodal::interrupt {

namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;  // PATH_MAX on Linux, terminating NUL included

// A slot is free, being filled (the handler skips it) or ready (the handler unlinks its path).
enum SlotState : int { free_slot = 0, filling = 1, ready = 2 };

struct PathSlot {
  std::atomic<int> state{free_slot};
  char path[kPathBytes] = {};
};

// Static storage, constant-initialised: nothing is allocated when a signal arrives.
PathSlot path_slots[kSlots];
std::atomic<pid_t> child_slots[kSlots];  // 0: free
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<pid_t>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void on_signal(int signal_number) {
  for (PathSlot& slot : path_slots) {
    if (slot.state.load(std::memory_order_acquire) == ready) ::unlink(slot.path);
  }
  for (std::atomic<pid_t>& child : child_slots) {
    const pid_t pid = child.load(std::memory_order_acquire);
    if (pid > 0) ::kill(pid, SIGKILL);
  }
  // The default action (terminate), so that the parent sees "killed by <signal>".
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(signal_number, &default_action, nullptr);
  sigset_t unblock;
  sigemptyset(&unblock);
  sigaddset(&unblock, signal_number);
  ::pthread_sigmask(SIG_UNBLOCK, &unblock, nullptr);  // sigprocmask is unspecified with threads
  ::raise(signal_number);
}

}  // namespace

void install_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  // One handler run at a time: the other signals wait (then find the default action).
  for (const int signal_number : kSignals) sigaddset(&action.sa_mask, signal_number);
  for (const int signal_number : kSignals) {
    struct sigaction previous {};
    ::sigaction(signal_number, nullptr, &previous);
    // A signal the shell ignores (nohup's SIGHUP, a background job's SIGINT) stays ignored.
    if (previous.sa_handler == SIG_IGN) continue;
    ::sigaction(signal_number, &action, nullptr);
  }
}

void forget_inherited() {
  for (PathSlot& slot : path_slots) slot.state.store(free_slot, std::memory_order_release);
  for (std::atomic<pid_t>& child : child_slots) child.store(0, std::memory_order_release);
}

TemporaryFile::TemporaryFile(const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::path absolute = std::filesystem::absolute(path, error);  // the handler's cwd may differ
  const std::string text = (error ? path : absolute).string();
  if (text.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = free_slot;
    if (!path_slots[i].state.compare_exchange_strong(expected, filling, std::memory_order_acq_rel)) continue;
    std::memcpy(path_slots[i].path, text.c_str(), text.size() + 1);
    path_slots[i].state.store(ready, std::memory_order_release);
    slot_ = i;
    return;
  }
}

TemporaryFile& TemporaryFile::operator=(TemporaryFile&& other) noexcept {
  if (this != &other) {
    release();
    slot_ = other.slot_;
    other.slot_ = -1;
  }
  return *this;
}

void TemporaryFile::release() {
  if (slot_ < 0) return;
  path_slots[slot_].state.store(free_slot, std::memory_order_release);
  slot_ = -1;
}

ChildProcess::ChildProcess(pid_t pid) {
  if (pid <= 0) return;
  for (int i = 0; i < kSlots; ++i) {
    pid_t expected = 0;
    if (child_slots[i].compare_exchange_strong(expected, pid, std::memory_order_acq_rel)) {
      slot_ = i;
      return;
    }
  }
}

void ChildProcess::release() {
  if (slot_ < 0) return;
  child_slots[slot_].store(0, std::memory_order_release);
  slot_ = -1;
}

}  // namespace railmodal::interrupt
