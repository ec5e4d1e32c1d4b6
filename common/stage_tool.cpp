#include "common/stage_tool.hpp"

#include <algorithm>
#include <iostream>
#include <new>
#include <sstream>

#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/log.hpp"

namespace railmodal {

namespace {

// An option's value as given, else its default; a flag not given is false.
std::vector<std::string> option_values(const CLI::Option& option) {
  std::vector<std::string> values = option.reduced_results();
  if (!values.empty()) return values;
  if (!option.get_default_str().empty()) return {option.get_default_str()};
  if (option.get_expected_min() == 0) return {"false"};
  return {};
}

nlohmann::json as_json(const std::string& value) {
  nlohmann::json parsed = nlohmann::json::parse(value, nullptr, false);
  return parsed.is_discarded() ? nlohmann::json(value) : parsed;
}

nlohmann::json option_json(const CLI::Option& option) {
  const std::vector<std::string> values = option_values(option);
  if (option.get_items_expected_max() > 1) {
    // A default of a list option is captured as one "[a,b]" string.
    if (values.size() == 1 && as_json(values[0]).is_array()) return as_json(values[0]);
    nlohmann::json list = nlohmann::json::array();
    for (const std::string& value : values) list.push_back(as_json(value));
    return list;
  }
  return values.empty() ? nlohmann::json() : as_json(values.back());
}

}  // namespace

StageTool::StageTool(std::string tool_name, const std::string& description)
    : name_(std::move(tool_name)), app_(description, "railmodal-" + name_) {
  log::set_program("railmodal-" + name_);
  app_.option_defaults()->always_capture_default();
  app_.set_version_flag("--version", io::created_by(name_));
  overwrite_option_ = app_.add_flag("--overwrite", overwrite_, "replace an existing output artifact");
  quiet_option_ = app_.add_flag("-q,--quiet", quiet_, "print only warnings and errors");
}

int StageTool::run(int argc, char** argv, const std::function<void()>& body) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app_.exit(e);  // --help, --version
    log::error(e.what(), " (see --help)");
    return exit_input_error;
  }
  log::set_quiet(quiet_);
  if (!quiet_) echo_options();
  interrupt::install_handlers();
  try {
    body();
    return exit_ok;
  } catch (const std::bad_alloc&) {
    log::error("out of memory while ", step_.empty() ? "running" : step_);
    return exit_failure;
  } catch (const InputError& e) {
    log::error(e.what());
    return exit_input_error;
  } catch (const NumericalError& e) {
    log::error(e.what());
    return exit_numerical_error;
  } catch (const std::exception& e) {
    log::error(e.what());
    return exit_failure;
  }
}

io::Overwrite StageTool::overwrite() const {
  return overwrite_ ? io::Overwrite::replace : io::Overwrite::refuse;
}

bool StageTool::is_common(const CLI::Option* option) const {
  return option == overwrite_option_ || option == quiet_option_ || option == app_.get_help_ptr() ||
         option == app_.get_version_ptr();
}

nlohmann::json StageTool::parameters() const {
  nlohmann::json parameters = nlohmann::json::object();
  for (const CLI::Option* option : app_.get_options()) {
    if (is_common(option) || std::ranges::find(not_recorded_, option) != not_recorded_.end()) continue;
    parameters[option->get_single_name()] = option_json(*option);
  }
  return parameters;
}

// MFEM style: the program and version, then every option with its value.
void StageTool::echo_options() const {
  std::ostringstream echo;
  echo << io::created_by(name_) << "\n";
  for (const CLI::Option* option : app_.get_options()) {
    if (option == app_.get_help_ptr() || option == app_.get_version_ptr()) continue;
    echo << "   " << option->get_name();
    for (const std::string& value : option_values(*option)) echo << " " << value;
    echo << "\n";
  }
  std::cerr << echo.str();
}

io::ArtifactWriter StageTool::create_artifact(const std::filesystem::path& destination,
                                              const std::string& schema, int schema_version,
                                              const std::vector<std::filesystem::path>& inputs) const {
  return io::ArtifactWriter(destination, schema, schema_version, name_, parameters(), inputs, overwrite());
}

}  // namespace railmodal
