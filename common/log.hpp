// One-line messages and progress reports on stderr, prefixed with the
// program name ("railmodal-eigs: ..."), so a pipeline log shows which stage
// said what. StageTool sets the program name and --quiet.
#pragma once

#include <chrono>
#include <sstream>
#include <string>

namespace railmodal::log {

// Prefix of every line; "railmodal" until a StageTool sets "railmodal-<tool>".
void set_program(const std::string& name);
// --quiet suppresses info() and Progress; warnings and errors always print.
void set_quiet(bool quiet);
bool quiet();

// Concatenates streamable parts: cat("slice ", 3, "/", 8) == "slice 3/8".
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::ostringstream text;
  (text << ... << parts);
  return text.str();
}

// While it lives, the lines this thread prints carry "<label>: " after the program name (which of several
// concurrent tasks said what); nested contexts chain.
class Context {
 public:
  explicit Context(const std::string& label);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

 private:
  std::string previous_;
};

namespace detail {
// Writes "<program>: <tag><text>\n" to stderr in one write.
void emit(const char* tag, const std::string& text);
}  // namespace detail

// "<program>: <parts...>", e.g. log::info("wrote ", path, ": ", m, " modes").
template <class... Parts>
void info(const Parts&... parts) {
  if (!quiet()) detail::emit("", cat(parts...));
}
// "<program>: warning: <parts...>"
template <class... Parts>
void warn(const Parts&... parts) {
  detail::emit("warning: ", cat(parts...));
}
// "<program>: error: <parts...>" (StageTool's one-line error report).
template <class... Parts>
void error(const Parts&... parts) {
  detail::emit("error: ", cat(parts...));
}

// Wall-clock seconds of the steps of a tool, for its report: lap() returns the seconds since the previous
// lap (or construction).
class Stopwatch {
 public:
  double lap();

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Progress of long work, at most one line per `interval`:
//   "<program>: <what> 3/8 (37%)"
// Work finished within the first interval prints nothing; work that printed
// ends, at finish(), with "<program>: <what> 8/8 done in 2.4 s". Each
// update() costs one clock read; call it from one thread.
class Progress {
 public:
  Progress(std::string what, long long total,
           std::chrono::steady_clock::duration interval = std::chrono::milliseconds(500));

  // `done` of `total` steps are finished.
  void update(long long done);
  // One more step is finished.
  void step() { update(done_ + 1); }
  // All steps are finished.
  void finish();

 private:
  std::string what_;
  long long total_;
  long long done_ = 0;
  std::chrono::steady_clock::duration interval_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_report_;
  bool reported_ = false;
};

}  // namespace railmodal::log
