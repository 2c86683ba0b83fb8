// The body-part forest's file (forest.hpp) and its training (forest_training.hpp,
// training_set.hpp): a model round-trips byte for byte; a damaged, truncated or foreign file is
// refused naming the file and what is wrong; training is reproducible (the same recordings,
// options and seed give the same bytes, whatever the threads did). The training set here is one
// short recording of the split's training side, small enough for CI.
#include <cstring>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/tracking/forest.hpp"
#include "firmware/tracking/forest_training.hpp"
#include "firmware/tracking/training_plan.hpp"
#include "firmware/tracking/training_set.hpp"

namespace mimic::tracking {
namespace {

using ::testing::HasSubstr;

class ForestTraining : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<simulate::RecordingSpec> recs = forest_training_recordings(1);
    recs[0].frames = 30;
    simulate::SplitAssets assets;
    TrainingSetOptions so;
    so.pixels_per_frame = 200;
    so.stride = 3;
    set_ = new TrainingSet(make_training_set(recs, assets, so));
  }
  static void TearDownTestSuite() { delete set_; }
  static Forest train(int threads) {
    ForestTrainingOptions o;
    o.trees = 2;
    o.max_depth = 8;
    o.features = 20;
    o.thresholds = 6;
    o.threads = threads;
    o.seed = 7;
    return train_forest(*set_, o);
  }
  static TrainingSet* set_;
};
TrainingSet* ForestTraining::set_ = nullptr;

TEST_F(ForestTraining, TheSetHoldsTheVisitorsPixelsLabelled) {
  ASSERT_GT(set_->images.size(), 5u);
  ASSERT_GT(set_->samples.size(), 1000u);
  int body = 0;
  for (const TrainingSample& s : set_->samples) {
    ASSERT_LE(s.part, kNotBody);
    body += s.part != kNotBody;
  }
  EXPECT_GT(body, static_cast<int>(set_->samples.size() * 8 / 10));
}

TEST_F(ForestTraining, SameSetAndSeedSameBytesWhateverTheThreads) {
  const std::vector<std::byte> a = serialize_forest(train(1));
  const std::vector<std::byte> b = serialize_forest(train(2));
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b);
}

TEST_F(ForestTraining, AModelRoundTripsAndADamagedOneIsRefused) {
  const Forest f = train(2);
  const std::vector<std::byte> bytes = serialize_forest(f);
  const Forest back = parse_forest(bytes, "model.forest");
  EXPECT_EQ(back.tree_count(), f.tree_count());
  EXPECT_EQ(back.nodes.size(), f.nodes.size());
  EXPECT_TRUE(serialize_forest(back) == bytes);

  const auto error_of = [](std::vector<std::byte> b) {
    try {
      parse_forest(b, "model.forest");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::vector<std::byte> damaged = bytes;
  damaged[damaged.size() - 3] ^= std::byte{0x10};
  EXPECT_THAT(error_of(damaged), HasSubstr("model.forest"));
  EXPECT_THAT(error_of(damaged), HasSubstr("payload checksum mismatch"));
  std::vector<std::byte> header = bytes;
  header[20] ^= std::byte{0x01};
  EXPECT_THAT(error_of(header), HasSubstr("checksum"));
  std::vector<std::byte> truncated(bytes.begin(), bytes.begin() + 300);
  EXPECT_THAT(error_of(truncated), HasSubstr("model.forest"));
  std::vector<std::byte> foreign = bytes;
  std::memcpy(foreign.data(), "NOTAFRST", 8);
  EXPECT_THAT(error_of(foreign), HasSubstr("not a mimic body-part forest"));
  EXPECT_THAT([] { read_forest("/nonexistent/model.forest"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("no such model file")));
}

}  // namespace
}  // namespace mimic::tracking
