// The scene set-up (firmware/scene) on two shipped characters baked here (cow and man, two
// presets each): every pair prepared at start, a frame, a reset and a switch that leave no trace of
// the run before (a run after either is bit for bit a fresh scene's run), the appliance's choices,
// and the errors of a missing or stale cache. Needs the build tree's samples; skips without them.
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/core/error.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/scene/scene.hpp"
#include "tests/scene/shipped_character.hpp"
#include "tests/scene/visitor.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::scene {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Scenes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const char* name : {"cow", "man"}) {
      missing_ = test::shipped_samples_missing(name);
      if (!missing_.empty()) return;
    }
    // One folder per process: ctest runs each test in a process of its own.
    folder_ = "scene/scene-test-" + std::to_string(getpid());
    cow_ = new test::ShippedCharacter(test::bake_shipped("cow", {"pegasus", "nod"}, folder_));
    man_ = new test::ShippedCharacter(test::bake_shipped("man", {"mirror", "puppet"}, folder_));
  }
  static void TearDownTestSuite() {
    if (cow_ != nullptr) fs::remove_all(cow_->character.cache.parent_path());
    delete cow_;
    delete man_;
    cow_ = man_ = nullptr;
  }
  void SetUp() override {
    if (!missing_.empty()) MIMIC_WITHOUT_TEST_DATA() << missing_;
  }

  static Scene both(const SceneOptions& options = {}) {
    std::vector<CharacterScene> characters;
    characters.push_back(prepare_character(cow_->character, cow_->presets, options));
    characters.push_back(prepare_character(man_->character, man_->presets, options));
    return make_scene(std::move(characters));
  }

  // `frames` frames of the waving visitor from `t0`; the transforms after the last one.
  static std::vector<float> run(Scene& scene, int frames, double t0 = 0.0) {
    std::span<const float> T;
    for (int f = 0; f < frames; ++f) {
      const double t = t0 + f / 30.0;
      T = step(scene, test::waving_visitor(t), t);
    }
    return {T.begin(), T.end()};
  }

  static bool is_identity(std::span<const float> T) {
    const std::vector<float> identity = deform::identity_transforms(
        static_cast<int>(T.size() / static_cast<std::size_t>(deform::kTransformFloats)));
    return std::equal(T.begin(), T.end(), identity.begin(), identity.end());
  }

  static std::string missing_;
  static std::string folder_;
  static test::ShippedCharacter* cow_;
  static test::ShippedCharacter* man_;
};
std::string Scenes::missing_;
std::string Scenes::folder_;
test::ShippedCharacter* Scenes::cow_ = nullptr;
test::ShippedCharacter* Scenes::man_ = nullptr;

TEST_F(Scenes, PrepareEveryCharacterAndPresetAtStart) {
  const Scene scene = both();
  ASSERT_EQ(scene.characters.size(), 2u);
  EXPECT_EQ(scene.character, 0);
  EXPECT_EQ(scene.preset, 0);
  for (const CharacterScene& c : scene.characters) {
    SCOPED_TRACE(c.character.name);
    ASSERT_EQ(c.presets.size(), 2u);
    EXPECT_EQ(c.regions.size(), c.character.handles.size());
    EXPECT_EQ(c.rest.rows(), static_cast<Eigen::Index>(c.character.handles.size()));
    EXPECT_EQ(c.sections.kind, deform::kDefaultSolver);
    // The sections and the render inputs are the mapped cache's arrays, not copies.
    EXPECT_EQ(c.sections.A0.data(),
              c.cache.section_f64(deform::solver_section("arap", "A0")).data());
    EXPECT_EQ(render_character(c).skin.rest.data(), c.cache.rest().data());
    EXPECT_EQ(render_character(c).faces.data(), c.cache.faces().data());
    EXPECT_EQ(c.look.colour, c.character.color);
    EXPECT_TRUE(is_identity(c.transforms));
    for (const PresetScene& p : c.presets) {
      SCOPED_TRACE(p.preset.name);
      EXPECT_EQ(p.system.handles, static_cast<int>(p.motion.setup.handles.size()));
      EXPECT_GT(p.system.handles, 0);
      EXPECT_EQ(p.system.transforms, c.cache.transform_count());
      EXPECT_EQ(p.system.rotations, c.sections.rotations);
      EXPECT_EQ(p.solve.targets.rows(), p.system.handles);
    }
  }
  EXPECT_EQ(scene.characters[0].presets[1].preset.name, cow_->presets[1].name);
}

