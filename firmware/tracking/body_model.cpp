#include "firmware/tracking/body_model.hpp"

#include <algorithm>
#include <cstddef>

namespace mimic::tracking {
namespace {

using J = Joint;

// Bone lengths over the stature (the simulator's rig: firmware/simulate/body_rig.cpp places the
// joints at these heights and segment lengths; they are Drillis & Contini's).
constexpr std::array<double, kJointCount> kBoneRatio = [] {
  std::array<double, kJointCount> r{};
  r[index(J::Spine)] = 0.058;           // a fifth of hip centre to shoulder centre
  r[index(J::ShoulderCenter)] = 0.232;  // the rest of it
  r[index(J::Head)] = 0.117;            // 0.935 - 0.818
  r[index(J::ShoulderLeft)] = 0.105;
  r[index(J::ShoulderRight)] = 0.105;
  r[index(J::ElbowLeft)] = 0.186;
  r[index(J::ElbowRight)] = 0.186;
  r[index(J::WristLeft)] = 0.146;
  r[index(J::WristRight)] = 0.146;
  r[index(J::HandLeft)] = 0.05;
  r[index(J::HandRight)] = 0.05;
  r[index(J::HipLeft)] = 0.06;
  r[index(J::HipRight)] = 0.06;
  r[index(J::KneeLeft)] = 0.225;  // 0.51 - 0.285
  r[index(J::KneeRight)] = 0.225;
  r[index(J::AnkleLeft)] = 0.24;  // 0.285 - 0.045
  r[index(J::AnkleRight)] = 0.24;
  r[index(J::FootLeft)] = 0.06;
  r[index(J::FootRight)] = 0.06;
  return r;
}();

template <std::size_t N>
double median(std::array<float, N> values, int count) {
  const auto n = static_cast<std::size_t>(count);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2),
                   values.begin() + static_cast<std::ptrdiff_t>(n));
  return values[n / 2];
}

}  // namespace

std::array<double, kJointCount> default_bone_lengths(double stature_mm) {
  std::array<double, kJointCount> length{};
  for (std::size_t j = 0; j < length.size(); ++j) length[j] = kBoneRatio[j] * stature_mm;
  return length;
}

void reset_body_model(BodyModel& m) {
  m = BodyModel{};
  m.length = default_bone_lengths(m.stature_mm);
}

void observe_stature(BodyModel& m, double stature_mm) {
  if (m.held || m.stature_count >= kLengthSamples) return;
  if (stature_mm < 900 || stature_mm > 2200) return;
  m.stature_samples[static_cast<std::size_t>(m.stature_count++)] = static_cast<float>(stature_mm);
}

void observe_bones(BodyModel& m, const JointProposals& proposals, float min_confidence) {
  if (m.held) return;
  for (std::size_t j = 1; j < static_cast<std::size_t>(kJointCount); ++j) {
    const std::size_t p = kJointParent[j];
    if (proposals[j].confidence < min_confidence || proposals[p].confidence < min_confidence)
      continue;
    if (m.sample_count[j] >= kLengthSamples) continue;
    const double l = (proposals[j].position - proposals[p].position).norm();
    m.samples[j][static_cast<std::size_t>(m.sample_count[j]++)] = static_cast<float>(l);
  }
}

void update_body_model(BodyModel& m, int estimate_frames) {
  if (m.held) return;
  ++m.frames;
  if (m.stature_count > 0) m.stature_mm = median(m.stature_samples, m.stature_count);
  const std::array<double, kJointCount> prior = default_bone_lengths(m.stature_mm);
  for (std::size_t j = 1; j < static_cast<std::size_t>(kJointCount); ++j) {
    // Measured bones within 30 % of the stature's prior; the prior where too few were seen.
    if (m.sample_count[j] >= 5) {
      const double measured = median(m.samples[j], m.sample_count[j]);
      m.length[j] = std::clamp(measured, 0.7 * prior[j], 1.3 * prior[j]);
    } else {
      m.length[j] = prior[j];
    }
  }
  // Left and right limbs are one length (the mean): a person is symmetric, a fit is not.
  for (std::size_t j = 4; j < 8; ++j) {
    const double mean = 0.5 * (m.length[j] + m.length[j + 4]);
    m.length[j] = m.length[j + 4] = mean;
  }
  for (std::size_t j = 12; j < 16; ++j) {
    const double mean = 0.5 * (m.length[j] + m.length[j + 4]);
    m.length[j] = m.length[j + 4] = mean;
  }
  if (m.frames >= estimate_frames) m.held = true;
}

}  // namespace mimic::tracking
