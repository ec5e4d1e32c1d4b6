// Typed fields of a parsed TOML input file, each error naming the file and the field ("scenario.toml: field
// 'time.step' must be positive, found -1"). Header-only (toml++ is header-only); a target including it links
// tomlplusplus::tomlplusplus itself. Used by the scenario readers of railmodal-solve and
// railmodal-wheelset-track.
#pragma once

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "common/error.hpp"
#include "common/toml_keys.hpp"
#include "common/toml_type.hpp"

namespace railmodal::toml_fields {

// The parsed input file with every key checked against `keys` (toml_keys::reject_unknown_keys); InputError
// "<file>: scenario file not found" or "<file>:<line>: <syntax error>".
inline toml::table parse_checked(const std::filesystem::path& path, const std::vector<toml_keys::Key>& keys,
                                 const std::string& what) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw InputError(file + ": " + what + " not found");
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& error) {
    throw InputError(file + ":" + std::to_string(error.source().begin.line) + ": " +
                     std::string(error.description()));
  }
  toml_keys::reject_unknown_keys(root, keys, file);
  return root;
}

inline std::string field_name(const std::string& section, const std::string& key) {
  return section.empty() ? key : section + "." + key;
}

// The section [name] of `root`; InputError if it is missing or not a table.
inline const toml::table& section_table(const toml::table& root, const std::string& name,
                                        const std::string& file) {
  const toml::table* table = root[name].as_table();
  if (!table && root[name])
    throw InputError(file + ": '" + name + "' must be a section [" + name + "], found " +
                     describe_toml(root[name]));
  if (!table) throw InputError(file + ": missing section [" + name + "]");
  return *table;
}

// The finite number at `key` (an integer is taken as a number), or nullopt when absent.
inline std::optional<double> optional_number(const toml::table& table, const std::string& section,
                                             const std::string& key, const std::string& file) {
  const auto node = table[key];
  if (!node) return std::nullopt;
  const auto value = node.value<double>();
  if (!value)
    throw InputError(file + ": field '" + field_name(section, key) + "' must be a number, found " +
                     describe_toml(node));
  if (!std::isfinite(*value))
    throw InputError(file + ": field '" + field_name(section, key) + "' must be finite, found " +
                     describe_toml(node));
  return *value;
}

// A required positive, finite number.
inline double positive_number(const toml::table& table, const std::string& section, const std::string& key,
                              const std::string& file) {
  const std::optional<double> value = optional_number(table, section, key, file);
  if (!value) throw InputError(file + ": missing field '" + field_name(section, key) + "'");
  if (!(*value > 0.0))
    throw InputError(file + ": field '" + field_name(section, key) + "' must be positive, found " +
                     std::to_string(*value));
  return *value;
}

// The string at `key`, or nullopt when absent.
inline std::optional<std::string> optional_string(const toml::table& table, const std::string& section,
                                                  const std::string& key, const std::string& file) {
  const auto node = table[key];
  if (!node) return std::nullopt;
  if (!node.is_string())
    throw InputError(file + ": field '" + field_name(section, key) + "' must be a string, found " +
                     describe_toml(node));
  return *node.value<std::string>();
}

// A required file path, relative to the input file's directory unless absolute.
inline std::filesystem::path required_path(const toml::table& table, const std::string& section,
                                           const std::string& key, const std::filesystem::path& file) {
  const std::optional<std::string> value = optional_string(table, section, key, file.string());
  if (!value) throw InputError(file.string() + ": missing field '" + field_name(section, key) + "'");
  const std::filesystem::path path(*value);
  return path.is_absolute() ? path : file.parent_path() / path;
}

}  // namespace railmodal::toml_fields
