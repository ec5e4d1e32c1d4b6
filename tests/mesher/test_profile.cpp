// Profile files: the shipped UIC60 against the reference point set, the point-list form, and every
// validation error (each must name the file, the entry and the problem).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "mesher/profile.hpp"

namespace rm = railmodal::mesher;

namespace {

const std::filesystem::path kSource = RAILMODAL_SOURCE_DIR;
const std::filesystem::path kUic60 = kSource / "mesher/profiles/uic60.toml";
const std::filesystem::path kReferenceOutline = "/work/shared/reference/uic60_outline_mm.csv";

// The test shapes are smaller than any rail: check_size = false lets them through the size check.
const std::string kRailHeader = R"(format = "railmodal.rail_profile"
format_version = 1
units = "mm"
)";
const std::string kHeader = kRailHeader + "check_size = false\n";

// A 40 x 20 mm rectangle given as a mirror half, the smallest valid segment profile.
std::string rectangle_half(const std::string& extra_segment_fields = "") {
  return kHeader + R"(symmetry = "mirror"
start = [0, 0]
segments = [
  { type = "line", end = [20, 0] },
  { type = "line", end = [20, 20], corner = true )" +
         extra_segment_fields + R"( },
  { type = "line", end = [0, 20], corner = true },
]
)";
}

// Expects parse_profile to fail with an InputError whose message holds every fragment.
void expect_error(const std::string& text, std::initializer_list<std::string> fragments) {
  try {
    rm::parse_profile(text, "bad.toml");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const railmodal::InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.toml: ", 0), 0u) << msg;
    for (const auto& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

}  // namespace

TEST(Profile, Uic60MatchesTheReferenceTable) {
  const rm::Profile p = rm::load_profile(kUic60);
  EXPECT_TRUE(p.mirror_symmetric);
  ASSERT_EQ(p.half.size(), 20u);
  ASSERT_EQ(p.outline.size(), 40u);
  // DATA.md §2: the outline rebuilt from the table with the nominal radii encloses 7671.6 mm². The file's
  // arcs pass exactly through the table's end points, so their radii differ from the nominal ones by up
  // to 5 µm; over the arcs' lengths that moves the area by at most Σ length·|r − R| = 0.196 mm².
  EXPECT_NEAR(p.area(), 7671.6e-6, 0.2e-6);
  EXPECT_NEAR(p.bottom_z(), 0.0, 1e-12);
  EXPECT_NEAR(p.top_z(), 0.172, 1e-9);
  EXPECT_NEAR(p.crown_top().y(), 0.172, 1e-9);
  EXPECT_EQ(p.crown_top().x(), 0.0);
  // Closed, continuous chain.
  for (size_t i = 0; i < p.outline.size(); ++i)
    EXPECT_EQ(p.outline[i].end, p.outline[(i + 1) % p.outline.size()].start) << i;
}

TEST(Profile, Uic60HoldsTheReferencePointSet) {
  // Every point of the CAD-derived outline lies within 0.01 mm of the segments (DATA.md §2), plus the
  // few µm by which arc centres are moved onto their chords' bisectors.
  const rm::Profile p = rm::load_profile(kUic60);
  std::ifstream in(kReferenceOutline);
  ASSERT_TRUE(in) << kReferenceOutline;
  std::string line;
  std::getline(in, line);  // header
  double worst = 0.0;
  int count = 0;
  while (std::getline(in, line)) {
    double y, z;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf", &y, &z), 2);
    worst = std::max(worst, p.distance_to(rm::Point2(y, z) * 1e-3));
    ++count;
  }
  EXPECT_GT(count, 5000);
  EXPECT_LT(worst, 0.012e-3) << "worst distance " << worst * 1e3 << " mm";
}

TEST(Profile, PointListFromFile) {
  // The reference point set as a measured profile: a full closed polyline (symmetry none).
  const std::string text =
      kHeader + "symmetry = \"none\"\npoints_file = \"" + kReferenceOutline.string() + "\"\n";
  const rm::Profile p = rm::parse_profile(text, "points.toml");
  EXPECT_TRUE(p.from_points);
  EXPECT_EQ(p.outline.size(), 5214u);
  // Shoelace area of the points (computed independently with numpy): 7671.613 mm².
  EXPECT_NEAR(p.area(), 7671.613e-6, 0.001e-6);
  EXPECT_NEAR(p.crown_top().y(), 0.172, 1e-7);
}

TEST(Profile, InlinePointsClockwiseAreReversed) {
  // A unit square given clockwise with a repeated closing point: reversed to counter-clockwise.
  const std::string text =
      kHeader + "symmetry = \"none\"\npoints = [[-5, 0], [-5, 10], [5, 10], [5, 0], [-5, 0]]\n";
  const rm::Profile p = rm::parse_profile(text, "square.toml");
  EXPECT_EQ(p.outline.size(), 4u);
  EXPECT_NEAR(p.area(), 100e-6, 1e-15);
}

TEST(Profile, MirrorHalfGivenTopDownIsReversed) {
  const std::string text = kHeader + R"(symmetry = "mirror"
start = [0, 20]
segments = [
  { type = "line", end = [20, 20] },
  { type = "line", end = [20, 0], corner = true },
  { type = "line", end = [0, 0], corner = true },
]
)";
  const rm::Profile p = rm::parse_profile(text, "rect.toml");
  EXPECT_NEAR(p.area(), 800e-6, 1e-15);
  EXPECT_EQ(p.half.front().start, rm::Point2(0, 0));
}

TEST(Profile, ArcGeometry) {
  // A 20 mm diameter circle as a mirror half: one half-circle arc with an explicit direction.
  const std::string text = kHeader + R"(symmetry = "mirror"
start = [0, 0]
segments = [ { type = "arc", centre = [0, 10], end = [0, 20], direction = "ccw" } ]
)";
  const rm::Profile p = rm::parse_profile(text, "circle.toml");
  EXPECT_NEAR(p.area(), std::numbers::pi * 100e-6, 1e-15);
  EXPECT_NEAR(p.outline[0].length(), std::numbers::pi * 0.01, 1e-15);
  EXPECT_NEAR(p.distance_to(rm::Point2(0.0, 0.011)), 0.009, 1e-15);
  EXPECT_NEAR(p.distance_to(rm::Point2(0.0, 0.025)), 0.005, 1e-15);
}

