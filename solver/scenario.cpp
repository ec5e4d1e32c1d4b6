#include "solver/scenario.hpp"

#include <toml++/toml.h>
#include <cmath>

#include "common/error.hpp"

namespace railmodal::solver {
namespace {

// A required positive, finite number at `key` of `table`, named `section.key` in errors.
double positive_number(const toml::table& table, const std::string& section, const std::string& key,
                       const std::string& file) {
  const std::string field = section.empty() ? key : section + "." + key;
  const auto node = table[key];
  if (!node) throw InputError(file + ": missing field '" + field + "'");
  const auto value = node.value<double>();
  if (!value) throw InputError(file + ": field '" + field + "' must be a number");
  if (!std::isfinite(*value) || *value <= 0.0)
    throw InputError(file + ": field '" + field + "' must be positive, found " + std::to_string(*value));
  return *value;
}

const toml::table& section_table(const toml::table& root, const std::string& name, const std::string& file) {
  const toml::table* table = root[name].as_table();
  if (!table) throw InputError(file + ": missing section [" + name + "]");
  return *table;
}

Eigen::VectorXd force_vector(const toml::table& load, const std::string& file) {
  const toml::array* values = load["force"].as_array();
  if (!values || values->empty())
    throw InputError(file + ": field 'load.force' must be a non-empty array of numbers (N per loaded DOF)");
  Eigen::VectorXd force(static_cast<Eigen::Index>(values->size()));
  for (std::size_t i = 0; i < values->size(); ++i) {
    const auto value = (*values)[i].value<double>();
    if (!value || !std::isfinite(*value))
      throw InputError(file + ": entry " + std::to_string(i) + " of 'load.force' is not a finite number");
    force(static_cast<Eigen::Index>(i)) = *value;
  }
  return force;
}

}  // namespace

Scenario read_scenario(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw InputError(file + ": scenario file not found");
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& error) {
    throw InputError(file + ":" + std::to_string(error.source().begin.line) + ": " +
                     std::string(error.description()));
  }
  Scenario scenario;
  const auto speed = root["speed"].value<double>();
  if (!speed || !std::isfinite(*speed) || *speed < 0.0)
    throw InputError(file + ": field 'speed' must be a non-negative number (m/s)");
  scenario.speed = *speed;

  const toml::table& load = section_table(root, "load", file);
  const std::string kind = load["type"].value_or(std::string{});
  if (kind != "constant")
    throw InputError(file + ": field 'load.type' must be \"constant\", found \"" + kind + "\"");
  scenario.load_kind = LoadKind::constant;
  scenario.force = force_vector(load, file);

  const toml::table& time = section_table(root, "time", file);
  scenario.grid.t_end = positive_number(time, "time", "end", file);
  scenario.grid.step = positive_number(time, "time", "step", file);
  scenario.grid.output_interval =
      time["output_interval"] ? positive_number(time, "time", "output_interval", file) : scenario.grid.step;
  if (scenario.grid.step > scenario.grid.t_end)
    throw InputError(file + ": field 'time.step' exceeds 'time.end'");
  return scenario;
}

nlohmann::json to_json(const Scenario& scenario) {
  return {{"speed", scenario.speed},
          {"load",
           {{"type", "constant"},
            {"force",
             std::vector<double>(scenario.force.data(), scenario.force.data() + scenario.force.size())}}},
          {"time",
           {{"end", scenario.grid.t_end},
            {"step", scenario.grid.step},
            {"output_interval", scenario.grid.output_interval}}}};
}

LoadFunction make_load(const Scenario& scenario) {
  return [force = scenario.force](double /*t*/, VectorXd& f) { f = force; };
}

}  // namespace railmodal::solver
