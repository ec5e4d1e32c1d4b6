// Runs a stage tool as a user would, capturing its exit status and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace railmodal::testing {

struct ToolRun {
  int status = -1;     // exit status of the tool
  std::string errors;  // what it wrote to stderr
};

// `command` is run by the shell with stderr redirected to `log_file`.
inline ToolRun run_command(const std::string& command, const std::filesystem::path& log_file) {
  const int raw = std::system((command + " 2> '" + log_file.string() + "'").c_str());
  std::ifstream log(log_file);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1,
          std::string(std::istreambuf_iterator<char>(log), std::istreambuf_iterator<char>())};
}

inline std::string tool(const std::string& name) {
  return std::string(RAILMODAL_BIN_DIR) + "/" + name;
}

}  // namespace railmodal::testing
