#include "firmware/simulate/pose_model.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/smoothstep.hpp"

namespace mimic::simulate {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kMaxElbowFlexion = 150.0 * M_PI / 180.0;
constexpr double kMaxKneeFlexion = 145.0 * M_PI / 180.0;
constexpr double kStanceShare = 0.6;  // of a walk cycle, each foot on the ground

void put(KinectJoints& J, Joint j, const Vec3& p) {
  J.row(index(j)) = p.transpose();
}

// The highest z of the body's surface near height y, within |x| < half_width, less the z of the
// line from `a` to `b` at that height: how far the front of the torso lies before its spine.
double front_at(const geometry::Vertices& V, double y, double band, double half_width,
                const Vec3& a, const Vec3& b, double fallback) {
  double front = -1e300;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (std::abs(V(i, 1) - y) < band && std::abs(V(i, 0)) < half_width)
      front = std::max(front, V(i, 2));
  if (front < -1e299) return fallback;
  const double s = std::abs(b.y() - a.y()) > 1e-9 ? (y - a.y()) / (b.y() - a.y()) : 0.0;
  return front - (a.z() + s * (b.z() - a.z()));
}

// Two-bone inverse kinematics: from the root `a` towards `target` with bones l1 and l2, the middle
// joint bending towards `pole`, flexion at most max_flexion. Returns the middle and end joints.
std::pair<Vec3, Vec3> two_bone(const Vec3& a, const Vec3& target, double l1, double l2,
                               const Vec3& pole, double max_flexion) {
  const Vec3 d = target - a;
  double dist = d.norm();
  const Vec3 u = dist > 1e-9 ? Vec3(d / dist) : Vec3(-Vec3::UnitY());
  // The law of cosines: |end - root|^2 = l1^2 + l2^2 + 2 l1 l2 cos(flexion).
  const double min_reach = std::sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * std::cos(max_flexion));
  dist = std::clamp(dist, min_reach, 0.999 * (l1 + l2));
  const double along = (l1 * l1 - l2 * l2 + dist * dist) / (2 * dist);
  const double out = std::sqrt(std::max(l1 * l1 - along * along, 0.0));
  Vec3 p = pole - pole.dot(u) * u;
  if (p.norm() < 1e-6) p = u.unitOrthogonal();
  p.normalize();
  return {a + along * u + out * p, a + dist * u};
}

// The heading (radians about y) of a rotation: where it turns +z.
double heading(const Mat3& R) {
  const Vec3 f = R * Vec3::UnitZ();
  return std::atan2(f.x(), f.z());
}

}  // namespace

Mat3 rotation(const Vec3& axis, double radians) {
  return Eigen::AngleAxisd(radians, axis.normalized()).toRotationMatrix();
}

