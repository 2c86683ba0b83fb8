// Where the fit's error comes from, on the split's TRAINING side (simulate/split.hpp): what the fit
// may be tuned on (the held-out set is only reported on, tests/tracking/accuracy_test.cpp). Per
// joint over the frames the visitor is in view and followed:
//   bias       the mean error vector in camera axes (x right, y down, z away), mm
//   depth      the mean error along the viewing ray of the true joint (+: behind it), mm, and the
//              mean error across the ray (the image plane's share)
//   swapped    for a left/right pair: frames where the pair's error drops by more than 100 mm when
//              the two fitted joints are exchanged (a hand labelled as the other hand)
//   tracked    the share of joint-frames tracked and their error against the inferred ones'
// plus the hands in front of the torso (the true hand 150 mm or more nearer the sensor than the
// true spine and across the torso's width): their error and how often they are tracked.
// Label slow: it simulates MIMIC_DECOMPOSITION_RECORDINGS training recordings (default 12).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "tests/tracking/simulated_run.hpp"

namespace mimic::tracking {
namespace {

using Index = std::size_t;
using J = Joint;

Eigen::Vector3d at(const Skeleton& s, Index j) {
  return s.position.row(static_cast<Eigen::Index>(j)).transpose();
}
Eigen::Vector3d at(const TruthPerson& t, Index j) {
  return t.position.row(static_cast<Eigen::Index>(j)).transpose();
}

struct JointErrors {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d floor_bias = Eigen::Vector3d::Zero();  // floor axes: across, up, forward
  double along = 0, across = 0, error = 0;
  int frames = 0, within = 0, tracked = 0;
  double tracked_error = 0, inferred_error = 0;
};

struct Decomposition {
  std::array<JointErrors, kJointCount> joint{};
  std::map<std::string, int> swapped;  // pair name -> frames
  int frames = 0;
  // Frames whose true left shoulder is on the sensor's +x side (the visitor's back to the sensor,
  // or turned past sideways): the fit takes a visitor facing the sensor; and their share of
  // the error.
  int facing_away = 0;
  double away_error = 0, toward_error = 0;
  int hand_front = 0, hand_front_within = 0, hand_front_tracked = 0;
  double hand_front_error = 0;
};

void add_run(const test::SimulatedRun& run, Decomposition& d) {
  std::map<int, const TruthPerson*> visitor;
  for (const TruthFrame& t : run.truth)
    for (const TruthPerson& p : t.people)
      if (p.person == 0) visitor[t.frame] = &p;
  // The floor frame's axes as the fit's (floor.cpp): across is camera x laid on the floor.
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ() - run.up.z() * run.up;
  forward.normalize();
  Eigen::Matrix3d to_floor;
  to_floor.row(0) = run.up.cross(forward).transpose();
  to_floor.row(1) = run.up.transpose();
  to_floor.row(2) = forward.transpose();
  const std::pair<const char*, J> pairs[] = {{"hands", J::HandLeft},
                                             {"elbows", J::ElbowLeft},
                                             {"feet", J::FootLeft},
                                             {"knees", J::KneeLeft}};
  for (const FrameRecord& r : run.records) {
    const auto it = visitor.find(r.frame);
    if (r.user_id == 0 || it == visitor.end() || !it->second->in_view) continue;
    const TruthPerson& t = *it->second;
    ++d.frames;
    const bool away = at(t, static_cast<Index>(index(J::ShoulderLeft))).x() >
                      at(t, static_cast<Index>(index(J::ShoulderRight))).x();
    d.facing_away += away;
    for (Index j = 0; j < static_cast<Index>(kJointCount); ++j)
      (away ? d.away_error : d.toward_error) += (at(r.skeleton, j) - at(t, j)).norm() / kJointCount;
    // The per-joint figures and the swaps are over the frames facing the sensor: the fit takes
    // a visitor facing it, and a back to it would read as a bias and a swap of every side.
    if (away) continue;
    for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
      const Eigen::Vector3d e = at(r.skeleton, j) - at(t, j);
      const Eigen::Vector3d ray = at(t, j).normalized();
      JointErrors& s = d.joint[j];
      s.bias += e;
      s.floor_bias += to_floor * e;
      s.along += e.dot(ray);
      s.across += (e - e.dot(ray) * ray).norm();
      s.error += e.norm();
      ++s.frames;
      s.within += e.norm() <= 100;
      if (r.skeleton.state[j] == JointState::Tracked) {
        ++s.tracked;
        s.tracked_error += e.norm();
      } else {
        s.inferred_error += e.norm();
      }
    }
    for (const auto& [name, left] : pairs) {
      const auto l = static_cast<Index>(index(left));
      const Index rr = kJointMirror[l];
      const double direct =
          (at(r.skeleton, l) - at(t, l)).norm() + (at(r.skeleton, rr) - at(t, rr)).norm();
      const double swap =
          (at(r.skeleton, l) - at(t, rr)).norm() + (at(r.skeleton, rr) - at(t, l)).norm();
      if (swap < direct - 100) ++d.swapped[name];
    }
    const Eigen::Vector3d spine = at(t, static_cast<Index>(index(J::Spine)));
    const double half_width = 0.5 * (at(t, static_cast<Index>(index(J::ShoulderLeft))) -
                                     at(t, static_cast<Index>(index(J::ShoulderRight))))
                                        .norm();
    for (const J hand : {J::HandLeft, J::HandRight}) {
      const auto h = static_cast<Index>(index(hand));
      const Eigen::Vector3d p = at(t, h);
      // Across the torso as the sensor sees it: the hand's ray passes within the torso's width.
      const double across = std::abs(p.x() / p.z() - spine.x() / spine.z()) * spine.z();
      if (p.z() > spine.z() - 150 || across > half_width) continue;
      ++d.hand_front;
      const double e = (at(r.skeleton, h) - p).norm();
      d.hand_front_error += e;
      d.hand_front_within += e <= 100;
      d.hand_front_tracked += r.skeleton.state[h] == JointState::Tracked;
    }
  }
}

void print(const Decomposition& d) {
  std::printf(
      "training-side decomposition over %d frames; per joint and swaps over the %d facing "
      "the sensor\n",
      d.frames, d.frames - d.facing_away);
  std::printf("  %-15s %6s %6s %6s %6s | %7s %7s | %6s %5s | %6s %6s %6s\n", "joint", "bias x", "y",
              "z", "mpjpe", "depth", "across", "pck", "", "trk", "e trk", "e inf");
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    const JointErrors& s = d.joint[j];
    if (s.frames == 0) continue;
    const double n = s.frames;
    std::printf("  %-15s %6.0f %6.0f %6.0f %6.0f | %7.0f %7.0f | %6.3f %5s | %6.2f %6.0f %6.0f\n",
                std::string(kJointNames[j]).c_str(), s.bias.x() / n, s.bias.y() / n, s.bias.z() / n,
                s.error / n, s.along / n, s.across / n, s.within / n, "", s.tracked / n,
                s.tracked ? s.tracked_error / s.tracked : 0.0,
                s.frames > s.tracked ? s.inferred_error / (s.frames - s.tracked) : 0.0);
  }
  std::printf("  floor-frame bias (across, up, forward), mm, facing frames:\n");
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    const JointErrors& s = d.joint[j];
    if (s.frames == 0) continue;
    const Eigen::Vector3d b = s.floor_bias / s.frames;
    std::printf("    %-15s %6.0f %6.0f %6.0f\n", std::string(kJointNames[j]).c_str(), b.x(), b.y(),
                b.z());
  }
  for (const auto& [name, n] : d.swapped)
    std::printf(
        "  %-6s swapped (error drops > 100 mm exchanged): %d frames (%.3f)\n", name.c_str(), n,
        d.frames > d.facing_away ? static_cast<double>(n) / (d.frames - d.facing_away) : 0.0);
  std::printf(
      "  facing away (true left shoulder at +x): %d frames (%.3f), mpjpe %.0f; facing: %.0f\n",
      d.facing_away, d.frames ? static_cast<double>(d.facing_away) / d.frames : 0.0,
      d.facing_away ? d.away_error / d.facing_away : 0.0,
      d.frames > d.facing_away ? d.toward_error / (d.frames - d.facing_away) : 0.0);
  if (d.hand_front)
    std::printf(
        "  hands in front of the torso: %d hand-frames, mpjpe %.0f, pck %.3f, tracked %.3f\n",
        d.hand_front, d.hand_front_error / d.hand_front,
        static_cast<double>(d.hand_front_within) / d.hand_front,
        static_cast<double>(d.hand_front_tracked) / d.hand_front);
}

