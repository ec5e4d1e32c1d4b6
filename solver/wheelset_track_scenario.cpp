#include "solver/wheelset_track_scenario.hpp"

#include <toml++/toml.h>

#include <string>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/toml_fields.hpp"
#include "common/toml_keys.hpp"
#include "mesher/profile.hpp"
#include "mesher/wheel_profile.hpp"
#include "modal/reduced_model.hpp"
#include "modal/solid_element.hpp"
#include "modal/static_correction.hpp"
#include "solver/model_systems.hpp"
#include "solver/roughness.hpp"
#include "solver/wheel_rail_interaction.hpp"

namespace railmodal::solver {
namespace {

using namespace toml_fields;

const std::vector<toml_keys::Key>& scenario_keys() {
  static const std::vector<toml_keys::Key> keys = {
      "speed",
      {"wheelset", {"modes", "static", "mode_count"}},
      {"rail", {"modes", "static", "mode_count"}},
      {"roughness", {"left", "right"}},
      {"contact",
       {"wheel_profile", "rail_profile", "friction", "creep", "law", "attack_angle", "hertz_radii",
        "lateral_displacement", "rail_load", "convective_velocity"}},
      {"time", {"end", "step", "output_interval"}},
  };
  return keys;
}

BodyFiles body_files(const toml::table& root, const std::string& name, const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table& table = section_table(root, name, file);
  BodyFiles body;
  body.modes = required_path(table, name, "modes", path);
  if (table["static"]) body.correction = required_path(table, name, "static", path);
  const std::optional<double> count = optional_number(table, name, "mode_count", file);
  if (count && !(*count >= 0.0 && *count == std::floor(*count)))
    throw InputError(file + ": field '" + name +
                     ".mode_count' must be a non-negative integer (0: all modes)");
  body.mode_count = count ? static_cast<long>(*count) : 0;
  return body;
}

template <class Choice>
Choice choice(const toml::table& table, const std::string& key, const std::string& file,
              const std::vector<std::pair<std::string, Choice>>& choices, Choice fallback) {
  const std::optional<std::string> value = optional_string(table, "contact", key, file);
  if (!value) return fallback;
  std::string names;
  for (const auto& [name, meaning] : choices) {
    if (*value == name) return meaning;
    names += (names.empty() ? "\"" : ", \"") + name + "\"";
  }
  throw InputError(file + ": field 'contact." + key + "' must be one of " + names + ", found \"" + *value +
                   "\"");
}

// The scenario's names of the convective velocity's choices (eq. 6.162).
const std::vector<std::pair<std::string, ConvectiveVelocity>>& convective_velocities() {
  static const std::vector<std::pair<std::string, ConvectiveVelocity>> names{
      {"modal", ConvectiveVelocity::modal},
      {"none", ConvectiveVelocity::none},
      {"modal and residual", ConvectiveVelocity::modal_and_residual}};
  return names;
}

std::string name_of(ConvectiveVelocity convective) {
  for (const auto& [name, meaning] : convective_velocities())
    if (meaning == convective) return name;
  return "";
}

}  // namespace

WheelsetTrackScenario read_wheelset_track_scenario(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table root = toml_fields::parse_checked(path, scenario_keys(), "scenario file");
  WheelsetTrackScenario s;
  s.speed = positive_number(root, "", "speed", file);
  s.wheelset = body_files(root, "wheelset", path);
  s.rail = body_files(root, "rail", path);
  const toml::table& roughness = section_table(root, "roughness", file);
  s.left_roughness = required_path(roughness, "roughness", "left", path);
  s.right_roughness = required_path(roughness, "roughness", "right", path);
  const toml::table& contact = section_table(root, "contact", file);
  s.wheel_profile = required_path(contact, "contact", "wheel_profile", path);
  s.rail_profile = required_path(contact, "contact", "rail_profile", path);
  if (const auto mu = optional_number(contact, "contact", "friction", file)) {
    if (!(*mu >= 0.0)) throw InputError(file + ": field 'contact.friction' must be >= 0");
    s.friction_coefficient = *mu;
  }
  s.creep = choice<CreepModel>(contact, "creep", file,
                               {{"fastsim", CreepModel::fastsim},
                                {"linear", CreepModel::linear},
                                {"exact", CreepModel::exact_nonsteady}},
                               CreepModel::fastsim);
  s.law = choice<ContactLaw>(contact, "law", file,
                             {{"hertz", ContactLaw::hertz}, {"linearised", ContactLaw::linearised}},
                             ContactLaw::hertz);
  if (const auto psi = optional_number(contact, "contact", "attack_angle", file)) {
    if (s.law != ContactLaw::linearised)
      throw InputError(file +
                       ": field 'contact.attack_angle' is the linearised law's: give law = \"linearised\"");
    s.attack_angle = *psi;  // its range: contact/linearised_contact.hpp
  }
  s.hertz_radii = choice<contact::HertzRadiiSource>(
      contact, "hertz_radii", file,
      {{"geometry", contact::HertzRadiiSource::geometry}, {"nominal", contact::HertzRadiiSource::nominal}},
      contact::HertzRadiiSource::geometry);
  s.lateral_displacement = optional_number(contact, "contact", "lateral_displacement", file).value_or(0.0);
  s.rail_load = contact["rail_load"] ? positive_number(contact, "contact", "rail_load", file)
                                     : 2.0 * RigidWheel{}.preload;  // DATA.md §1: 120 kN
  s.convective_velocity = choice<ConvectiveVelocity>(contact, "convective_velocity", file,
                                                     convective_velocities(), ConvectiveVelocity::modal);
  const toml::table& time = section_table(root, "time", file);
  s.grid.t_end = positive_number(time, "time", "end", file);
  s.grid.step = positive_number(time, "time", "step", file);
  s.grid.output_interval =
      time["output_interval"] ? positive_number(time, "time", "output_interval", file) : s.grid.step;
  return s;
}

nlohmann::json to_json(const WheelsetTrackScenario& s) {
  const auto body = [](const BodyFiles& b) {
    return nlohmann::json{
        {"modes", b.modes.string()}, {"static", b.correction.string()}, {"mode_count", b.mode_count}};
  };
  const char* creep = s.creep == CreepModel::fastsim  ? "fastsim"
                      : s.creep == CreepModel::linear ? "linear"
                                                      : "exact";
  return {
      {"speed", s.speed},
      {"wheelset", body(s.wheelset)},
      {"rail", body(s.rail)},
      {"roughness", {{"left", s.left_roughness.string()}, {"right", s.right_roughness.string()}}},
      {"contact",
       {{"wheel_profile", s.wheel_profile.string()},
        {"rail_profile", s.rail_profile.string()},
        {"friction", s.friction_coefficient},
        {"creep", creep},
        {"law", s.law == ContactLaw::hertz ? "hertz" : "linearised"},
        {"attack_angle", s.attack_angle},
        {"hertz_radii", s.hertz_radii == contact::HertzRadiiSource::geometry ? "geometry" : "nominal"},
        {"lateral_displacement", s.lateral_displacement},
        {"rail_load", s.rail_load},
        {"convective_velocity", name_of(s.convective_velocity)}}},
      {"time", {{"end", s.grid.t_end}, {"step", s.grid.step}, {"output_interval", s.grid.output_interval}}}};
}

ModalBodyData read_modal_body(const BodyFiles& files, double speed, const std::string& what,
                              std::vector<std::filesystem::path>& inputs) {
  io::require_schema(files.modes, modal::kModesSchema, what + ".modes");
  const Eigen::Index kept = files.mode_count > 0 ? files.mode_count : modal::stored_mode_count(files.modes);
  ModalBodyData body{modal::read_reduced_model(files.modes, kept), std::nullopt};
  inputs.push_back(files.modes);
  if (!files.correction.empty()) {
    io::require_schema(files.correction, modal::kStaticSchema, what + ".static");
    body.correction = correction_for(files.correction, files.modes, body.model, speed);
    inputs.push_back(files.correction);
  }
  return body;
}

void require_convective_rows(const BodyFiles& files, const ModalBodyData& body, ConvectiveVelocity convective,
                             const std::string& what) {
  const std::string off = " (or set contact.convective_velocity = \"none\")";
  if (body.model.contact_convection.size() == 0)
    throw InputError(files.modes.string() + ": " + what +
                     " modes without convective rows (reduced/contact_convection, modes schema 5): re-run "
                     "railmodal-assemble and railmodal-eigs for them, then railmodal-static" +
                     off);
  if (convective == ConvectiveVelocity::modal_and_residual && body.correction &&
      !body.correction->has_convection())
    throw InputError(files.correction.string() + ": " + what +
                     " static correction without convective rows (residual_flexibility/contact_convection, "
                     "static schema 5): re-run railmodal-static on modes of schema 5" +
                     off);
}

RailRoughness read_rail_roughness(const std::filesystem::path& file) {
  const UniformSeries series = read_sampled_roughness(file);
  const double start = series.at(0.0);
  return [series, start](double x) { return series.at(x) - start; };
}

contact::WheelsetQuasiStaticState scenario_quasi_static_state(const WheelsetTrackScenario& scenario) {
  const contact::WheelsetTrackGeometry geometry(mesher::load_wheel_profile(scenario.wheel_profile),
                                                mesher::load_profile(scenario.rail_profile));
  const modal::SolidMaterial steel;
  return contact::quasi_static_state(geometry, {.lateral_displacement = scenario.lateral_displacement,
                                                .rail_load = scenario.rail_load,
                                                .youngs_modulus = steel.young,
                                                .poisson_ratio = steel.poisson,
                                                .radii = scenario.hertz_radii});
}

}  // namespace railmodal::solver