BodyMeasures measure_body(const BodyRig& rig) {
  BodyMeasures m;
  const KinectJoints& J = rig.joints;
  const Vec3 hc = joint_at(J, Joint::HipCenter);
  const Eigen::RowVector3d shift(hc.x(), 0, hc.z());
  const geometry::Vertices V = rig.V.rowwise() - shift;
  m.height = rig.V.col(1).maxCoeff() - rig.V.col(1).minCoeff();
  const auto len = [&](Joint a, Joint b) { return (joint_at(J, a) - joint_at(J, b)).norm(); };
  m.upper_arm = 0.5 * (len(Joint::ShoulderLeft, Joint::ElbowLeft) +
                       len(Joint::ShoulderRight, Joint::ElbowRight));
  m.forearm =
      0.5 * (len(Joint::ElbowLeft, Joint::WristLeft) + len(Joint::ElbowRight, Joint::WristRight));
  m.hand =
      0.5 * (len(Joint::WristLeft, Joint::HandLeft) + len(Joint::WristRight, Joint::HandRight));
  m.thigh = 0.5 * (len(Joint::HipLeft, Joint::KneeLeft) + len(Joint::HipRight, Joint::KneeRight));
  m.shin =
      0.5 * (len(Joint::KneeLeft, Joint::AnkleLeft) + len(Joint::KneeRight, Joint::AnkleRight));
  m.foot = 0.5 * (joint_at(J, Joint::FootLeft) - joint_at(J, Joint::AnkleLeft) +
                  joint_at(J, Joint::FootRight) - joint_at(J, Joint::AnkleRight));
  m.foot.x() = 0;  // straight ahead; foot_yaw turns it out
  // The rest skeleton the poses start from, made symmetric and square: a mesh's rest pose may
  // stand mid-stride with its pelvis and chest turned (man.off's are, some 11 degrees), and the
  // poses must not inherit that. Heights and the torso's depth offsets are the rig's; the limbs
  // hang straight.
  const auto mid = [&](Joint l, Joint r) { return Vec3(0.5 * (joint_at(J, l) + joint_at(J, r))); };
  const double hip_half = 0.5 * len(Joint::HipLeft, Joint::HipRight);
  const double shoulder_half = 0.5 * len(Joint::ShoulderLeft, Joint::ShoulderRight);
  const Vec3 hips = mid(Joint::HipLeft, Joint::HipRight) - hc;
  const Vec3 shoulders = mid(Joint::ShoulderLeft, Joint::ShoulderRight) - hc;
  const double ankle_y =
      0.5 * (joint_at(J, Joint::AnkleLeft).y() + joint_at(J, Joint::AnkleRight).y());
  KinectJoints& R = m.rest;
  const auto put_rest = [&](Joint j, const Vec3& p) { R.row(index(j)) = p.transpose(); };
  const auto centre = [&](Joint j) {
    const Vec3 p = joint_at(J, j) - hc;
    return Vec3(0, hc.y() + p.y(), p.z());
  };
  put_rest(Joint::HipCenter, Vec3(0, hc.y(), 0));
  put_rest(Joint::Spine, centre(Joint::Spine));
  put_rest(Joint::ShoulderCenter, centre(Joint::ShoulderCenter));
  put_rest(Joint::Head, centre(Joint::Head));
  for (const double side : {1.0, -1.0}) {
    const bool left = side > 0;
    const Vec3 sh(side * shoulder_half, hc.y() + shoulders.y(), shoulders.z());
    const Vec3 hip(side * hip_half, hc.y() + hips.y(), hips.z());
    const auto [elbow, wrist] = two_bone(sh, sh - Vec3(0, 2 * m.height, 0), m.upper_arm, m.forearm,
                                         Vec3(0, 0, -1), kMaxElbowFlexion);
    put_rest(left ? Joint::ShoulderLeft : Joint::ShoulderRight, sh);
    put_rest(left ? Joint::ElbowLeft : Joint::ElbowRight, elbow);
    put_rest(left ? Joint::WristLeft : Joint::WristRight, wrist);
    put_rest(left ? Joint::HandLeft : Joint::HandRight, wrist - Vec3(0, m.hand, 0));
    const auto [knee, ankle] = two_bone(hip, Vec3(side * hip_half, ankle_y, 0), m.thigh, m.shin,
                                        Vec3(0, 0, 1), kMaxKneeFlexion);
    put_rest(left ? Joint::HipLeft : Joint::HipRight, hip);
    put_rest(left ? Joint::KneeLeft : Joint::KneeRight, knee);
    put_rest(left ? Joint::AnkleLeft : Joint::AnkleRight, ankle);
    put_rest(left ? Joint::FootLeft : Joint::FootRight, ankle + m.foot);
  }
  m.shoulder_half_width = shoulder_half;
  const Vec3 spine = joint_at(R, Joint::Spine), sc = joint_at(R, Joint::ShoulderCenter);
  const double band = 0.015 * m.height, half = 0.5 * m.shoulder_half_width;
  m.chest_front =
      front_at(V, spine.y() + 0.6 * (sc.y() - spine.y()), band, half, spine, sc, 0.07 * m.height);
  m.belly_front =
      front_at(V, spine.y() + 0.15 * (sc.y() - spine.y()), band, half, spine, sc, 0.06 * m.height);
  return m;
}

