// The strict key check of TOML inputs: the edit distance, the suggestion of the key meant, and the message
// naming file, key and table at every nesting level (top level, [table], array of tables).
#include <gtest/gtest.h>

#include <string>

#include "common/error.hpp"
#include "common/toml_keys.hpp"

namespace railmodal::toml_keys {
namespace {

const std::vector<Key> kScenarioLike = {
    "speed",
    {"load", {"type", "force", "file", "direction", "subtract_preload"}},
    {"time", {"end", "step", "output_interval"}},
    {"segments", {"type", "end", "centre", "radius", "direction", "corner"}, "segment"},
    {"entries", {"value"}},
};

// The message of the InputError reject_unknown_keys throws for `text`, or "" if it accepts it.
std::string message(const std::string& text) {
  try {
    reject_unknown_keys(toml::parse(text), kScenarioLike, "case.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(TomlKeys, EditDistanceCountsTranspositionsAsOne) {
  EXPECT_EQ(edit_distance("subtract_prelaod", "subtract_preload"), 1u);
  EXPECT_EQ(edit_distance("directon", "direction"), 1u);
  EXPECT_EQ(edit_distance("", "end"), 3u);
  EXPECT_EQ(edit_distance("speed", "speed"), 0u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);  // optimal string alignment: no edit of a transposed pair
}

TEST(TomlKeys, SuggestsOnlyCloseKeys) {
  const std::vector<std::string> load = {"type", "force", "file", "direction", "subtract_preload"};
  EXPECT_EQ(closest_key("subtract_prelaod", load), "subtract_preload");
  EXPECT_EQ(closest_key("Direction", load), "direction");                // case
  EXPECT_EQ(closest_key("subtract-preload", load), "subtract_preload");  // '-' for '_'
  EXPECT_EQ(closest_key("foce", load), "force");
  EXPECT_EQ(closest_key("subtract", load), "subtract_preload");  // truncated
  EXPECT_FALSE(closest_key("preload", load).has_value());
  EXPECT_FALSE(closest_key("amplitude", load).has_value());
  EXPECT_FALSE(closest_key("fx", load).has_value());  // nothing within one edit of a short key
}

TEST(TomlKeys, AcceptsEveryKnownKey) {
  EXPECT_EQ(message("speed = 1\nsegments = [ { type = \"arc\", direction = \"cw\" } ]\n[load]\n"
                    "type = \"series\"\nsubtract_preload = false\n[time]\nend = 1\n"),
            "");
}

TEST(TomlKeys, NamesFileKeyTableAndTheKeyMeant) {
  EXPECT_EQ(message("speed = 1\n[load]\ntype = \"series\"\nsubtract_prelaod = false\n"),
            "case.toml: unknown key 'subtract_prelaod' in [load] (did you mean 'subtract_preload'?)");
  EXPECT_EQ(message("sped = 1\n"), "case.toml: unknown key 'sped' at the top level (did you mean 'speed'?)");
  EXPECT_EQ(message("[load]\ntype = \"constant\"\namplitude = 3\n"),
            "case.toml: unknown key 'amplitude' in [load]");
  // Dotted keys are nested tables too.
  EXPECT_EQ(message("time.stpe = 1\n"), "case.toml: unknown key 'stpe' in [time] (did you mean 'step'?)");
}

TEST(TomlKeys, NamesTheArrayEntry) {
  EXPECT_EQ(message("segments = [ { type = \"line\" }, { type = \"arc\", directon = \"cw\" } ]\n"),
            "case.toml: unknown key 'directon' in segment 2 (did you mean 'direction'?)");
  EXPECT_EQ(message("[[entries]]\nvalue = 1\n[[entries]]\nvalu = 2\n"),
            "case.toml: unknown key 'valu' in entry 2 of 'entries' (did you mean 'value'?)");
}

TEST(TomlKeys, PointsAKeyOfAnotherTableThere) {
  EXPECT_EQ(message("end = 1\n"), "case.toml: unknown key 'end' at the top level ('end' belongs in [time])");
  EXPECT_EQ(message("[time]\nspeed = 1\n"),
            "case.toml: unknown key 'speed' in [time] ('speed' belongs at the top level)");
}

TEST(TomlKeys, ReportsTheFirstUnknownKeyInFileOrder) {
  // toml++ keeps keys sorted; the message names the one the reader meets first in the file.
  EXPECT_EQ(message("zzz = 1\naaa = 2\n"), "case.toml: unknown key 'zzz' at the top level");
}

}  // namespace
}  // namespace railmodal::toml_keys