TEST(Profile, SplitAtCrownTop) {
  // A full (non-mirrored) square whose top edge crosses y = 0 inside a segment.
  const std::string text = kHeader + "symmetry = \"none\"\npoints = [[-5, 0], [5, 0], [5, 10], [-5, 10]]\n";
  const rm::Profile p = rm::parse_profile(text, "square.toml");
  const auto split = rm::split_at_crown_top(p.outline);
  ASSERT_EQ(split.size(), 5u);
  EXPECT_EQ(split[2].end, rm::Point2(0.0, 0.010));
  EXPECT_EQ(split[3].start, rm::Point2(0.0, 0.010));
  // Already a vertex: unchanged.
  EXPECT_EQ(rm::split_at_crown_top(split).size(), 5u);
}

TEST(ProfileErrors, Header) {
  expect_error("format = \"other\"\n", {"format", "railmodal.rail_profile"});
  expect_error("format = \"railmodal.rail_profile\"\nformat_version = 2\n", {"format_version", "must be 1"});
  expect_error("format = \"railmodal.rail_profile\"\nformat_version = 1\nunits = \"inch\"\n", {"units"});
  expect_error(kHeader + "symmetry = \"left\"\n", {"symmetry"});
  expect_error(kHeader + "symmetry = \"none\"\n", {"segments", "exactly one"});
  expect_error(kHeader + "symmetry = \"none\"\npoints = [[0, 0], [1, 0], [0, 1]]\nsegments = []\n",
               {"exactly one"});
  expect_error(kHeader + "tolerance = -1\nsymmetry = \"none\"\n", {"tolerance", "positive"});
  expect_error("format = [\n", {"line 1"});
}

TEST(ProfileErrors, SegmentFields) {
  const std::string mirror = kHeader + "symmetry = \"mirror\"\nstart = [0, 0]\n";
  expect_error(mirror + "segments = [ { type = \"spline\", end = [1, 1] } ]\n", {"segment 1", "type"});
  expect_error(mirror + "segments = [ { type = \"line\" } ]\n", {"segment 1", "'end'"});
  expect_error(mirror + "segments = [ { type = \"line\", end = [1, 2, 3] } ]\n",
               {"segment 1", "two numbers"});
  expect_error(mirror + "segments = [ { type = \"line\", end = [0, 0] } ]\n", {"segment 1", "zero length"});
  expect_error(mirror + "segments = [ { type = \"arc\", end = [0, 20] } ]\n",
               {"segment 1 (arc)", "'centre'"});
  expect_error(kHeader + "symmetry = \"mirror\"\nsegments = [ { type = \"line\", end = [1, 1] } ]\n",
               {"start"});
}