int recording_count() {
  const char* n = std::getenv("MIMIC_DECOMPOSITION_RECORDINGS");
  const int k = n ? std::atoi(n) : 12;
  return k > 0 ? k : 12;
}

class TrainingSide : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    simulate::SplitAssets assets;
    const std::vector<simulate::RecordingSpec> recs =
        simulate::training_recordings(recording_count());
    for (std::size_t i = 0; i < recs.size(); ++i) {
      const test::SimulatedRun run = test::track_simulated(recs[i], assets, static_cast<int>(i));
      std::printf("%-90s mpjpe %6.1f pck %.3f\n", run.name.c_str(),
                  run.report.mpjpe_mm.value_or(-1), run.report.pck_10cm.value_or(-1));
      add_run(run, all_);
    }
    print(all_);
  }
  static Decomposition all_;
};
Decomposition TrainingSide::all_;

TEST_F(TrainingSide, DecomposesEveryJoint) {
  ASSERT_GT(all_.frames, 100);
  for (const JointErrors& s : all_.joint) EXPECT_EQ(s.frames, all_.frames - all_.facing_away);
}

// The extremities' learned offsets (extremities.cpp, kJointOffsetMm) hold: no joint they correct
// keeps a floor-frame bias beyond 70 mm in any axis on the training side (the elbows' across and
// up offsets are withheld there, for the real recording's sake, so the elbows are not checked)
// (over the first 24 recordings, before them: ankles 79 mm too high, elbows 72 mm too near the
// body's middle; after: at most 65 mm, the knees' height, which the bone lengths hand on from the
// ankles). With other recordings than the default 12 the figures differ, so it is checked at the
// default only.
TEST_F(TrainingSide, NoLargeBiasLeft) {
  if (recording_count() != 12) GTEST_SKIP() << "checked over the default 12 recordings";
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    if (j == static_cast<Index>(index(J::ElbowLeft)) ||
        j == static_cast<Index>(index(J::ElbowRight)))
      continue;
    const JointErrors& s = all_.joint[j];
    ASSERT_GT(s.frames, 0);
    const Eigen::Vector3d b = s.floor_bias / s.frames;
    EXPECT_LE(b.cwiseAbs().maxCoeff(), 70) << kJointNames[j] << ": " << b.transpose();
  }
}

}  // namespace
}  // namespace mimic::tracking
