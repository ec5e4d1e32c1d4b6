#include "common/toml_keys.hpp"

#include <algorithm>
#include <cctype>
#include <tuple>

#include "common/error.hpp"

namespace railmodal::toml_keys {

namespace {

std::string normalised(std::string_view key) {
  std::string s(key);
  for (char& c : s) c = c == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// An unknown key and where it stands in the file, so that the first one in file order is reported.
struct Unknown {
  std::tuple<toml::source_index, toml::source_index> position;  // line, column
  std::string message;
};

// Where an exact `key` is allowed elsewhere in the tree: "[time]", "segment" tables...
void find_elsewhere(const std::vector<Key>& level, const std::string& path, const std::string& key,
                    std::vector<std::string>& places) {
  for (const Key& k : level) {
    if (k.children.empty()) continue;
    const std::string nested = path.empty() ? k.name : path + "." + k.name;
    for (const Key& child : k.children)
      if (child.name == key)
        places.push_back(k.entry_label.empty() ? "in [" + nested + "]" : "in every " + k.entry_label);
    find_elsewhere(k.children, nested, key, places);
  }
}

std::vector<std::string> names(const std::vector<Key>& level) {
  std::vector<std::string> out;
  for (const Key& k : level) out.push_back(k.name);
  return out;
}

void collect(const toml::table& table, const std::vector<Key>& allowed, const std::vector<Key>& root,
             const std::string& path, const std::string& where, const std::string& file,
             std::vector<Unknown>& unknown) {
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    const auto known =
        std::find_if(allowed.begin(), allowed.end(), [&](const Key& k) { return k.name == name; });
    if (known == allowed.end()) {
      std::string message = file + ": unknown key '" + name + "' " + where;
      if (const auto close = closest_key(name, names(allowed))) {
        message += " (did you mean '" + *close + "'?)";
      } else {
        std::vector<std::string> places;
        if (path.empty()) {
          find_elsewhere(root, "", name, places);
        } else if (std::find_if(root.begin(), root.end(), [&](const Key& k) { return k.name == name; }) !=
                   root.end()) {
          places.push_back("at the top level");
        }
        if (!places.empty()) message += " ('" + name + "' belongs " + places.front() + ")";
      }
      const auto& begin = key.source().begin;
      unknown.push_back({{begin.line, begin.column}, message});
      continue;
    }
    if (known->children.empty()) continue;
    const std::string nested = path.empty() ? name : path + "." + name;
    if (const toml::table* sub = node.as_table()) {
      collect(*sub, known->children, root, nested, "in [" + nested + "]", file, unknown);
    } else if (const toml::array* entries = node.as_array()) {
      for (std::size_t i = 0; i < entries->size(); ++i) {
        const toml::table* entry = (*entries)[i].as_table();
        if (!entry) continue;
        const std::string number = std::to_string(i + 1);
        const std::string label = known->entry_label.empty() ? "in entry " + number + " of '" + nested + "'"
                                                             : "in " + known->entry_label + " " + number;
        collect(*entry, known->children, root, nested, label, file, unknown);
      }
    }
  }
}

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  // d[i][j]: distance between the first i characters of a and the first j of b.
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::optional<std::string> closest_key(std::string_view key, const std::vector<std::string>& candidates) {
  const std::string k = normalised(key);
  std::optional<std::string> best;
  std::size_t best_score = 0;
  for (const std::string& candidate : candidates) {
    const std::string c = normalised(candidate);
    const std::size_t limit = c.size() > 7 ? 2 : 1;
    const std::size_t distance = edit_distance(k, c);
    const bool extends = k.size() >= 4 && c.size() > k.size() && c.compare(0, k.size(), k) == 0;
    if (distance > limit && !extends) continue;
    // A truncated key ranks after every misspelling within the limit.
    const std::size_t score = distance <= limit ? distance : limit + 1;
    if (!best || score < best_score) {
      best = candidate;
      best_score = score;
    }
  }
  return best;
}

void reject_unknown_keys(const toml::table& table, const std::vector<Key>& allowed, const std::string& file) {
  std::vector<Unknown> unknown;
  collect(table, allowed, allowed, "", "at the top level", file, unknown);
  if (unknown.empty()) return;
  const auto first = std::min_element(unknown.begin(), unknown.end(), [](const Unknown& a, const Unknown& b) {
    return a.position < b.position;
  });
  throw InputError(first->message);
}

}  // namespace railmodal::toml_keys
