// Every diagnostic of the config reader (firmware/config/config.cpp) and of the validation
// (validate.cpp), table-driven: a bad TOML snippet is written to a scratch folder, read, and the
// one diagnostic it gives must be exactly "line:column: message" at the value at fault.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "firmware/config/config.hpp"
#include "firmware/config/handle_regions.hpp"
#include "firmware/config/validate.hpp"
#include "firmware/core/error.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "tests/config/config_test_support.hpp"

namespace mimic::config {
namespace {

namespace fs = std::filesystem;

struct Case {
  const char* name;
  const char* toml;
  const char* expected;  // "line:column: message" per diagnostic, in order, joined by "\n"
                         // (line 0: the file itself, "0:0: message")
};

// Every diagnostic as "line:column: message", one per line; they must all name `file`.
std::string diagnostics_in(const Diagnostics& d, const fs::path& file) {
  std::string out;
  for (const auto& item : d.items) {
    if (!out.empty()) out += "\n";
    if (item.where.file != fs::absolute(file).lexically_normal().string())
      out += "(in " + item.where.file + ") ";
    out += fmt::format("{}:{}: {}", item.where.line, item.where.column, item.message);
  }
  return out;
}

LoadOptions options() {
  LoadOptions o;
  o.variables["MIMIC_SAMPLES"] = "/samples";
  o.variables["MIMIC_CACHE"] = "/cache";
  return o;
}

const char* kCharacterHead = "name = \"blob\"\nmesh = \"blob.off\"\ncache = \"blob.cache\"\n";
const char* kHandle = "[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n";
const std::string kJoints =
    "HipCenter, Spine, ShoulderCenter, Head, ShoulderLeft, ElbowLeft, WristLeft, HandLeft, "
    "ShoulderRight, ElbowRight, WristRight, HandRight, HipLeft, KneeLeft, AnkleLeft, FootLeft, "
    "HipRight, KneeRight, AnkleRight, FootRight";

// ---- character files: kCharacterHead (3 lines) + the snippet, unless the snippet says all --

class CharacterErrors : public ::testing::TestWithParam<Case> {};

TEST_P(CharacterErrors, ReportsTheValueAtFault) {
  const fs::path dir = test::scratch_dir();
  const std::string text = std::string(GetParam().toml);
  const bool whole = text.rfind("#whole\n", 0) == 0;
  const fs::path file = test::write_text(dir / "blob.toml", whole ? text : kCharacterHead + text);
  Diagnostics d;
  read_character(file, options(), d);
  std::string expected = GetParam().expected;
  if (expected.find("{joints}") != std::string::npos)
    expected.replace(expected.find("{joints}"), 8, kJoints);
  EXPECT_EQ(diagnostics_in(d, file), expected);
}

const Case kCharacterCases[] = {
    {"Unknown",
     "#whole\nname = \"blob\"\nmesh = \"m.off\"\ncache = \"c\"\nmsh = 1\n[[handle]]\n"
     "name = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "5:7: unknown key 'msh' in a character file (expected one of: name, mesh, cache, color, "
     "presets, display, handle)"},
    {"Syntax", "#whole\nname = \"blob\nmesh = 1\n",
     "2:13: TOML syntax error: Error while parsing string: unescaped control characters other "
     "than TAB (U+0009) are explicitly prohibited"},
    {"NoName",
     "#whole\nmesh = \"m.off\"\ncache = \"c\"\n[[handle]]\nname = \"a\"\n"
     "center = [0, 0, 0]\nradius = 1\n",
     "1:1: a character file needs 'name' (a string)"},
    {"NameNotString",
     "#whole\nname = 3\nmesh = \"m.off\"\ncache = \"c\"\n[[handle]]\n"
     "name = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "2:8: 'name' must be a string"},
    {"NoMesh",
     "#whole\nname = \"blob\"\ncache = \"c\"\n[[handle]]\nname = \"a\"\n"
     "center = [0, 0, 0]\nradius = 1\n",
     "1:1: a character file needs 'mesh' (a path)"},
    {"EmptyPath",
     "#whole\nname = \"blob\"\nmesh = \"\"\ncache = \"c\"\n[[handle]]\nname = \"a\"\n"
     "center = [0, 0, 0]\nradius = 1\n",
     "3:8: 'mesh' must be a non-empty path string"},
    {"UnknownVariable",
     "#whole\nname = \"blob\"\nmesh = \"${SAMPLES}/m.off\"\ncache = \"c\"\n"
     "[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "3:8: 'mesh': unknown variable ${SAMPLES} (expected one of: MIMIC_CACHE, MIMIC_SAMPLES)"},
    {"Unterminated",
     "#whole\nname = \"blob\"\nmesh = \"${MIMIC_SAMPLES/m.off\"\ncache = \"c\"\n"
     "[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "3:8: 'mesh': unterminated '${' in \"${MIMIC_SAMPLES/m.off\""},
    {"NoHandle", "#whole\nname = \"blob\"\nmesh = \"m.off\"\ncache = \"c\"\n",
     "0:0: a character needs at least one [[handle]] (name + region)"},
    {"ColorRange",
     "color = [0.5, 2, 0.5]\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "4:15: 'color' is 2 (expected a number in [0, 1])"},
    {"ColorShape", "color = [0.5, 0.5]\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "4:9: 'color' must be an array of 3 numbers [x, y, z]"},
    {"ColorType",
     "color = [0.5, \"red\", 0.5]\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\n"
     "radius = 1\n",
     "4:15: 'color' must be a number in [0, 1]"},
    {"PresetsNotArray",
     "presets = \"p.toml\"\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\n"
     "radius = 1\n",
     "4:11: 'presets' must be an array of strings"},
    {"PresetsEntry",
     "presets = [\"p.toml\", 3]\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\n"
     "radius = 1\n",
     "4:22: each entry of 'presets' must be a string"},
    {"DisplayNotTable", "display = 3\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "4:11: 'display' must be a table [display]"},
    {"DisplayUp",
     "[display]\nup = \"up\"\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "5:6: 'up' must be one of +x -x +y -y +z -z"},
    {"DisplayFacing",
     "[display]\nfacing = \"z\"\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\n"
     "radius = 1\n",
     "5:10: 'facing' must be one of +x -x +y -y +z -z"},
    {"DisplayParallel",
     "[display]\nup = \"+y\"\nfacing = \"-y\"\n[[handle]]\nname = \"a\"\n"
     "center = [0, 0, 0]\nradius = 1\n",
     "6:10: 'facing' (-y) must be perpendicular to 'up' (+y)"},
    {"DisplayYaw",
     "[display]\nyaw = 400\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n",
     "5:7: 'yaw' is 400 (expected a number in [-360, 360])"},
    {"DisplayMargin",
     "[display]\nmargin = 0.5\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\n"
     "radius = 1\n",
     "5:10: 'margin' is 0.5 (expected a number in [0, 0.45])"},
    {"DisplayZoomType",
     "[display]\nzoom = \"big\"\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\n"
     "radius = 1\n",
     "5:8: 'zoom' must be a number in [0.1, 10]"},
    {"DisplayUnknown",
     "[display]\nroll = 3\n[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\n"
     "radius = 1\n",
     "5:8: unknown key 'roll' in [display] (expected one of: up, facing, yaw, margin, zoom)"},
    {"HandleNotTables", "handle = 3\n",
     "4:10: 'handle' must be an array of tables [[handle]]\n"
     "0:0: a character needs at least one [[handle]] (name + region)"},
    {"HandleEntry", "handle = [3]\n",
     "4:11: each 'handle' entry must be a table [[handle]]\n"
     "0:0: a character needs at least one [[handle]] (name + region)"},
    {"HandleNoName", "[[handle]]\ncenter = [0, 0, 0]\nradius = 1\n",
     "4:1: [[handle]] needs 'name' (a string)"},
    {"HandleTwice",
     "[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\n"
     "[[handle]]\nname = \"a\"\ncenter = [1, 0, 0]\nradius = 1\n",
     "9:8: handle 'a' is defined twice"},
    {"HandleBoth", "[[handle]]\nname = \"a\"\nvertices = \"a.txt\"\ncenter = [0, 0, 0]\n",
     "4:1: handle 'a': give either 'vertices' or a region ('center' + 'radius', or 'auto' + "
     "'radius'), not both"},
    {"HandleNoRegion", "[[handle]]\nname = \"a\"\nradius = 1\n",
     "4:1: handle 'a' needs 'center' = [x, y, z] and 'radius' (or 'vertices' = \"file\", or "
     "'auto' = true)"},
    {"HandleNoRadius", "[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\n",
     "4:1: handle 'a' needs 'radius' (a number)"},
    {"HandleRadiusZero", "[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 0\n",
     "7:10: 'radius' is 0 (expected a number in [1e-09, 1000000000])"},
    {"HandleCenterShape", "[[handle]]\nname = \"a\"\ncenter = 1\nradius = 1\n",
     "6:10: 'center' must be an array of 3 numbers [x, y, z]"},
    {"HandleRankNoAuto", "[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\nrank = 1\n",
     "8:8: 'rank' is only meaningful with 'auto' = true"},
    {"HandleRankRange", "[[handle]]\nname = \"a\"\nauto = true\nradius = 1\nrank = 64\n",
     "8:8: 'rank' is 64 (expected an integer in [0, 63])"},
    {"HandleRankType", "[[handle]]\nname = \"a\"\nauto = true\nradius = 1\nrank = 1.5\n",
     "8:8: 'rank' must be an integer in [0, 63]"},
    {"HandleAnchorType", "[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 1\nanchor = 1\n",
     "8:10: 'anchor' must be true or false"},
    {"HandleAutoType", "[[handle]]\nname = \"a\"\nauto = \"yes\"\nradius = 1\n",
     "6:8: 'auto' must be true or false\n"
     "4:1: handle 'a' needs 'center' = [x, y, z] and 'radius' (or 'vertices' = \"file\", or "
     "'auto' = true)"},
    {"HandleUnknown",
     "[[handle]]\nname = \"a\"\ncentre = [0, 0, 0]\ncenter = [0, 0, 0]\n"
     "radius = 1\n",
     "6:10: unknown key 'centre' in [[handle]] (expected one of: name, center, radius, vertices, "
     "auto, rank, anchor)"},
};

INSTANTIATE_TEST_SUITE_P(Reader, CharacterErrors, ::testing::ValuesIn(kCharacterCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(CharacterErrors, MissingFile) {
  const fs::path dir = test::scratch_dir();
  Diagnostics d;
  read_character(dir / "none.toml", options(), d);
  EXPECT_EQ(diagnostics_in(d, dir / "none.toml"),
            "0:0: cannot read the file: no such file (expected an existing TOML file)");
  EXPECT_THROW(load_character(dir / "none.toml", options()), Error);
}

// ---- preset files, against a character with handles left, right (free) and top (anchor) ----

const char* kCharacter =
    "name = \"blob\"\nmesh = \"blob.off\"\ncache = \"blob.cache\"\n"
    "[[handle]]\nname = \"left\"\ncenter = [-3, 0, 0]\nradius = 0.5\n"
    "[[handle]]\nname = \"right\"\ncenter = [3, 0, 0]\nradius = 0.5\n"
    "[[handle]]\nname = \"top\"\ncenter = [0, 1, 0]\nradius = 0.3\nanchor = true\n";
const char* kMap = "[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n";  // 3 lines

class PresetErrors : public ::testing::TestWithParam<Case> {};

TEST_P(PresetErrors, ReportsTheValueAtFault) {
  const fs::path dir = test::scratch_dir();
  Diagnostics cd;
  const Character c =
      read_character(test::write_text(dir / "blob.toml", kCharacter), options(), cd);
  ASSERT_TRUE(cd.ok()) << cd.str();
  const fs::path file = test::write_text(dir / "p.toml", GetParam().toml);
  Diagnostics d;
  read_preset(file, c, options(), d);
  std::string expected = GetParam().expected;
  if (expected.find("{joints}") != std::string::npos)
    expected.replace(expected.find("{joints}"), 8, kJoints);
  EXPECT_EQ(diagnostics_in(d, file), expected);
}

const Case kPresetCases[] = {
    {"NoMap", "name = \"p\"\n", "0:0: a preset needs at least one [[map]] (handle <- joint)"},
    {"Unknown", "mirrored = true\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:12: unknown key 'mirrored' in a preset file (expected one of: name, description, mirror, "
     "reference, gain, box_margin, rest_seconds, filter, map, anchors)"},
    {"MirrorType", "mirror = \"yes\"\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:10: 'mirror' must be true or false"},
    {"Reference", "reference = \"Hips\"\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:13: 'reference': \"Hips\" is not a Kinect joint (expected one of: {joints})"},
    {"Gain", "gain = -1\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:8: 'gain' is -1 (expected a number in [0, 20])"},
    {"BoxMargin", "box_margin = 6\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:14: 'box_margin' is 6 (expected a number in [0, 5])"},
    {"RestSeconds", "rest_seconds = 0\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:16: 'rest_seconds' is 0 (expected a number in [0.05, 10])"},
    {"FilterBeta", "[filter]\nbeta = 0\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "2:8: 'beta' is 0 (expected a number in [0.001, 1])"},
    {"FilterGamma", "[filter]\ngamma = 1.5\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "2:9: 'gamma' is 1.5 (expected a number in [0, 1])"},
    {"FilterJitter",
     "[filter]\njitter_radius = -1\n[[map]]\nhandle = \"left\"\n"
     "joint = \"HandLeft\"\n",
     "2:17: 'jitter_radius' is -1 (expected a number in [0, 500])"},
    {"FilterDeviation",
     "[filter]\nmax_deviation = \"far\"\n[[map]]\nhandle = \"left\"\n"
     "joint = \"HandLeft\"\n",
     "2:17: 'max_deviation' must be a number in [0, 2000]"},
    {"FilterUnknown", "[filter]\nalpha = 0.5\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "2:9: unknown key 'alpha' in [filter] (expected one of: beta, gamma, prediction, "
     "jitter_radius, max_deviation, reacquire_seconds)"},
    {"FilterNotTable", "filter = 1\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:10: 'filter' must be a table [filter]"},
    {"MapNoHandle", "[[map]]\njoint = \"HandLeft\"\n", "1:1: [[map]] needs 'handle' (a string)"},
    {"MapBadHandle", "[[map]]\nhandle = \"tail\"\njoint = \"HandLeft\"\n",
     "2:10: 'tail' is not a handle of character 'blob' (expected one of: left, right, top)"},
    {"MapAnchor", "[[map]]\nhandle = \"top\"\njoint = \"Head\"\n",
     "2:10: handle 'top' is a fixed anchor of 'blob'; it cannot follow a joint"},
    {"MapTwice",
     "[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n"
     "[[map]]\nhandle = \"left\"\njoint = \"HandRight\"\n",
     "5:10: handle 'left' is mapped twice (list several joints in 'joints' instead)"},
    {"MapNoJoint", "[[map]]\nhandle = \"left\"\n",
     "1:1: [[map]] needs exactly one of 'joint' = \"Name\" or 'joints' = [\"A\", \"B\"]"},
    {"MapBothJoints", "[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\njoints = [\"Head\"]\n",
     "1:1: [[map]] needs exactly one of 'joint' = \"Name\" or 'joints' = [\"A\", \"B\"]"},
    {"MapBadJoint", "[[map]]\nhandle = \"left\"\njoint = \"LeftHand\"\n",
     "3:9: 'joint': \"LeftHand\" is not a Kinect joint (expected one of: {joints})"},
    {"MapJointType", "[[map]]\nhandle = \"left\"\njoint = 7\n",
     "3:9: 'joint': this value is not a Kinect joint (expected one of: {joints})"},
    {"MapBadJoints", "[[map]]\nhandle = \"left\"\njoints = [\"HandLeft\", \"Tail\"]\n",
     "3:23: 'joints': \"Tail\" is not a Kinect joint (expected one of: {joints})"},
    {"MapEmptyJoints", "[[map]]\nhandle = \"left\"\njoints = []\n",
     "3:10: 'joints' must be a non-empty array of joint names"},
    {"MapAxes", "[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\naxes = \"xw\"\n",
     "4:8: 'axes' is \"xw\" (expected a subset of \"xyz\", e.g. \"xy\", or \"-\")"},
    {"MapAxesRepeat", "[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\naxes = \"xx\"\n",
     "4:8: 'axes' is \"xx\" (expected a subset of \"xyz\", e.g. \"xy\", or \"-\")"},
    {"MapScale", "[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\nscale = 11\n",
     "4:9: 'scale' is 11 (expected a number in [-10, 10])"},
    {"MapScaleVector", "[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\nscale = [1, 2]\n",
     "4:9: 'scale' must be an array of 3 numbers [x, y, z]"},
    {"MapUnknown", "[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\nmask = \"xy\"\n",
     "4:8: unknown key 'mask' in [[map]] (expected one of: handle, joint, joints, axes, scale)"},
    {"AnchorUnknown", "anchors = [\"tail\"]\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:12: 'tail' is not a handle of character 'blob' (anchors name handles to hold still)"},
    {"AnchorMapped", "anchors = [\"left\"]\n[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\n",
     "1:12: handle 'left' is both mapped and anchored (expected one or the other)"},
};

INSTANTIATE_TEST_SUITE_P(Reader, PresetErrors, ::testing::ValuesIn(kPresetCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// ---- appliance files: the character above (with a preset "p") beside them ------------------

class ApplianceErrors : public ::testing::TestWithParam<Case> {};

TEST_P(ApplianceErrors, ReportsTheValueAtFault) {
  const fs::path dir = test::scratch_dir();
  test::write_text(dir / "blob.toml", std::string("presets = [\"p.toml\"]\n") + kCharacter);
  test::write_text(dir / "p.toml", std::string("name = \"p\"\n") + kMap);
  const fs::path file = test::write_text(dir / "mimic.toml", GetParam().toml);
  Diagnostics d;
  read_appliance(file, options(), d);
  EXPECT_EQ(diagnostics_in(d, file), GetParam().expected);
}

#define CHARACTER "[[character]]\nfile = \"blob.toml\"\n"  // 2 lines

const Case kApplianceCases[] = {
    {"NoCharacter", "solver = \"paper\"\n",
     "0:0: the appliance needs at least one [[character]] (file + presets)"},
    {"Solver", "solver = \"fast\"\n" CHARACTER,
     "1:10: 'solver' is \"fast\" (expected \"paper\" or \"arap\")"},
    {"Iterations", "solver_iterations = 0\n" CHARACTER,
     "1:21: 'solver_iterations' is 0 (expected an integer in [1, 100])"},
    {"Unknown", "solvers = 1\n" CHARACTER,
     "1:11: unknown key 'solvers' in the appliance file (expected one of: solver, "
     "solver_iterations, display, kinect, tracking, logging, buttons, character)"},
    {"Backend", CHARACTER "[display]\nbackend = \"x11\"\n",
     "4:11: 'backend' is \"x11\" (expected \"kms\" or \"surfaceless\")"},
    {"Width", CHARACTER "[display]\nwidth = 10\n",
     "4:9: 'width' is 10 (expected an integer in [64, 8192])"},
    {"Fps", CHARACTER "[display]\nfps = 29.97\n", "4:7: 'fps' must be an integer in [1, 240]"},
    {"Source", CHARACTER "[kinect]\nsource = \"usb\"\n",
     "4:10: 'source' is \"usb\" (expected \"device\" or \"replay\")"},
    {"ReplayMissing", CHARACTER "[kinect]\nsource = \"replay\"\n",
     "3:1: [kinect] with source = \"replay\" needs 'replay' (a path)"},
    {"Tilt", CHARACTER "[kinect]\ntilt = 30\n",
     "4:8: 'tilt' is 30 (expected a number in [-27, 27])"},
    {"Level", CHARACTER "[logging]\nlevel = \"verbose\"\n",
     "4:9: 'level' is \"verbose\" (expected debug, info, warn or error)"},
    {"Journald", CHARACTER "[logging]\njournald = \"no\"\n",
     "4:12: 'journald' must be true or false"},
    {"Debounce", CHARACTER "[buttons]\ndebounce_ms = 5000\n",
     "4:15: 'debounce_ms' is 5000 (expected an integer in [0, 1000])"},
    {"LongPress", CHARACTER "[buttons]\nlong_press_ms = 50\n",
     "4:17: 'long_press_ms' is 50 (expected an integer in [100, 10000])"},
    {"ButtonNoLine", CHARACTER "[[buttons.button]]\naction = \"reset\"\n",
     "3:1: [[buttons.button]] needs 'line' (an integer)"},
    {"ButtonNoAction", CHARACTER "[[buttons.button]]\nline = 3\n",
     "3:1: [[buttons.button]] needs 'action'"},
    {"ButtonAction", CHARACTER "[[buttons.button]]\nline = 3\naction = \"jump\"\n",
     "5:10: 'action' is \"jump\" (expected next_character, previous_character, next_preset, "
     "previous_preset, reset, installer_view or none)"},
    {"ButtonLongAction",
     CHARACTER "[[buttons.button]]\nline = 3\naction = \"reset\"\n"
               "long_action = \"hold\"\n",
     "6:15: 'long_action' is \"hold\" (expected next_character, previous_character, next_preset, "
     "previous_preset, reset, installer_view or none)"},
    {"ButtonLineTwice",
     CHARACTER "[[buttons.button]]\nline = 3\naction = \"reset\"\n"
               "[[buttons.button]]\nline = 3\naction = \"next_preset\"\n",
     "7:8: line 3 is used by two buttons"},
    {"ButtonLineRange", CHARACTER "[[buttons.button]]\nline = 2000\naction = \"reset\"\n",
     "4:8: 'line' is 2000 (expected an integer in [0, 1023])"},
    {"Bias", CHARACTER "[buttons]\nbias = \"up\"\n",
     "4:8: 'bias' is \"up\" (expected pull_up, pull_down, disable or as_is)"},
    {"Chip", CHARACTER "[buttons]\nchip = \"\"\n",
     "4:8: 'chip' must name a GPIO chip (e.g. \"gpiochip0\", a path under /dev, a label or a "
     "number)"},
    {"LedLine", CHARACTER "[buttons]\nled_line = 1024\n",
     "4:12: 'led_line' is 1024 (expected an integer in [0, 1023])"},
    {"LedIsAButton",
     CHARACTER "[buttons]\nled_line = 3\n[[buttons.button]]\nline = 3\naction = \"reset\"\n",
     "6:8: line 3 is the LED's (led_line) and cannot be a button too"},
    {"ChordNoLines", CHARACTER "[[buttons.chord]]\naction = \"installer_view\"\n",
     "3:1: [[buttons.chord]] needs 'lines' (the lines of 2 or more buttons)"},
    {"ChordOneLine",
     CHARACTER "[[buttons.button]]\nline = 3\naction = \"reset\"\n"
               "[[buttons.chord]]\nlines = [3]\naction = \"installer_view\"\n",
     "7:9: 'lines' must be an array of 2 or more button lines"},
    {"ChordNotAButton",
     CHARACTER "[[buttons.button]]\nline = 3\naction = \"reset\"\n"
               "[[buttons.chord]]\nlines = [3, 4]\naction = \"installer_view\"\n",
     "7:13: line 4 is not a button's (expected the line of a [[buttons.button]]; give it action "
     "= \"none\" if it only serves in chords)"},
    {"ChordTwiceTheLine",
     CHARACTER "[[buttons.button]]\nline = 3\naction = \"reset\"\n"
               "[[buttons.chord]]\nlines = [3, 3]\naction = \"installer_view\"\n",
     "7:13: line 3 is listed twice in this chord"},
    {"ChordNoAction",
     CHARACTER "[[buttons.button]]\nline = 3\naction = \"reset\"\n"
               "[[buttons.button]]\nline = 4\naction = \"none\"\n"
               "[[buttons.chord]]\nlines = [3, 4]\n",
     "9:1: [[buttons.chord]] needs 'action'"},
    {"ChordSameLines",
     CHARACTER "[[buttons.button]]\nline = 3\naction = \"reset\"\n"
               "[[buttons.button]]\nline = 4\naction = \"none\"\n"
               "[[buttons.chord]]\nlines = [3, 4]\naction = \"installer_view\"\n"
               "[[buttons.chord]]\nlines = [4, 3]\naction = \"reset\"\n",
     "12:1: this chord's lines are already another chord's"},
    {"FramesDirNeedsSurfaceless", CHARACTER "[display]\nframes_dir = \"frames\"\n",
     "4:14: 'frames_dir' needs backend = \"surfaceless\" (frames are read back from the "
     "offscreen surface)"},
    {"Samples", CHARACTER "[display]\nsamples = 32\n",
     "4:11: 'samples' is 32 (expected an integer in [0, 16])"},
    {"FramesEvery", CHARACTER "[display]\nframes_every = 0\n",
     "4:16: 'frames_every' is 0 (expected an integer in [1, 1000])"},
    {"Hint", CHARACTER "[display]\nhint = 1\n", "4:8: 'hint' must be true or false"},
    {"PlayAreaX", CHARACTER "[tracking]\nx_min = 1\nx_max = 0\n",
     "3:1: the play area's x_min (1) must be below x_max (0) (metres across the floor)"},
    {"PlayAreaZ", CHARACTER "[tracking]\nz_max = 0.5\n",
     "3:1: the play area's z_min (0.8) must be below z_max (0.5) (metres away from the sensor)"},
    {"PlayAreaRange", CHARACTER "[tracking]\nz_min = -1\n",
     "4:9: 'z_min' is -1 (expected a number in [0, 10])"},
    {"TrackingUnknown", CHARACTER "[tracking]\nx_mn = 1\n",
     "4:8: unknown key 'x_mn' in [tracking] (expected one of: x_min, x_max, z_min, z_max, model)"},
    {"CharacterNoFile", "[[character]]\npresets = [\"p\"]\n",
     "1:1: [[character]] needs 'file' (a path)\n"
     "0:0: the appliance needs at least one [[character]] (file + presets)"},
    {"CharacterTwice", CHARACTER CHARACTER, "3:1: character 'blob' is listed twice"},
    {"CharacterPreset", "[[character]]\nfile = \"blob.toml\"\npresets = [\"p\", \"q\"]\n",
     "3:17: character 'blob' has no preset 'q' (expected one of: p)"},
    {"CharacterNoPresets", "[[character]]\nfile = \"blob.toml\"\npresets = []\n",
     "1:1: character 'blob' has no presets (its file lists them in 'presets')"},
    {"CharacterUnknown", "[[character]]\nfile = \"blob.toml\"\npreset = [\"p\"]\n",
     "3:10: unknown key 'preset' in [[character]] (expected one of: file, presets)"},
};
#undef CHARACTER

INSTANTIATE_TEST_SUITE_P(Reader, ApplianceErrors, ::testing::ValuesIn(kApplianceCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(ApplianceErrors, CharacterProblemsNameTheCharacterFile) {
  const fs::path dir = test::scratch_dir();
  test::write_text(dir / "blob.toml", "name = \"blob\"\nmesh = \"m.off\"\ncache = \"c\"\n");
  const fs::path file =
      test::write_text(dir / "mimic.toml", "[[character]]\nfile = \"blob.toml\"\n");
  Diagnostics d;
  read_appliance(file, options(), d);
  ASSERT_EQ(d.items.size(), 2u) << d.str();
  EXPECT_EQ(d.items[0].where.str(), (dir / "blob.toml").string());
  EXPECT_EQ(d.items[0].message, "a character needs at least one [[handle]] (name + region)");
  EXPECT_EQ(d.items[1].where.str(), (dir / "mimic.toml").string() + ":1:1");
  EXPECT_EQ(d.items[1].message,
            "character 'blob' has no presets (its file lists them in 'presets')");
  try {
    load_appliance(file, options());
    ADD_FAILURE() << "load_appliance accepted a broken appliance";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), d.str().substr(0, d.str().size() - 1));
  }
}

TEST(Appliance, ReadsTheKioskKeys) {
  const fs::path dir = test::scratch_dir();
  test::write_text(dir / "blob.toml", std::string("presets = [\"p.toml\"]\n") + kCharacter);
  test::write_text(dir / "p.toml", std::string("name = \"p\"\n") + kMap);
  const fs::path file = test::write_text(
      dir / "mimic.toml",
      "[[character]]\nfile = \"blob.toml\"\n"
      "[display]\nbackend = \"surfaceless\"\nsamples = 0\nhint = false\ninstaller_view = true\n"
      "frames_dir = \"frames\"\nframes_every = 3\n"
      "[tracking]\nx_min = -0.5\nx_max = 0.7\nz_min = 1\nz_max = 3\nmodel = \"forest.bin\"\n"
      "[buttons]\nchip = \"/dev/gpiochip1\"\nactive_low = false\nbias = \"pull_down\"\n"
      "led_line = 18\nled_active_low = true\n"
      "[[buttons.button]]\nline = 17\naction = \"next_character\"\n"
      "[[buttons.button]]\nline = 27\naction = \"none\"\n"
      "[[buttons.chord]]\nlines = [17, 27]\naction = \"installer_view\"\n");
  Diagnostics d;
  const Appliance a = read_appliance(file, options(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_EQ(a.display.samples, 0);
  EXPECT_FALSE(a.display.hint);
  EXPECT_TRUE(a.display.installer_view);
  EXPECT_EQ(a.display.frames_dir, dir / "frames");
  EXPECT_EQ(a.display.frames_every, 3);
  EXPECT_EQ(a.tracking.x_min, -0.5);
  EXPECT_EQ(a.tracking.x_max, 0.7);
  EXPECT_EQ(a.tracking.z_min, 1.0);
  EXPECT_EQ(a.tracking.z_max, 3.0);
  EXPECT_EQ(a.tracking.model, dir / "forest.bin");
  EXPECT_TRUE(a.buttons.configured);
  EXPECT_EQ(a.buttons.chip, "/dev/gpiochip1");
  EXPECT_FALSE(a.buttons.active_low);
  EXPECT_EQ(a.buttons.bias, LineBias::pull_down);
  EXPECT_EQ(a.buttons.led_line, 18);
  EXPECT_TRUE(a.buttons.led_active_low);
  ASSERT_EQ(a.buttons.buttons.size(), 2u);
  EXPECT_EQ(a.buttons.buttons[1].action, ButtonAction::none);
  ASSERT_EQ(a.buttons.chords.size(), 1u);
  EXPECT_EQ(a.buttons.chords[0].lines, (std::vector<int>{17, 27}));
  EXPECT_EQ(a.buttons.chords[0].action, ButtonAction::installer_view);
  EXPECT_EQ(action_name(ButtonAction::installer_view), "installer_view");
}

TEST(Appliance, NoButtonsTableMeansNoButtons) {
  const fs::path dir = test::scratch_dir();
  test::write_text(dir / "blob.toml", std::string("presets = [\"p.toml\"]\n") + kCharacter);
  test::write_text(dir / "p.toml", std::string("name = \"p\"\n") + kMap);
  const fs::path file =
      test::write_text(dir / "mimic.toml", "[[character]]\nfile = \"blob.toml\"\n");
  Diagnostics d;
  const Appliance a = read_appliance(file, options(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_FALSE(a.buttons.configured);
  EXPECT_TRUE(a.display.hint);
  EXPECT_FALSE(a.display.installer_view);
  EXPECT_TRUE(a.display.frames_dir.empty());
}

TEST(ConfigKind, FromTopLevelKeys) {
  const fs::path dir = test::scratch_dir();
  EXPECT_EQ(config_kind(test::write_text(dir / "a.toml", "[[character]]\nfile = \"x\"\n")),
            ConfigKind::appliance);
  EXPECT_EQ(config_kind(test::write_text(dir / "c.toml", kCharacter)), ConfigKind::character);
  EXPECT_EQ(config_kind(test::write_text(dir / "p.toml", kMap)), ConfigKind::preset);
  EXPECT_EQ(config_kind(test::write_text(dir / "x.toml", "x = 1\n")), ConfigKind::unknown);
  EXPECT_EQ(config_kind(test::write_text(dir / "bad.toml", "x = \n")), ConfigKind::unknown);
  EXPECT_EQ(config_kind(dir / "none.toml"), ConfigKind::unknown);
}

// ---- validation on a mesh: check_character and check_preset -----------------------------

class ValidationErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir();
    geometry::write_off(dir_ / "blob.off", test::ellipsoid(2, 3, 1, 1));
  }
  // The one diagnostic of check_character on kCharacterHead + `text` (mesh blob.off).
  std::string check(const std::string& text, const fs::path& at_file = {}) {
    const fs::path file = test::write_text(dir_ / "blob.toml", kCharacterHead + text);
    Diagnostics d;
    const Character c = read_character(file, options(), d);
    EXPECT_TRUE(d.ok()) << d.str();
    check_character(c, d);
    return diagnostics_in(d, at_file.empty() ? file : at_file);
  }
  fs::path dir_;
};

TEST_F(ValidationErrors, MeshMissing) {
  fs::remove(dir_ / "blob.off");
  EXPECT_EQ(check(kHandle),
            fmt::format("2:8: mesh file {} does not exist (expected an OFF file; "
                        "${{MIMIC_SAMPLES}} is the sample data: run the build's sample fetch or "
                        "set MIMIC_SAMPLES)",
                        (dir_ / "blob.off").string()));
}

TEST_F(ValidationErrors, MeshUnreadable) {
  test::write_text(dir_ / "blob.off", "OFF\n3 1 0\n0 0 0\n");
  const std::string d = check(kHandle);
  EXPECT_EQ(d.rfind("2:8: mesh file unreadable: " + (dir_ / "blob.off").string(), 0), 0u) << d;
}

TEST_F(ValidationErrors, MeshNotBakeable) {
  // Two separate triangles: the bake wants one piece.
  test::write_text(dir_ / "blob.off",
                   "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n"
                   "3 0 1 2\n3 3 4 5\n");
  const std::string d = check("[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 0.1\n");
  EXPECT_EQ(d.rfind("2:8: the bake refuses this mesh: ", 0), 0u) << d;
  EXPECT_NE(d.find("(expected a manifold mesh in one piece)"), std::string::npos) << d;
}

TEST_F(ValidationErrors, PresetFileMissing) {
  EXPECT_EQ(check(std::string("presets = [\"p.toml\"]\n") + kHandle),
            fmt::format("4:12: preset file {} does not exist (expected a TOML file)",
                        (dir_ / "p.toml").string()));
}

TEST_F(ValidationErrors, RegionSelectsNothing) {
  EXPECT_EQ(check("[[handle]]\nname = \"a\"\ncenter = [0, 0, 0]\nradius = 0.5\n"),
            "4:1: handle 'a' selects no vertex (radius 0.5 around [0, 0, 0]; the nearest vertex "
            "is 1 away: expected a centre on the mesh or a larger radius)");
}

TEST_F(ValidationErrors, RegionsOverlap) {
  const geometry::TriMesh mesh = test::ellipsoid(2, 3, 1, 1);
  int shared = 0;
  for (int v = 0; v < mesh.vertex_count(); ++v)
    shared += (mesh.V.row(v) - Eigen::RowVector3d(3, 0, 0)).norm() <= 1 &&
              (mesh.V.row(v) - Eigen::RowVector3d(3.5, 0, 0)).norm() <= 1;
  ASSERT_GT(shared, 0);
  EXPECT_EQ(check("[[handle]]\nname = \"a\"\ncenter = [3, 0, 0]\nradius = 1\n"
                  "[[handle]]\nname = \"b\"\ncenter = [3.5, 0, 0]\nradius = 1\n"),
            fmt::format("8:1: handle 'b' overlaps handle 'a' in {} vertices (expected disjoint "
                        "regions: move the centres apart or shrink the radii)",
                        shared));
}

TEST_F(ValidationErrors, VertexFileUnreadable) {
  EXPECT_EQ(check("[[handle]]\nname = \"a\"\nvertices = \"a.txt\"\n"),
            fmt::format("4:1: handle 'a': cannot read the vertex file {}: no such file (expected a "
                        "text file of vertex indices)",
                        (dir_ / "a.txt").string()));
}

TEST_F(ValidationErrors, VertexFileBadIndex) {
  test::write_text(dir_ / "a.txt", "# tip\n0 1\n2 x3 4\n");
  EXPECT_EQ(check("[[handle]]\nname = \"a\"\nvertices = \"a.txt\"\n", dir_ / "a.txt"),
            "3:3: 'x3' is not a vertex index (expected an integer)");
}

TEST_F(ValidationErrors, VertexFileOutOfRange) {
  test::write_text(dir_ / "a.txt", "0, 1, 162\n");  // the level-2 icosphere has 162 vertices
  EXPECT_EQ(check("[[handle]]\nname = \"a\"\nvertices = \"a.txt\"\n", dir_ / "a.txt"),
            "1:7: vertex 162 is out of range (expected 0 .. 161)");
}

TEST_F(ValidationErrors, VertexFileEmpty) {
  test::write_text(dir_ / "a.txt", "# nothing yet\n");
  EXPECT_EQ(check("[[handle]]\nname = \"a\"\nvertices = \"a.txt\"\n"),
            "4:1: handle 'a': its vertex file lists no vertex (expected at least one index)");
}

TEST_F(ValidationErrors, AutoRankBeyondTheExtremities) {
  const auto n = geodesic_extrema(test::ellipsoid(2, 3, 1, 1), 16).size();
  ASSERT_GE(n, 3u);  // the far side of the waist, then both tips
  EXPECT_EQ(check("[[handle]]\nname = \"a\"\nauto = true\nrank = 40\nradius = 0.2\n"),
            fmt::format("4:1: handle 'a': the mesh has {} geodesic extremities (expected rank < "
                        "{})",
                        n, n));
}

TEST_F(ValidationErrors, ReplayFolder) {
  test::write_text(dir_ / "blob.toml", kCharacter);
  auto check_appliance_text = [&](const std::string& text) {
    const fs::path file = test::write_text(dir_ / "mimic.toml", text);
    Diagnostics d;
    const Appliance a = read_appliance(file, options(), d);
    d.items.clear();  // the character has no presets: not what this test is about
    check_kinect(a.kinect, d);
    return diagnostics_in(d, file);
  };
  const std::string head = "[[character]]\nfile = \"blob.toml\"\n[kinect]\nsource = \"replay\"\n";
  EXPECT_EQ(
      check_appliance_text(head + "replay = \"dump\"\n"),
      fmt::format("5:10: replay folder {} does not exist (expected a fakenect dump folder, as "
                  "`mimic record` writes)",
                  (dir_ / "dump").string()));
  fs::create_directories(dir_ / "dump");
  EXPECT_EQ(check_appliance_text(head + "replay = \"dump\"\n"),
            fmt::format("5:10: replay folder {} has no INDEX.txt (expected a fakenect dump folder, "
                        "as `mimic record` writes)",
                        (dir_ / "dump").string()));
  // The dump itself is validated as the replay will read it: every listed file present and whole.
  test::write_text(dir_ / "dump" / "INDEX.txt", "");
  EXPECT_NE(check_appliance_text(head + "replay = \"dump\"\n").find("lists no depth"),
            std::string::npos);
  const std::string frame = "d-1700000000.000000-1000000.pgm";
  test::write_text(dir_ / "dump" / "INDEX.txt", frame + "\n");
  EXPECT_NE(check_appliance_text(head + "replay = \"dump\"\n").find("which is missing"),
            std::string::npos);
  test::write_text(dir_ / "dump" / frame, "P5 640 480 65535\n" + std::string(100, '\0'));
  EXPECT_NE(check_appliance_text(head + "replay = \"dump\"\n").find(frame), std::string::npos);
  test::write_text(dir_ / "dump" / frame, "P5 640 480 65535\n" + std::string(640 * 480 * 2, '\0'));
  EXPECT_EQ(check_appliance_text(head + "replay = \"dump\"\n"), "");
  EXPECT_EQ(check_appliance_text("[[character]]\nfile = \"blob.toml\"\n[kinect]\n"
                                 "replay = \"nowhere\"\n"),
            "")
      << "only checked when the source is the replay";
}

TEST_F(ValidationErrors, PresetMeaningless) {
  const fs::path cf = test::write_text(dir_ / "blob.toml", kCharacter);
  Diagnostics d;
  const Character c = read_character(cf, options(), d);
  auto preset = [&](const std::string& text) {
    const fs::path pf = test::write_text(dir_ / "p.toml", text);
    Diagnostics pd;
    const Preset p = read_preset(pf, c, options(), pd);
    EXPECT_TRUE(pd.ok()) << pd.str();
    check_preset(p, c, pd);
    return diagnostics_in(pd, pf);
  };
  EXPECT_EQ(preset("[[map]]\nhandle = \"left\"\njoint = \"HipCenter\"\n"),
            "1:1: handle 'left' follows HipCenter, the preset's reference joint: its movement "
            "relative to itself is always zero (expected another joint, or reference = \"none\")");
  EXPECT_EQ(preset("[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\naxes = \"-\"\n"),
            "1:1: handle 'left' has every axis masked (axes = \"-\"): it never moves (expected at "
            "least one of x, y, z)");
  EXPECT_EQ(preset("[[map]]\nhandle = \"left\"\njoint = \"HandLeft\"\nscale = 0\n"),
            "1:1: handle 'left' has scale 0: it never moves (expected a non-zero scale)");
  EXPECT_EQ(preset("reference = \"none\"\n[[map]]\nhandle = \"left\"\njoint = \"HipCenter\"\n"),
            "");  // without a reference joint, HipCenter moves
}

}  // namespace
}  // namespace mimic::config
