// A TOML value described for the message of a value of the wrong type, so that the user reads what was
// found beside what was expected: "field 'load.type' must be a string, found integer 1".
// Header-only (toml++ is header-only); used by the scenario and rail-profile readers.
#pragma once

#include <toml++/toml.h>

#include <sstream>
#include <string>

namespace railmodal {

// "integer 1", "string 'fast'", "floating-point 0.5", "boolean true", "array", "table"; "nothing" for
// an absent value.
inline std::string describe_toml(const toml::node* node) {
  if (!node) return "nothing";
  std::ostringstream text;
  text << node->type();
  if (node->is_value()) {
    text << " ";
    node->visit([&](const auto& value) { text << value; });
  }
  return text.str();
}

template <class Node>
std::string describe_toml(const toml::node_view<Node>& view) {
  return describe_toml(view.node());
}

}  // namespace railmodal
