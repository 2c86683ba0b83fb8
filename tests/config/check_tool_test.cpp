// `mimic check CONFIG` as an installer runs it: exit 0 and "OK" only when all is well; every
// problem as file:line:column with what was expected; caches present and fresh. Runs the real
// tool (and `mimic bake` for the caches) from the build tree.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "firmware/geometry/mesh_io.hpp"
#include "tests/config/config_test_support.hpp"

namespace mimic::test {
namespace {

namespace fs = std::filesystem;

const char* kCharacter =
    "name = \"blob\"\nmesh = \"blob.off\"\ncache = \"blob.cache\"\npresets = [\"p.toml\"]\n"
    "[[handle]]\nname = \"plus\"\ncenter = [3, 0, 0]\nradius = 0.6\n"
    "[[handle]]\nname = \"minus\"\nauto = true\ncenter = [-3, 0, 0]\nradius = 0.6\n"
    "[[handle]]\nname = \"belly\"\ncenter = [0, -1, 0]\nradius = 0.4\nanchor = true\n";
const char* kPreset =
    "name = \"p\"\n[[map]]\nhandle = \"plus\"\njoint = \"HandLeft\"\n"
    "[[map]]\nhandle = \"minus\"\njoints = [\"HandRight\", \"FootRight\"]\n"
    "axes = \"xy\"\n";

class CheckTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir();
    geometry::write_off(dir_ / "blob.off", ellipsoid(3, 3, 1, 1));
    write_text(dir_ / "blob.toml", kCharacter);
    write_text(dir_ / "p.toml", kPreset);
  }
  void bake() {
    const auto r =
        run_mimic("bake " + quoted(dir_ / "blob.off") + " -o " + quoted(dir_ / "blob.cache"));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  RunResult check(const std::string& file) { return run_mimic("check " + quoted(dir_ / file)); }
  std::string at(const std::string& file, int line, int column) const {
    return fmt::format("{}:{}:{}: ", (dir_ / file).string(), line, column);
  }
  fs::path dir_;
};

TEST_F(CheckTool, AllWellExitsZero) {
  bake();
  auto r = check("blob.toml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("OK (1 character, 1 preset)"), std::string::npos) << r.output;
  r = check("p.toml");  // a preset: checked with the character beside it that lists it
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("OK (1 character, 1 preset)"), std::string::npos) << r.output;
  write_text(dir_ / "mimic.toml", "[[character]]\nfile = \"blob.toml\"\npresets = [\"p\"]\n");
  r = check("mimic.toml");
  EXPECT_EQ(r.status, 0) << r.output;
  r = run_mimic("check -q " + quoted(dir_ / "mimic.toml"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "");
}

TEST_F(CheckTool, MissingCache) {
  const auto r = check("blob.toml");
  EXPECT_EQ(r.status, 65) << r.output;  // EX_DATAERR: problems found
  EXPECT_NE(r.output.find(at("blob.toml", 3, 9) + "cache " + (dir_ / "blob.cache").string() +
                          " does not exist (expected a baked cache: run `mimic bake"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("1 problem found"), std::string::npos) << r.output;
}

TEST_F(CheckTool, StaleCache) {
  bake();
  ASSERT_EQ(check("blob.toml").status, 0);
  geometry::write_off(dir_ / "blob.off", ellipsoid(3, 3, 1.1, 1));  // the mesh changed since
  const auto r = check("blob.toml");
  EXPECT_EQ(r.status, 65) << r.output;  // EX_DATAERR: problems found
  EXPECT_NE(r.output.find(at("blob.toml", 3, 9) + "cache unusable: "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("stale cache"), std::string::npos) << r.output;
}

TEST_F(CheckTool, CorruptCache) {
  write_text(dir_ / "blob.cache",
             "not a cache at all, but long enough to hold a header ..........."
             "................................................................");
  const auto r = check("blob.toml");
  EXPECT_EQ(r.status, 65) << r.output;  // EX_DATAERR: problems found
  EXPECT_NE(r.output.find(at("blob.toml", 3, 9) + "cache unusable: "), std::string::npos)
      << r.output;
}

TEST_F(CheckTool, EveryProblemIsReported) {
  bake();
  write_text(dir_ / "blob.toml", std::string(kCharacter) +
                                     "[[handle]]\nname = \"near_plus\"\ncenter = [2.5, 0, 0]\n"
                                     "radius = 0.6\n");
  write_text(dir_ / "p.toml", std::string(kPreset) +
                                  "[[map]]\nhandle = \"near_plus\"\n"
                                  "joint = \"Hand\"\n[filter]\nbeta = 2\n");
  const auto r = check("blob.toml");
  EXPECT_EQ(r.status, 65) << r.output;  // EX_DATAERR: problems found
  EXPECT_NE(r.output.find(at("p.toml", 11, 9) + "'joint': \"Hand\" is not a Kinect joint"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(at("p.toml", 13, 8) + "'beta' is 2 (expected a number in [0.001, 1])"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(at("blob.toml", 19, 1) + "handle 'near_plus' overlaps handle 'plus'"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("3 problems found"), std::string::npos) << r.output;
}

TEST_F(CheckTool, PresetNobodyLists) {
  bake();
  write_text(dir_ / "other" / "q.toml", kPreset);
  auto r = check("other/q.toml");
  EXPECT_EQ(r.status, 65) << r.output;  // EX_DATAERR: problems found
  EXPECT_NE(
      r.output.find((dir_ / "other" / "q.toml").string() + ": no character file lists this preset"),
      std::string::npos)
      << r.output;
  r = run_mimic("check " + quoted(dir_ / "other" / "q.toml") + " --character " +
                quoted(dir_ / "blob.toml"));
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(CheckTool, UnreadableConfig) {
  auto r = check("none.toml");
  EXPECT_NE(r.status, 0) << r.output;
  write_text(dir_ / "broken.toml", "name = \"x\"\n[[character]\n");
  r = check("broken.toml");
  EXPECT_EQ(r.status, 65) << r.output;  // EX_DATAERR: problems found
  EXPECT_NE(r.output.find((dir_ / "broken.toml").string() + ":2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("TOML syntax error"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mimic::test
