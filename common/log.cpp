#include "common/log.hpp"

#include <iomanip>
#include <iostream>

namespace railmodal::log {

namespace {
std::string program = "railmodal";
bool quiet_mode = false;
thread_local std::string context;  // of Context
}  // namespace

void set_program(const std::string& name) {
  program = name;
}
void set_quiet(bool quiet) {
  quiet_mode = quiet;
}
bool quiet() {
  return quiet_mode;
}

Context::Context(const std::string& label) : previous_(context) {
  context += label + ": ";
}
Context::~Context() {
  context = previous_;
}

void detail::emit(const char* tag, const std::string& text) {
  std::cerr << program + ": " + context + tag + text + "\n";
}

double Stopwatch::lap() {
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  return seconds;
}

Progress::Progress(std::string what, long long total, std::chrono::steady_clock::duration interval)
    : what_(std::move(what)),
      total_(total),
      interval_(interval),
      start_(std::chrono::steady_clock::now()),
      last_report_(start_) {}

void Progress::update(long long done) {
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  if (quiet() || now - last_report_ < interval_) return;
  last_report_ = now;
  reported_ = true;
  if (total_ > 0)
    info(what_, " ", done_, "/", total_, " (", 100 * done_ / total_, "%)");
  else
    info(what_, " ", done_);
}

void Progress::finish() {
  if (!reported_ || quiet()) return;
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
  const std::string count = total_ > 0 ? cat(total_, "/", total_) : cat(done_);
  info(what_, " ", count, " done in ", std::fixed, std::setprecision(1), elapsed.count(), " s");
  reported_ = false;
}

}  // namespace railmodal::log