PoseTargets standing_targets(const BodyMeasures& body) {
  const KinectJoints& J = body.rest;
  const double H = body.height;
  PoseTargets t;
  t.pelvis = joint_at(J, Joint::HipCenter);
  const Joint shoulder[2] = {Joint::ShoulderLeft, Joint::ShoulderRight};
  const Joint hip[2] = {Joint::HipLeft, Joint::HipRight};
  const Joint ankle[2] = {Joint::AnkleLeft, Joint::AnkleRight};
  for (std::size_t s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;  // the person's left is +x
    const Vec3 sh = joint_at(J, shoulder[s]);
    // The hanging wrist clears the hip and the thigh beside it.
    const double x =
        side * std::max(std::abs(sh.x()) + 0.03 * H, std::abs(joint_at(J, hip[s]).x()) + 0.07 * H);
    t.wrist[s] = Vec3(x, sh.y() - 0.97 * (body.upper_arm + body.forearm), sh.z() + 0.01 * H);
    t.elbow_pole[s] = Vec3(side * 0.3, 0, -1);
    t.ankle[s] = joint_at(J, ankle[s]);
    t.knee_pole[s] = Vec3(0, 0, 1);
    t.foot_yaw[s] = side * 0.12;
  }
  settle_pelvis(body, t);
  return t;
}

void settle_pelvis(const BodyMeasures& body, PoseTargets& t, double extension) {
  const double leg = extension * (body.thigh + body.shin);
  const Joint hip[2] = {Joint::HipLeft, Joint::HipRight};
  double drop = 0;
  for (std::size_t s = 0; s < 2; ++s) {
    const Vec3 h = t.pelvis + t.pelvis_rotation * (joint_at(body.rest, hip[s]) -
                                                   joint_at(body.rest, Joint::HipCenter));
    const Vec3 d = h - t.ankle[s];
    const double across = std::hypot(d.x(), d.z());
    const double height = across < leg ? std::sqrt(leg * leg - across * across) : 0.0;
    drop = std::max(drop, d.y() - height);
  }
  t.pelvis.y() -= std::min(drop, 0.5 * leg);
}

KinectJoints pose_joints(const BodyMeasures& body, const PoseTargets& t) {
  const KinectJoints& R = body.rest;
  KinectJoints J = KinectJoints::Zero();
  const Mat3 Rp = t.pelvis_rotation, Rc = Rp * t.spine_rotation, Rh = Rc * t.head_rotation;
  const Vec3 hc = t.pelvis;
  const auto from = [&](Joint j, Joint base) { return Vec3(joint_at(R, j) - joint_at(R, base)); };
  put(J, Joint::HipCenter, hc);
  put(J, Joint::Spine, hc + Rp * from(Joint::Spine, Joint::HipCenter));
  put(J, Joint::HipLeft, hc + Rp * from(Joint::HipLeft, Joint::HipCenter));
  put(J, Joint::HipRight, hc + Rp * from(Joint::HipRight, Joint::HipCenter));
  const Vec3 sc = joint_at(J, Joint::Spine) + Rc * from(Joint::ShoulderCenter, Joint::Spine);
  put(J, Joint::ShoulderCenter, sc);
  put(J, Joint::ShoulderLeft, sc + Rc * from(Joint::ShoulderLeft, Joint::ShoulderCenter));
  put(J, Joint::ShoulderRight, sc + Rc * from(Joint::ShoulderRight, Joint::ShoulderCenter));
  put(J, Joint::Head, sc + Rh * from(Joint::Head, Joint::ShoulderCenter));

  const Joint shoulder[2] = {Joint::ShoulderLeft, Joint::ShoulderRight};
  const Joint elbow[2] = {Joint::ElbowLeft, Joint::ElbowRight};
  const Joint wrist[2] = {Joint::WristLeft, Joint::WristRight};
  const Joint hand[2] = {Joint::HandLeft, Joint::HandRight};
  const Joint hip[2] = {Joint::HipLeft, Joint::HipRight};
  const Joint knee[2] = {Joint::KneeLeft, Joint::KneeRight};
  const Joint ankle[2] = {Joint::AnkleLeft, Joint::AnkleRight};
  const Joint foot[2] = {Joint::FootLeft, Joint::FootRight};
  const double yaw = heading(Rp);
  for (std::size_t s = 0; s < 2; ++s) {
    const auto [e, w] = two_bone(joint_at(J, shoulder[s]), t.wrist[s], body.upper_arm, body.forearm,
                                 t.elbow_pole[s], kMaxElbowFlexion);
    put(J, elbow[s], e);
    put(J, wrist[s], w);
    // The hand continues the forearm, bent about the elbow's hinge axis.
    const Vec3 forearm = (w - e).normalized();
    Vec3 hinge = forearm.cross(t.elbow_pole[s]);
    if (hinge.norm() < 1e-6) hinge = forearm.unitOrthogonal();
    put(J, hand[s], w + rotation(hinge, t.wrist_bend[s]) * forearm * body.hand);
    const auto [k, a] = two_bone(joint_at(J, hip[s]), t.ankle[s], body.thigh, body.shin,
                                 t.knee_pole[s], kMaxKneeFlexion);
    put(J, knee[s], k);
    put(J, ankle[s], a);
    put(J, foot[s], a + rotation(Vec3::UnitY(), yaw + t.foot_yaw[s]) * body.foot);
  }
  return J;
}