// A value of the wrong TOML type: the message names the key, the expected and the found type.
TEST(ProfileErrors, WrongTypeSaysWhatWasFound) {
  expect_error("format = \"railmodal.rail_profile\"\nformat_version = 1\nunits = 1\n",
               {"units", "must be a string", "found integer 1"});
  expect_error("format = \"railmodal.rail_profile\"\nformat_version = \"1\"\n",
               {"format_version", "must be 1 (an integer)", "found string '1'"});
  expect_error(kHeader + "tolerance = \"small\"\nsymmetry = \"none\"\n",
               {"tolerance", "positive number", "found string 'small'"});
  const std::string mirror = kHeader + "symmetry = \"mirror\"\nstart = [0, 0]\n";
  expect_error(mirror + "segments = [ { type = 2, end = [1, 1] } ]\n",
               {"segment 1", "'type' must be a string", "found integer 2"});
  expect_error(mirror + "segments = [ { type = \"line\", end = [1, \"z\"] } ]\n",
               {"segment 1", "'end'", "found string 'z'"});
  expect_error(mirror + "segments = [ { type = \"line\", end = 5 } ]\n",
               {"segment 1", "'end'", "found integer 5"});
  expect_error(mirror + "segments = [ { type = \"line\", end = [20, 0], corner = \"yes\" } ]\n",
               {"'corner'", "boolean", "found string 'yes'"});
}

TEST(ProfileErrors, ArcRadius) {
  const std::string mirror = kHeader + "symmetry = \"mirror\"\nstart = [0, 0]\n";
  // End 0.05 mm farther from the centre than the start (tolerance 0.01 mm).
  expect_error(
      mirror + "segments = [ { type = \"arc\", centre = [0, 10], end = [0, 20.05], direction = \"ccw\" } ]\n",
      {"segment 1 (arc)", "different distances", "10", "10.05"});
  expect_error(mirror +
                   "segments = [ { type = \"arc\", centre = [0, 10], radius = 11, end = [0, 20], direction = "
                   "\"ccw\" } ]\n",
               {"segment 1 (arc)", "radius 11"});
  expect_error(mirror + "segments = [ { type = \"arc\", centre = [0, 10], end = [0, 20] } ]\n",
               {"segment 1 (arc)", "half circle", "direction"});
  expect_error(
      mirror + "segments = [ { type = \"arc\", centre = [0, 10], end = [0, 20], direction = \"up\" } ]\n",
      {"segment 1 (arc)", "direction"});
}

TEST(ProfileErrors, Tangency) {
  // Without corner = true the rectangle's corners are kinks.
  const std::string text = kHeader + R"(symmetry = "mirror"
start = [0, 0]
segments = [
  { type = "line", end = [20, 0] },
  { type = "line", end = [20, 20] },
  { type = "line", end = [0, 20], corner = true },
]
)";
  expect_error(text, {"segment 2 (line)", "segment 1", "kink of 90", "corner = true"});
  EXPECT_NO_THROW(rm::parse_profile(rectangle_half(), "ok.toml"));
}

TEST(ProfileErrors, MirrorAxis) {
  const std::string off_axis = kHeader + R"(symmetry = "mirror"
start = [1, 0]
segments = [ { type = "line", end = [20, 0] }, { type = "line", end = [0, 20], corner = true } ]
)";
  expect_error(off_axis, {"start", "axis y = 0"});
  const std::string end_off = kHeader + R"(symmetry = "mirror"
start = [0, 0]
segments = [ { type = "line", end = [20, 0] }, { type = "line", end = [20, 20], corner = true },
             { type = "line", end = [3, 20], corner = true } ]
)";
  expect_error(end_off, {"segment 3 (line)", "end on the axis"});
  const std::string crossing = kHeader + R"(symmetry = "mirror"
start = [0, 0]
segments = [ { type = "line", end = [20, 0] }, { type = "line", end = [-5, 10], corner = true },
             { type = "line", end = [0, 20], corner = true } ]
)";
  expect_error(crossing, {"segment 2 (line)", "y < 0"});
  const std::string slanted = kHeader + R"(symmetry = "mirror"
start = [0, 0]
segments = [ { type = "line", end = [20, 0] }, { type = "line", end = [20, 10], corner = true },
             { type = "line", end = [0, 20], corner = true } ]
)";
  expect_error(slanted, {"segment 3 (line)", "meets the axis y = 0 at an angle"});
}