TEST_F(Scenes, AFrameMovesTheCharacterAndResetReturnsToRest) {
  Scene scene = both();
  const std::vector<float> moved = run(scene, 40);
  ASSERT_FALSE(is_identity(moved));
  double largest = 0;
  const std::vector<float> identity =
      deform::identity_transforms(current_character(scene).cache.transform_count());
  for (std::size_t i = 0; i < moved.size(); ++i)
    largest = std::max(largest, static_cast<double>(std::abs(moved[i] - identity[i])));
  EXPECT_GT(largest, 0.01) << "the waving visitor bends the cow";

  reset(scene);
  EXPECT_TRUE(is_identity(current_character(scene).transforms));
  // Nothing of the first run is left: filter, mapping, height estimate, warm start.
  EXPECT_EQ(run(scene, 40), moved);
}

TEST_F(Scenes, ASwitchStartsTheOtherPairAfresh) {
  Scene scene = both();
  const std::vector<float> cow_run = run(scene, 30);
  select(scene, 1, 1);
  EXPECT_EQ(current_character(scene).character.name, "man");
  EXPECT_EQ(scene.preset, 1);
  EXPECT_TRUE(is_identity(current_character(scene).transforms));
  const std::vector<float> man_run = run(scene, 30, 5.0);

  // The same frames on a scene made for the man with that preset alone.
  std::vector<CharacterScene> alone;
  alone.push_back(prepare_character(man_->character, {man_->presets[1]}, {}));
  Scene fresh = make_scene(std::move(alone));
  EXPECT_EQ(run(fresh, 30, 5.0), man_run);

  // And back: the cow's pair starts again from rest.
  select(scene, 0, 0);
  EXPECT_TRUE(is_identity(current_character(scene).transforms));
  EXPECT_EQ(run(scene, 30), cow_run);
}

TEST_F(Scenes, SelectRefusesAPairThatIsNotThere) {
  Scene scene = both();
  EXPECT_THROW(select(scene, 2, 0), Error);
  EXPECT_THROW(select(scene, -1, 0), Error);
  EXPECT_THROW(select(scene, 1, 2), Error);
  EXPECT_THROW(select(scene, 0, -1), Error);
  EXPECT_EQ(scene.character, 0);
  EXPECT_EQ(scene.preset, 0);
  EXPECT_THROW(make_scene(std::vector<CharacterScene>{}), Error);
}

TEST_F(Scenes, ACharacterWithoutPresetsStandsAtRest) {
  std::vector<CharacterScene> characters;
  characters.push_back(prepare_character(cow_->character, {}, {}));
  Scene scene = make_scene(std::move(characters));
  EXPECT_TRUE(is_identity(run(scene, 5)));
  EXPECT_NO_THROW(select(scene, 0, 0));
  EXPECT_THROW(select(scene, 0, 1), Error);
}

TEST_F(Scenes, TheApplianceChoosesTheSolver) {
  const fs::path file = cow_->character.cache.parent_path() / "appliance.toml";
  std::ofstream(file) << "solver = \"paper\"\nsolver_iterations = 5\n"
                      << "[[character]]\nfile = \"" << man_->character.file.string()
                      << "\"\npresets = [\"puppet\"]\n"
                      << "[[character]]\nfile = \"" << cow_->character.file.string()
                      << "\"\npresets = [\"nod\", \"pegasus\"]\n";
  config::LoadOptions options;
  options.variables["MIMIC_SAMPLES"] = MIMIC_SAMPLES_DIR;
  options.variables["MIMIC_CACHE"] = cow_->character.cache.parent_path().string();
  const Scene scene = make_scene(config::load_appliance(file, options));
  ASSERT_EQ(scene.characters.size(), 2u);
  EXPECT_EQ(scene.characters[0].character.name, "man");
  ASSERT_EQ(scene.characters[1].presets.size(), 2u);
  EXPECT_EQ(scene.characters[1].presets[0].preset.name, cow_->presets[1].name);  // button order
  for (const CharacterScene& c : scene.characters) {
    EXPECT_EQ(c.sections.kind, deform::SolverKind::paper);
    EXPECT_EQ(c.sections.iterations, 5);
    for (const PresetScene& p : c.presets) EXPECT_EQ(p.system.iterations, 5);
  }
}

TEST_F(Scenes, AMissingCacheSaysHowToBakeIt) {
  config::Character character = cow_->character;
  character.cache = character.cache.parent_path() / "nowhere.cache";
  try {
    prepare_character(character, {}, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(character.cache.string()));
    EXPECT_THAT(e.what(), HasSubstr("mimic bake"));
  }
}

TEST_F(Scenes, AStaleCacheIsRefused) {
  // The cow's mesh changed after its cache was baked (here: a comment appended to a copy).
  config::Character character = cow_->character;
  character.mesh = character.cache.parent_path() / "cow-changed.off";
  fs::copy_file(cow_->character.mesh, character.mesh, fs::copy_options::overwrite_existing);
  std::ofstream(character.mesh, std::ios::app) << "# edited\n";
  try {
    prepare_character(character, {}, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(character.cache.string()));
    EXPECT_THAT(e.what(), HasSubstr("stale cache"));
  }
}

}  // namespace
}  // namespace mimic::scene
