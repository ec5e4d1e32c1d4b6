// Strict TOML input: every key of an input file (scenario, rail profile, and any later TOML input) must be
// one its reader knows. A misspelt optional key would otherwise be ignored and its default used without a
// word (`subtract_prelaod = false` keeping the preload subtracted, a misspelt arc `direction` taking the
// shorter way round), so an unknown key is an InputError naming the file, the key, the table it is in and,
// when one is close, the key probably meant:
//
//   scenario.toml: unknown key 'subtract_prelaod' in [load] (did you mean 'subtract_preload'?)
//
// Readers describe their keys once, as a tree (a key holding a table, or an array of tables, lists the
// keys allowed inside it), and call reject_unknown_keys on the parsed root table before reading values.
// A target including this header links tomlplusplus::tomlplusplus itself (railmodal_common keeps it private).
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace railmodal::toml_keys {

// A key allowed at one level. `children` non-empty: the value is a table, or an array whose tables are
// each checked against `children`; `entry_label` then names an array element in messages ("segment" ->
// "in segment 3", 1-based; empty: "in entry 3 of 'segments'"). A value of another type than the key expects
// is not this check's business (the reader reports it).
struct Key {
  std::string name;
  std::vector<Key> children;
  std::string entry_label;

  Key(const char* key_name) : name(key_name) {}  // NOLINT: a plain key reads best as a string literal
  Key(std::string key_name, std::vector<Key> nested, std::string label = {})
      : name(std::move(key_name)), children(std::move(nested)), entry_label(std::move(label)) {}
};

// Throws InputError "<file>: unknown key '<key>' <where> (did you mean '<close key>'?)" for the first key
// of `table` (in file order) that `allowed` does not list, recursing into nested tables and arrays of
// tables. <where> is "at the top level", "in [load]", "in [a.b]" or "in segment 3". Without a close key at
// that level, a key that exists elsewhere in the tree is pointed there ("'end' belongs in [time]").
void reject_unknown_keys(const toml::table& table, const std::vector<Key>& allowed, const std::string& file);

// Optimal-string-alignment Damerau–Levenshtein distance: insertions, deletions, substitutions and
// transpositions of adjacent characters each count 1 ("prelaod" -> "preload" is 1).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate `key` was most probably meant to be, if any is close: compared case-insensitively with
// '-' read as '_', within 1 edit for candidates of up to 7 characters and 2 for longer ones, or a
// candidate that extends a key of at least 4 characters ("tangency_tolerance" -> "tangency_tolerance_deg").
// The nearest wins; ties go to the earlier candidate.
std::optional<std::string> closest_key(std::string_view key, const std::vector<std::string>& candidates);

}  // namespace railmodal::toml_keys
