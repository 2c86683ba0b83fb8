// The training / held-out split (split.hpp): the two sides share no clip, body, camera placement
// or seed; the held-out set is small (a few hundred frames) and every recording of it builds with
// its visitor mostly in view; training recordings are drawn from their index alone.
#include "firmware/simulate/split.hpp"

#include <gtest/gtest.h>

#include "firmware/simulate/kinect_simulator.hpp"
#include "tests/simulate/simulate_fixtures.hpp"

namespace mimic::simulate {
namespace {

TEST(Split, TrainingAndHeldOutShareNoClipBodyCameraOrSeed) {
  const std::vector<RecordingSpec> held_out = held_out_recordings();
  ASSERT_GE(held_out.size(), 3u);
  for (const RecordingSpec& r : held_out) {
    EXPECT_TRUE(held_out_clip(r.clip)) << r.name;
    EXPECT_TRUE(held_out_body(r.body)) << r.name;
    EXPECT_TRUE(r.passer_body.empty() || held_out_body(r.passer_body)) << r.name;
    EXPECT_TRUE(held_out_camera(r.camera)) << r.name;
    EXPECT_TRUE(held_out_seed(r.seed)) << r.name;
  }
  // Both held-out clips, plain and mirrored, are reported on.
  int boxing = 0, cmu = 0, mirrored = 0;
  for (const RecordingSpec& r : held_out) {
    boxing += r.clip == "Boxing_Toes.bvh";
    cmu += r.clip == "01_03.bvh";
    mirrored += r.clip_options.mirror;
  }
  EXPECT_GT(boxing, 0);
  EXPECT_GT(cmu, 0);
  EXPECT_GT(mirrored, 0);
  EXPECT_LT(mirrored, static_cast<int>(held_out.size()));
  int clip = 0, sampled = 0;
  for (const RecordingSpec& r : training_recordings(2000)) {
    ASSERT_FALSE(held_out_clip(r.clip)) << r.name;
    ASSERT_FALSE(held_out_body(r.body)) << r.name;
    ASSERT_FALSE(held_out_body(r.passer_body)) << r.name;
    ASSERT_FALSE(held_out_camera(r.camera)) << r.name;
    ASSERT_FALSE(held_out_seed(r.seed)) << r.name;
    ASSERT_GE(r.camera.height_m, 0.6);
    ASSERT_LE(r.camera.height_m, 1.8);
    clip += !r.clip.empty();
    sampled += r.clip.empty();
  }
  EXPECT_GT(clip, 500);  // 01_01 and the pose sampler both trained on
  EXPECT_GT(sampled, 500);
}

TEST(Split, TrainingRecordingsComeFromTheirIndexAlone) {
  const RecordingSpec a = training_recording(41), b = training_recording(41),
                      c = training_recording(42);
  EXPECT_EQ(a.name, "train-00041");
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.camera.height_m, b.camera.height_m);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_NE(a.seed, c.seed);
  EXPECT_NE(a.camera.height_m, c.camera.height_m);
  // The training clip's length the starts are drawn within.
  EXPECT_NEAR(read_bvh(test::bvh_path("01_01.bvh")).duration(), 22.9, 0.1);
}

// The held-out set is what CI makes at test time: a few hundred frames, the visitor in view in
// most of them (accuracy is measured there).
TEST(Split, HeldOutRecordingsBuildWithTheVisitorMostlyInView) {
  MIMIC_NEED_CONVERTED_SAMPLES();
  SplitAssets assets;
  int frames = 0;
  for (const RecordingSpec& r : held_out_recordings()) {
    SceneSpec scene = recording_scene(r, assets);
    scene.noise = false;
    KinectSimulator sim(scene);
    EXPECT_EQ(sim.frame_count(), r.frames);
    frames += sim.frame_count();
    int in_view = 0, sampled = 0;
    SimulatedFrame f;
    for (int k = 0; k < sim.frame_count(); k += 10, ++sampled) {
      sim.render(k, f);
      in_view += !f.people.empty() && f.people[0].person == 0 && f.people[0].in_view;
    }
    EXPECT_GT(in_view, sampled / 2) << r.name;
  }
  EXPECT_LE(frames, 900);
}

TEST(Split, SomeTrainingScenesBuild) {
  MIMIC_NEED_CONVERTED_SAMPLES();
  SplitAssets assets;
  for (int k = 0; k < 200; ++k) {
    const RecordingSpec r = training_recording(static_cast<std::uint64_t>(k));
    EXPECT_NO_THROW(validate_scene(recording_scene(r, assets))) << r.name;
  }
}

}  // namespace
}  // namespace mimic::simulate