TEST(ProfileErrors, ClosureAndSelfIntersection) {
  const std::string open = kHeader + R"(symmetry = "none"
start = [0, 0]
segments = [ { type = "line", end = [20, 0] }, { type = "line", end = [20, 20], corner = true },
             { type = "line", end = [0, 20], corner = true }, { type = "line", end = [0, 0.5], corner = true } ]
)";
  expect_error(open, {"segment 4 (line)", "not closed", "0.5"});
  // A bow tie: the third point list edge crosses the first.
  expect_error(kHeader + "symmetry = \"none\"\npoints = [[0, 0], [10, 0], [0, 10], [10, 10]]\n",
               {"crosses or touches itself"});
  expect_error(kHeader + "symmetry = \"none\"\npoints = [[0, 0], [10, 0], [10, 0.001], [0, 10]]\n",
               {"point 3", "repeats the previous point"});
  expect_error(kHeader + "symmetry = \"none\"\npoints = [[0, 0], [10, 0]]\n", {"at least 3 points"});
  expect_error(kHeader + "symmetry = \"none\"\npoints_file = \"/nonexistent/p.csv\"\n",
               {"points_file", "cannot open"});
}

// A misspelt optional key would be ignored and its default used (an arc's `direction` the shorter way
// round, the default tolerance): every unknown key is refused, naming the file, the entry and the key meant.
TEST(ProfileErrors, UnknownKeys) {
  const std::string mirror = kHeader + "symmetry = \"mirror\"\nstart = [0, 0]\n";
  expect_error(mirror +
                   "segments = [ { type = \"line\", end = [20, 0] },\n"
                   "  { type = \"arc\", centre = [0, 0], end = [0, 20], directon = \"cw\" } ]\n",
               {"unknown key 'directon' in segment 2 (did you mean 'direction'?)"});
  expect_error(kHeader + "tolerence = 0.02\nsymmetry = \"none\"\npoints = [[0, 0], [10, 0], [0, 10]]\n",
               {"unknown key 'tolerence' at the top level (did you mean 'tolerance'?)"});
  expect_error(kHeader + "symmetry = \"none\"\npoints = [[0, 0], [10, 0], [0, 10]]\nsmoothing = 2\n",
               {"unknown key 'smoothing' at the top level"});
  // Keys of the other segment type or outline form would be ignored as silently.
  expect_error(mirror + "segments = [ { type = \"line\", end = [20, 0], radius = 3 } ]\n",
               {"segment 1 (line)", "'radius' is for arcs only"});
  expect_error(kHeader + "symmetry = \"none\"\nstart = [0, 0]\npoints = [[0, 0], [10, 0], [0, 10]]\n",
               {"start", "for 'segments' only"});
}

// A profile in units = "m" whose numbers are millimetres would mesh a rail 172 m tall; one in "mm" whose
// numbers are metres a rail 0.15 mm tall. Both are refused, naming the unit meant.
TEST(ProfileErrors, SizeOutsideThatOfARail) {
  std::ifstream in(kUic60);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t units = text.find("units = \"mm\"");
  ASSERT_NE(units, std::string::npos);
  text.replace(units, 12, "units = \"m\"");
  expect_error(text, {"the section is 172 m tall in units = \"m\"; its coordinates look like millimetres "
                      "(units = \"mm\")"});
  const std::string metres_as_mm =
      kRailHeader + "symmetry = \"none\"\npoints = [[-0.07, 0], [0.07, 0], [0.07, 0.15], [-0.07, 0.15]]\n";
  expect_error(metres_as_mm, {"the section is 0.15 mm tall in units = \"mm\"; its coordinates look like "
                              "metres (units = \"m\")"});
  // Neither unit makes a rail of a 2 mm high bar: the message gives the range and the override.
  const std::string bar = kRailHeader + "symmetry = \"none\"\npoints = [[-5, 0], [5, 0], [5, 2], [-5, 2]]\n";
  expect_error(bar, {"2 mm tall", "outside the 50–400 mm of a rail section", "check_size = false"});
  EXPECT_NO_THROW(
      rm::parse_profile(kRailHeader + "check_size = false\n" + bar.substr(kRailHeader.size()), "bar.toml"));
  expect_error(kRailHeader + "check_size = \"no\"\n" + bar.substr(kRailHeader.size()),
               {"check_size", "true or false"});
}