PoseTargets blend_targets(const PoseTargets& a, const PoseTargets& b, double s) {
  const auto slerp = [s](const Mat3& x, const Mat3& y) {
    return Eigen::Quaterniond(x).slerp(s, Eigen::Quaterniond(y)).toRotationMatrix();
  };
  const auto lerp = [s](const Vec3& x, const Vec3& y) { return Vec3((1 - s) * x + s * y); };
  PoseTargets t;
  t.pelvis = lerp(a.pelvis, b.pelvis);
  t.pelvis_rotation = slerp(a.pelvis_rotation, b.pelvis_rotation);
  t.spine_rotation = slerp(a.spine_rotation, b.spine_rotation);
  t.head_rotation = slerp(a.head_rotation, b.head_rotation);
  for (std::size_t k = 0; k < 2; ++k) {
    t.wrist[k] = lerp(a.wrist[k], b.wrist[k]);
    t.elbow_pole[k] = lerp(a.elbow_pole[k], b.elbow_pole[k]);
    t.ankle[k] = lerp(a.ankle[k], b.ankle[k]);
    t.knee_pole[k] = lerp(a.knee_pole[k], b.knee_pole[k]);
    t.wrist_bend[k] = (1 - s) * a.wrist_bend[k] + s * b.wrist_bend[k];
    t.foot_yaw[k] = (1 - s) * a.foot_yaw[k] + s * b.foot_yaw[k];
  }
  return t;
}

double stride_length(const BodyMeasures& body) {
  return 0.7 * body.height;
}

PoseTargets walk_targets(const BodyMeasures& body, double phase) {
  PoseTargets t = standing_targets(body);
  const double H = body.height, S = stride_length(body);
  const double reach = 0.2 * S;  // the stance foot from +reach to -reach under the pelvis
  const double cycle = 2 * M_PI * phase;
  std::array<double, 2> forward{};
  for (std::size_t s = 0; s < 2; ++s) {
    double psi = phase + 0.5 * static_cast<double>(s);
    psi -= std::floor(psi);
    double z = 0, lift = 0;
    if (psi < kStanceShare) {
      z = reach * (1 - 2 * psi / kStanceShare);
    } else {
      const double u = (psi - kStanceShare) / (1 - kStanceShare);
      z = -reach + 2 * reach * smoothstep(u);
      lift = 0.05 * H * std::sin(M_PI * u);
    }
    forward[s] = z / reach;
    t.ankle[s].z() += z;
    t.ankle[s].y() += lift;
  }
  // The pelvis bobs twice a cycle, sways over the stance foot and turns with the forward leg.
  const double turn = 0.07 * (forward[1] - forward[0]) * 0.5;
  t.pelvis_rotation = rotation(Vec3::UnitY(), turn);
  t.pelvis.x() += 0.01 * H * std::cos(cycle);
  t.pelvis.y() = joint_at(body.rest, Joint::HipCenter).y();
  settle_pelvis(body, t);
  t.pelvis.y() -= 0.008 * H * (1 + std::cos(2 * cycle));
  t.spine_rotation = rotation(Vec3::UnitY(), -1.6 * turn) * rotation(Vec3::UnitX(), 0.05);
  // Each arm swings against its leg, the forward one a little bent.
  for (std::size_t s = 0; s < 2; ++s) {
    const double swing = -forward[s];
    t.wrist[s].z() += 0.09 * H * swing;
    t.wrist[s].y() += 0.03 * H * std::max(0.0, swing);
  }
  return t;
}

}  // namespace mimic::simulate
