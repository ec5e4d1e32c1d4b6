// Scaffolding of a stage executable, so that a tool's main() reads as the
// stage's recipe (MFEM example style, docs/ARCHITECTURE "Stage tools"):
//
//   int main(int argc, char** argv) {
//     railmodal::StageTool tool("eigs", "Base modes and reduced model of a moving-frame FE model.");
//
//     // 1. Options: the FE artifact, how many modes, where to write them.
//     std::string fe_path, out_path = "beam.modes.h5";
//     int modes = 40;
//     tool.app().add_option("-i,--fe", fe_path, "FE artifact (railmodal.fe)")->required();
//     tool.app().add_option("-m,--modes", modes, "number of modes");
//     tool.app().add_option("-o,--out", out_path, "modes artifact to write");
//
//     return tool.run(argc, argv, [&] {
//       // 2. Read the FE matrices.
//       railmodal::io::ArtifactReader fe(fe_path, "railmodal.fe", 1, 1);
//       ...
//       // 5. Write the artifact: every option above lands in its `parameters`.
//       auto out = tool.create_artifact(out_path, "railmodal.modes", 1, {fe_path});
//       out.write("omega", omega, "rad/s");
//       out.commit();
//       railmodal::log::info("wrote ", out_path, ": ", modes, " modes");
//     });
//   }
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/artifact.hpp"

namespace railmodal {

// Exit status of every stage tool.
enum ExitStatus : int { exit_ok = 0, exit_failure = 1, exit_input_error = 2, exit_numerical_error = 3 };

class StageTool {
 public:
  // `tool_name` is the stage ("eigs": the executable is railmodal-eigs, the
  // log prefix "railmodal-eigs: "); `description` heads --help. Adds the
  // common options --overwrite, -q/--quiet, --version (and CLI11's -h/--help).
  StageTool(std::string tool_name, const std::string& description);

  // Add the tool's own options here, before run(). Defaults are captured, so
  // the echo and parameters() show the value of every option.
  CLI::App& app() { return app_; }
  // An option that changes how the run is spread over processes, not what it writes (railmodal-eigs's
  // --ranks-per-slice on MPI): echoed, left out of parameters(), so the artifact is the serial run's.
  void not_recorded(const CLI::Option* option) { not_recorded_.push_back(option); }

  // Parses argv, echoes every option with its value to stderr (unless
  // --quiet), runs `body` and returns the exit status. Errors end in the one
  // line "railmodal-<tool>: error: <message>" on stderr and exit_input_error
  // (bad options, InputError), exit_numerical_error (NumericalError) or
  // exit_failure (any other exception; std::bad_alloc as "out of memory while
  // <step>", see step()). --help and --version return exit_ok. Installs the
  // signal handlers of common/interrupt.hpp before `body`: SIGINT, SIGTERM or
  // SIGHUP leave no temporary artifact file and no child process behind.
  int run(int argc, char** argv, const std::function<void()>& body);

  // What the body is doing now, for the out-of-memory report: step("reading the modes").
  void step(std::string what) { step_ = std::move(what); }

  // --- after parsing (inside body) ---
  const std::string& name() const { return name_; }
  // Overwrite::replace with --overwrite, Overwrite::refuse otherwise.
  io::Overwrite overwrite() const;
  // The tool's options (all but --overwrite, --quiet, --help, --version and not_recorded()) keyed
  // by long name, e.g. {"fe": "beam.fe.h5", "modes": 40}: values that read
  // as JSON (numbers, true/false) are stored as such, others as strings;
  // options taking several values as lists; an unset option is null.
  nlohmann::json parameters() const;
  // An ArtifactWriter carrying this tool's name, parameters() and overwrite().
  io::ArtifactWriter create_artifact(const std::filesystem::path& destination, const std::string& schema,
                                     int schema_version,
                                     const std::vector<std::filesystem::path>& inputs) const;

 private:
  bool is_common(const CLI::Option* option) const;
  void echo_options() const;

  std::string name_;
  CLI::App app_;
  std::string step_;
  bool overwrite_ = false;
  bool quiet_ = false;
  const CLI::Option* overwrite_option_ = nullptr;
  const CLI::Option* quiet_option_ = nullptr;
  std::vector<const CLI::Option*> not_recorded_;
};

}  // namespace railmodal
