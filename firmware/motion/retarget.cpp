#include "firmware/motion/retarget.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/core/smoothstep.hpp"

namespace mimic::motion {

namespace {

constexpr double kDefaultHeightMm = 1700;
constexpr double kMinHeightMm = 900, kMaxHeightMm = 2300;
constexpr int kHeightWindow = 60;  // frames averaged before the estimate settles

// w of Eq. 5: the rest bbox's extent along the view axes (model units); z the mean of x and y.
Eigen::Vector3d view_extent(const Eigen::Matrix3d& R, const Eigen::RowVector3d& lo,
                            const Eigen::RowVector3d& hi) {
  Eigen::Vector3d vmin = Eigen::Vector3d::Constant(1e300), vmax = -vmin;
  for (int c = 0; c < 8; ++c) {
    Eigen::Vector3d p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                      (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d v = R * p;
    vmin = vmin.cwiseMin(v);
    vmax = vmax.cwiseMax(v);
  }
  Eigen::Vector3d w = vmax - vmin;
  w.z() = 0.5 * (w.x() + w.y());
  return w;
}

}  // namespace

RetargetSetup retarget_precompute(const config::Character& character, const config::Preset& preset,
                                  const Targets& rest_centroids, const Eigen::RowVector3d& rest_min,
                                  const Eigen::RowVector3d& rest_max) {
  if (rest_centroids.rows() != static_cast<Eigen::Index>(character.handles.size()))
    throw error_at(character.file.string(),
                   fmt::format("retarget: {} rest centroids for {} handles", rest_centroids.rows(),
                               character.handles.size()));
  RetargetSetup s;
  s.camera_to_view = Eigen::Vector3d(preset.mirror ? 1.0 : -1.0, 1.0, -1.0).asDiagonal();
  s.view_extent = view_extent(character.display.rotation, rest_min, rest_max);
  if (preset.reference) {
    int k = index(*preset.reference);
    s.reference = preset.mirror ? kJointMirror[static_cast<std::size_t>(k)] : k;
  }
  s.rest_seconds = preset.rest_seconds;
  const double margin = preset.box_margin * (rest_max - rest_min).norm();
  s.box_min = rest_min.array() - margin;
  s.box_max = rest_max.array() + margin;

  const Eigen::Matrix3d to_model = preset.gain * character.display.rotation.transpose() *
                                   s.view_extent.asDiagonal() * s.camera_to_view;
  for (std::size_t h = 0; h < character.handles.size(); ++h) {
    const config::Mapping* map = nullptr;
    for (const auto& m : preset.mappings)
      if (m.handle == character.handles[h].name) map = &m;
    const bool anchor =
        character.handles[h].anchor || preset.anchors_handle(character.handles[h].name);
    if (!map && !anchor) continue;  // free: not part of the solver's handle set
    s.handles.push_back(static_cast<int>(h));
    s.anchor.push_back(anchor || !map);
    std::vector<std::pair<int, double>> row;
    Eigen::Vector3d ms = Eigen::Vector3d::Zero();
    if (map && !anchor) {
      for (Joint j : map->joints) {
        int k = index(j);
        if (preset.mirror) k = kJointMirror[static_cast<std::size_t>(k)];
        row.emplace_back(k, 1.0 / static_cast<double>(map->joints.size()));
      }
      ms = Eigen::Vector3d(map->axes.x, map->axes.y, map->axes.z).cwiseProduct(map->scale);
    }
    s.rows.push_back(std::move(row));
    s.mask_scale.push_back(ms);
    s.to_model.push_back(to_model);
  }
  s.rest.resize(static_cast<Eigen::Index>(s.handles.size()), 3);
  for (std::size_t i = 0; i < s.handles.size(); ++i)
    s.rest.row(static_cast<Eigen::Index>(i)) = rest_centroids.row(s.handles[i]);
  return s;
}

RetargetState make_retarget_state(const RetargetSetup& setup) {
  RetargetState st;
  st.offset.resize(setup.rest.rows(), 3);
  st.offset_at_loss.resize(setup.rest.rows(), 3);
  st.targets.resize(setup.rest.rows(), 3);
  reset(setup, st);
  return st;
}

void reset(const RetargetSetup& setup, RetargetState& st) {
  st.offset.setZero();
  st.offset_at_loss.setZero();
  st.targets = setup.rest;  // same shape: no reallocation
  st.previous.setZero();
  st.have_previous = false;
  st.user = false;
  st.lost_for = 0;
  st.visitor_height = kDefaultHeightMm;
  st.height_samples = 0;
}

std::optional<double> visitor_height_mm(const JointPositions& p, const SkeletonFilter& filter) {
  auto ok = [&](Joint j) { return filter.joints[static_cast<std::size_t>(index(j))].valid; };
  auto bone = [&](Joint a, Joint b) { return (p.row(index(a)) - p.row(index(b))).norm(); };
  for (Joint j :
       {Joint::Head, Joint::ShoulderCenter, Joint::Spine, Joint::HipCenter, Joint::HipLeft,
        Joint::KneeLeft, Joint::AnkleLeft, Joint::HipRight, Joint::KneeRight, Joint::AnkleRight})
    if (!ok(j)) return std::nullopt;
  const double spine = bone(Joint::Head, Joint::ShoulderCenter) +
                       bone(Joint::ShoulderCenter, Joint::Spine) +
                       bone(Joint::Spine, Joint::HipCenter);
  const double leg =
      0.5 * (bone(Joint::HipLeft, Joint::KneeLeft) + bone(Joint::KneeLeft, Joint::AnkleLeft) +
             bone(Joint::HipRight, Joint::KneeRight) + bone(Joint::KneeRight, Joint::AnkleRight));
  return spine + leg + 150.0;
}

namespace {

void update_height(RetargetState& st, const JointPositions& joints, const SkeletonFilter& filter) {
  auto h = visitor_height_mm(joints, filter);
  if (!h || *h < kMinHeightMm || *h > kMaxHeightMm) return;
  st.height_samples = std::min(st.height_samples + 1, kHeightWindow);
  st.visitor_height += (*h - st.visitor_height) / st.height_samples;
}

void ease_to_rest(const RetargetSetup& setup, RetargetState& st, double dt) {
  if (st.user) {  // just lost
    st.user = false;
    st.have_previous = false;
    st.lost_for = 0;
    st.offset_at_loss = st.offset;
  }
  st.lost_for += dt;
  st.offset = (1 - smoothstep(st.lost_for / setup.rest_seconds)) * st.offset_at_loss;
}

void follow(const RetargetSetup& setup, RetargetState& st, const JointPositions& joints,
            const SkeletonFilter& filter) {
  if (!st.user) {  // a new user: fresh size estimate, movement counted from here
    st.user = true;
    st.have_previous = false;
    st.height_samples = 0;
    st.visitor_height = kDefaultHeightMm;
  }
  update_height(st, joints, filter);
  JointPositions rel = joints;
  if (setup.reference) rel.rowwise() -= joints.row(*setup.reference);
  if (st.have_previous) {
    const double inv_u = 1.0 / st.visitor_height;
    for (std::size_t i = 0; i < setup.rows.size(); ++i) {
      Eigen::Vector3d s = Eigen::Vector3d::Zero();  // row i of M S (Eq. 7)
      for (const auto& [k, w] : setup.rows[i]) {
        if (!filter.joints[static_cast<std::size_t>(k)].valid) continue;
        s += w * (rel.row(k) - st.previous.row(k)).transpose();  // Eq. 6
      }
      const Eigen::Vector3d h = inv_u * (setup.to_model[i] * setup.mask_scale[i].cwiseProduct(s));
      st.offset.row(static_cast<Eigen::Index>(i)) += h.transpose();
    }
  }
  st.previous = rel;
  st.have_previous = true;
}

}  // namespace

void retarget_step(const RetargetSetup& setup, RetargetState& st, const JointPositions& joints,
                   const SkeletonFilter& filter, bool user, double dt) {
  if (user)
    follow(setup, st, joints, filter);
  else
    ease_to_rest(setup, st, dt);
  for (Eigen::Index i = 0; i < st.offset.rows(); ++i) {
    if (setup.anchor[static_cast<std::size_t>(i)]) st.offset.row(i).setZero();
    st.targets.row(i) =
        (setup.rest.row(i) + st.offset.row(i)).cwiseMax(setup.box_min).cwiseMin(setup.box_max);
  }
}

}  // namespace mimic::motion
