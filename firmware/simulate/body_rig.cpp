#include "firmware/simulate/body_rig.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"

namespace mimic::simulate {
namespace {

using geometry::Vertices;
using Vec3 = Eigen::Vector3d;

// Anthropometric heights as fractions of stature (Drillis & Contini 1966).
constexpr double kShoulderHeight = 0.818, kHipHeight = 0.51, kHipCenterHeight = 0.53,
                 kKneeHeight = 0.285, kAnkleHeight = 0.045, kHeadHeight = 0.935;
constexpr int kSmoothingIterations =
    12;  // weight smoothing over the surface (about 12 edges' reach)
// Arm segment lengths (upper arm, forearm, to the Kinect hand point) as fractions of stature.
constexpr double kUpperArm = 0.186, kForearm = 0.146, kHandPoint = 0.05, kHandLength = 0.108;

// Rotates/reflects the mesh into the canonical frame and scales it to the height.
Vertices canonical_vertices(const geometry::TriMesh& mesh, double height_mm) {
  const Vec3 lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
  const Vec3 ext = hi - lo;
  int up = 0;
  ext.maxCoeff(&up);
  int a = (up + 1) % 3, b = (up + 2) % 3;
  const int lateral = ext[a] >= ext[b] ? a : b, forward = ext[a] >= ext[b] ? b : a;
  const double s = height_mm / ext[up];
  Vertices V(mesh.V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    V(i, 0) = (mesh.V(i, lateral) - 0.5 * (lo[lateral] + hi[lateral])) * s;
    V(i, 1) = (mesh.V(i, up) - lo[up]) * s;
    V(i, 2) = (mesh.V(i, forward) - 0.5 * (lo[forward] + hi[forward])) * s;
  }
  // Facing: toes stick out forward of the ankles.
  double toe = 0, ankle = 0;
  int nt = 0, na = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double h = V(i, 1) / height_mm;
    if (h < 0.02)
      toe += V(i, 2), ++nt;
    else if (h > 0.05 && h < 0.1)
      ankle += V(i, 2), ++na;
  }
  const bool flip = nt > 0 && na > 0 && toe / nt < ankle / na;
  if (flip) V.col(2) *= -1;
  // Centre x on the head (the bounding box is lopsided when the arms or legs are).
  double head_x = 0;
  int nh = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (V(i, 1) > 0.92 * height_mm) head_x += V(i, 0), ++nh;
  if (nh > 0) V.col(0).array() -= head_x / nh;
  // Keep a proper rotation (no mirror image): the swap of axes and the flip decide the sign of x.
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(0, lateral) = 1;
  M(1, up) = 1;
  M(2, forward) = flip ? -1 : 1;
  if (M.determinant() < 0) V.col(0) *= -1;
  return V;
}

// Surface distances from one vertex along the mesh's edges (Dijkstra), and each vertex's
// predecessor on its shortest path (-1: none), per vertex as V's rows are.
//   distance  #V
//   previous  #V
struct Geodesic {
  Eigen::VectorXd distance;
  Eigen::VectorXi previous;
};

// The vertices sharing an edge with each vertex (#V lists), in F's order.
std::vector<std::vector<int>> vertex_neighbours(Eigen::Index vertex_count,
                                                const geometry::Faces& F) {
  std::vector<std::vector<int>> adjacent(to_size(vertex_count));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      adjacent[to_size(F(f, k))].push_back(F(f, (k + 1) % 3));
      adjacent[to_size(F(f, (k + 1) % 3))].push_back(F(f, k));
    }
  return adjacent;
}

// A body made of parts (eyes, teeth, a head or hands modelled apart) is joined where its parts
// come closest: each component other than the largest gets an edge from its vertex nearest to the
// rest of the body, so surface distances reach every vertex.
void join_components(const Vertices& V, std::vector<std::vector<int>>& adjacent) {
  const auto n = adjacent.size();
  std::vector<int> component(n, -1);
  std::vector<std::vector<int>> members;
  for (std::size_t start = 0; start < n; ++start) {
    if (component[start] >= 0) continue;
    const int c = static_cast<int>(members.size());
    members.emplace_back();
    std::vector<int> stack = {static_cast<int>(start)};
    component[start] = c;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      members.back().push_back(i);
      for (const int j : adjacent[to_size(i)])
        if (component[to_size(j)] < 0) component[to_size(j)] = c, stack.push_back(j);
    }
  }
  if (members.size() < 2) return;
  std::size_t largest = 0;
  for (std::size_t c = 1; c < members.size(); ++c)
    if (members[c].size() > members[largest].size()) largest = c;
  for (std::size_t c = 0; c < members.size(); ++c) {
    if (c == largest) continue;
    double best = 1e300;
    int a = -1, b = -1;
    for (const int i : members[c])
      for (std::size_t j = 0; j < n; ++j) {
        if (component[j] == static_cast<int>(c)) continue;
        const double d = (V.row(i) - V.row(static_cast<Eigen::Index>(j))).squaredNorm();
        if (d < best) best = d, a = i, b = static_cast<int>(j);
      }
    adjacent[to_size(a)].push_back(b);
    adjacent[to_size(b)].push_back(a);
  }
}

Geodesic geodesic_from(const Vertices& V, const geometry::Faces& F, int source) {
  std::vector<std::vector<int>> adjacent = vertex_neighbours(V.rows(), F);
  join_components(V, adjacent);
  Geodesic g{Eigen::VectorXd::Constant(V.rows(), 1e300), Eigen::VectorXi::Constant(V.rows(), -1)};
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  g.distance[source] = 0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > g.distance[i]) continue;
    for (const int j : adjacent[to_size(i)]) {
      const double dj = d + (V.row(i) - V.row(j)).norm();
      if (dj < g.distance[j]) g.distance[j] = dj, g.previous[j] = i, queue.push({dj, j});
    }
  }
  return g;
}

// Centroid of the vertices inside a sphere (the point moves towards the middle of a limb); with
// `g`, only vertices whose surface distance is within `radius` of `g_near` (the same limb).
Vec3 local_centroid(const Vertices& V, Vec3 p, double radius, int iterations, double side = 0,
                    const Eigen::VectorXd* g = nullptr, double g_near = 0) {
  for (int it = 0; it < iterations; ++it) {
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const Vec3 v = V.row(i);
      if (side != 0 && v.x() * side <= 0) continue;
      if (g && std::abs((*g)[i] - g_near) > radius) continue;
      if ((v - p).squaredNorm() < radius * radius) sum += v, ++n;
    }
    if (n == 0) break;
    p = sum / n;
  }
  return p;
}

// Centroid of a horizontal band of one side (side +1 left, -1 right) within |x| < max_x.
Vec3 band_centroid(const Vertices& V, double y, double half, double side, double max_x) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Vec3 v = V.row(i);
    if (std::abs(v.y() - y) > half || v.x() * side <= 0 || std::abs(v.x()) > max_x) continue;
    sum += v, ++n;
  }
  if (n == 0) return {side * 0.05 * max_x, y, 0};
  return sum / n;
}

// What the landmarks below cannot place, refused rather than rigged wrongly (a cartoon's belly
// wider than its shoulders, a head alone): each arm stays on its side and does not fold back on
// itself, and two legs stand apart at knee height.
void check_arm(const KinectJoints& J, double side, double H) {
  const bool left = side > 0;
  const auto at = [&](Joint l, Joint r) { return Vec3(J.row(index(left ? l : r)).transpose()); };
  const Vec3 shoulder = at(Joint::ShoulderLeft, Joint::ShoulderRight),
             elbow = at(Joint::ElbowLeft, Joint::ElbowRight),
             wrist = at(Joint::WristLeft, Joint::WristRight);
  const char* name = left ? "left" : "right";
  if (elbow.x() * side < 0.03 * H || wrist.x() * side < 0.03 * H)
    throw Error(
        fmt::format("body mesh: the {} arm found runs to the other side of the body "
                    "(elbow at x = {:.0f} mm, wrist at {:.0f} mm): not a standing human "
                    "with arms apart that this rig can place",
                    name, elbow.x(), wrist.x()));
  if ((elbow - shoulder).norm() + (wrist - elbow).norm() > 1.5 * (wrist - shoulder).norm() ||
      (wrist - shoulder).norm() < 0.2 * H)
    throw Error(
        fmt::format("body mesh: the {} arm found folds back on itself or is shorter than "
                    "a fifth of the height: not a standing human with arms apart that "
                    "this rig can place",
                    name));
}

void check_legs(const Vertices& V, double H) {
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (std::abs(V(i, 1) - kKneeHeight * H) < 0.01 * H && std::abs(V(i, 0)) < 0.015 * H)
      throw Error(
          fmt::format("body mesh: no gap between two legs at knee height ({:.0f} mm): not "
                      "a standing human this rig can place",
                      kKneeHeight * H));
}

// The joints from landmarks: legs and torso at anthropometric heights; each arm along the surface
// path from its fingertip (the vertex of that side farthest from the pelvis over the surface, so a
// spread leg or a hand resting on the hip cannot be mistaken for it) at the segment lengths.
KinectJoints place_joints(const Vertices& V, double H, const Geodesic& G) {
  KinectJoints J;
  auto set = [&](Joint j, const Vec3& p) { J.row(index(j)) = p.transpose(); };
  const double torso_x = 0.13 * H;
  for (double side : {1.0, -1.0}) {
    const bool left = side > 0;
    const Vec3 hip = band_centroid(V, kHipHeight * H, 0.01 * H, side, torso_x);
    const Vec3 knee = band_centroid(V, kKneeHeight * H, 0.01 * H, side, 0.2 * H);
    const Vec3 ankle = band_centroid(V, kAnkleHeight * H, 0.01 * H, side, 0.2 * H);
    Vec3 foot = Vec3::Zero();
    int nf = 0;
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const Vec3 v = V.row(i);
      if (v.y() < 0.03 * H && v.x() * side > 0 && v.z() > ankle.z()) foot += v, ++nf;
    }
    foot = nf ? Vec3(foot / nf) : Vec3(ankle + Vec3(0, 0, 0.05 * H));
    foot.y() = std::max(foot.y(), 0.02 * H);
    // Below the shoulders: a head or an ear is never a fingertip, however far it is.
    int tip = -1;
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      if (V(i, 0) * side > 0 && V(i, 1) > kKneeHeight * H && V(i, 1) < kShoulderHeight * H &&
          G.distance[i] < 1e299 && (tip < 0 || G.distance[i] > G.distance[tip]))
        tip = static_cast<int>(i);
    if (tip < 0)
      throw Error("body mesh: no arm found on the " + std::string(left ? "left" : "right"));
    // The point of the fingertip's surface path `length` back from the tip, moved inside the limb.
    auto on_arm = [&](double length) {
      int i = tip;
      while (G.previous[i] >= 0 && G.distance[tip] - G.distance[i] < length) i = G.previous[i];
      return local_centroid(V, V.row(i).transpose(), 0.04 * H, 2, side, &G.distance, G.distance[i]);
    };
    Vec3 shoulder(side * 0.105 * H, kShoulderHeight * H, 0);
    shoulder.z() = band_centroid(V, kShoulderHeight * H, 0.01 * H, side, torso_x).z();
    shoulder = local_centroid(V, shoulder, 0.05 * H, 2, side);
    // The arm's own length: along the path from the fingertip to where it passes the shoulder
    // (a stylized body's arms are not 44 % of its height); the segments keep their proportions.
    double arm = 0, nearest = 1e300;
    for (int i = tip; i >= 0; i = G.previous[i])
      if (const double d = (V.row(i).transpose() - shoulder).norm(); d < nearest)
        nearest = d, arm = G.distance[tip] - G.distance[i];
    arm = std::clamp(arm, 0.3 * H, 0.5 * H) / (kUpperArm + kForearm + kHandLength);
    set(left ? Joint::HipLeft : Joint::HipRight, hip);
    set(left ? Joint::KneeLeft : Joint::KneeRight, knee);
    set(left ? Joint::AnkleLeft : Joint::AnkleRight, ankle);
    set(left ? Joint::FootLeft : Joint::FootRight, foot);
    set(left ? Joint::ShoulderLeft : Joint::ShoulderRight, shoulder);
    set(left ? Joint::ElbowLeft : Joint::ElbowRight, on_arm((kHandLength + kForearm) * arm));
    set(left ? Joint::WristLeft : Joint::WristRight, on_arm(kHandLength * arm));
    set(left ? Joint::HandLeft : Joint::HandRight, on_arm((kHandLength - kHandPoint) * arm));
    check_arm(J, side, H);
  }
  check_legs(V, H);
  const double torso_z = 0.5 * (band_centroid(V, kHipCenterHeight * H, 0.01 * H, 1, torso_x).z() +
                                band_centroid(V, kHipCenterHeight * H, 0.01 * H, -1, torso_x).z());
  const double chest_z =
      0.5 * (J(index(Joint::ShoulderLeft), 2) + J(index(Joint::ShoulderRight), 2));
  const Vec3 hc(0, kHipCenterHeight * H, torso_z);
  const Vec3 sc(0, 0.5 * (J(index(Joint::ShoulderLeft), 1) + J(index(Joint::ShoulderRight), 1)),
                chest_z);
  set(Joint::HipCenter, hc);
  set(Joint::ShoulderCenter, sc);
  set(Joint::Spine, hc + 0.2 * (sc - hc));
  // The head joint in the middle of the head (between the ears), not of whatever the centroid of
  // a ball finds there (man.off's fell 45 mm behind it, into the back of the skull).
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (std::abs(V(i, 1) - kHeadHeight * H) < 0.03 * H && std::abs(V(i, 0)) < 0.1 * H) {
      lo = lo.cwiseMin(V.row(i).transpose());
      hi = hi.cwiseMax(V.row(i).transpose());
    }
  if (lo.x() > hi.x()) throw Error("body mesh: no head found at the top");
  set(Joint::Head, Vec3(0.5 * (lo.x() + hi.x()), kHeadHeight * H, 0.5 * (lo.z() + hi.z())));
  return J;
}

// Nearest point parameter on segment a-b.
double segment_t(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  return l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
}

Vertices vertex_normals(const Vertices& V, const geometry::Faces& F) {
  Vertices N = Vertices::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Vec3 n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n.transpose();
  }
  // Orient outwards: the signed volume of a closed outward mesh is positive.
  double volume = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    volume += Vec3(V.row(F(f, 0))).dot(Vec3(V.row(F(f, 1))).cross(Vec3(V.row(F(f, 2)))));
  if (volume < 0) N *= -1;
  N.rowwise().normalize();
  return N;
}

// A bone may weigh a vertex only when the vertex's surface distance from the pelvis lies within the
// bone's own range (its joints' nearest vertices', widened by `margin`): a hand resting on the hip
// is near the hip's vertices in space but far from them along the surface.
void weigh(BodyRig& rig, const Geodesic& G, double margin) {
  // Per joint (or the bone ending there), indexed as the columns of W below.
  using PerJoint = Eigen::Array<double, kJointCount, 1>;
  using JointFlags = Eigen::Array<bool, kJointCount, 1>;
  const Vertices N = vertex_normals(rig.V, rig.F);
  PerJoint g_joint = PerJoint::Zero();
  for (int j = 0; j < kJointCount; ++j) {
    Eigen::Index nearest = 0;
    (rig.V.rowwise() - rig.joints.row(j)).rowwise().squaredNorm().minCoeff(&nearest);
    g_joint[j] = G.distance[nearest];
  }
  // Per vertex and bone (#V by kJointCount): first the two nearest bones' weights, then smoothed.
  Eigen::MatrixXf W = Eigen::MatrixXf::Zero(rig.V.rows(), kJointCount);
  for (Eigen::Index i = 0; i < rig.V.rows(); ++i) {
    const Vec3 p = rig.V.row(i), n = N.row(i);
    // Distances to the bones whose surface-distance range admits this vertex.
    PerJoint d = PerJoint::Zero();
    JointFlags visible = JointFlags::Constant(false);
    double nearest = 1e300;
    int b_nearest = -1;
    for (int b = 1; b < kJointCount; ++b) {
      d[b] = 1e300;
      const int parent = kJointParent[to_size(b)];
      const double g = G.distance[i], g0 = g_joint[parent], g1 = g_joint[b];
      if (g < std::min(g0, g1) - margin || g > std::max(g0, g1) + margin) continue;
      const Vec3 a = rig.joints.row(parent), c = rig.joints.row(b);
      const Vec3 r = p - (a + segment_t(p, a, c) * (c - a));
      d[b] = r.norm();
      visible[b] = r.dot(n) >= -0.2 * d[b];  // else the bone lies beyond this vertex's own surface
      if (d[b] < nearest) nearest = d[b], b_nearest = b;
    }
    if (b_nearest < 0) {  // off every range (a stray part): the nearest bone in space
      for (int b = 1; b < kJointCount; ++b) {
        const Vec3 a = rig.joints.row(kJointParent[to_size(b)]), c = rig.joints.row(b);
        d[b] = (p - (a + segment_t(p, a, c) * (c - a))).norm();
        if (b_nearest < 0 || d[b] < nearest) nearest = d[b], b_nearest = b;
      }
      visible.fill(false);
    }
    // The two nearest visible bones not much farther than the nearest one (so a fingertip whose
    // normal faces away from its own bone still follows the hand, not the other hand).
    double d1 = 1e300, d2 = 1e300;
    int b1 = b_nearest, b2 = b_nearest;
    for (int b = 1; b < kJointCount; ++b) {
      if (!visible[b] || d[b] > 2.0 * nearest + 0.02 * rig.joints(index(Joint::Head), 1)) continue;
      if (d[b] < d1)
        d2 = d1, b2 = b1, d1 = d[b], b1 = b;
      else if (d[b] < d2)
        d2 = d[b], b2 = b;
    }
    if (d1 > 1e299) d1 = nearest, b1 = b_nearest;
    const double r = d2 < 1e299 ? std::pow(d1 / std::max(d2, 1e-9), 8) : 0.0;
    W(i, b1) += static_cast<float>(1 / (1 + r));
    W(i, b2) += static_cast<float>(r / (1 + r));
  }
  // Where neighbouring vertices chose different pairs of bones the skin would tear when posed:
  // average each vertex's weights with its neighbours' along the surface a few times (so a hand
  // resting on the hip still shares nothing with it), then keep the kInfluences largest.
  const std::vector<std::vector<int>> adjacent = vertex_neighbours(rig.V.rows(), rig.F);
  Eigen::MatrixXf next(W.rows(), W.cols());
  for (int iteration = 0; iteration < kSmoothingIterations; ++iteration) {
    for (Eigen::Index i = 0; i < W.rows(); ++i) {
      const std::vector<int>& around = adjacent[to_size(i)];
      Eigen::RowVectorXf mean = Eigen::RowVectorXf::Zero(kJointCount);
      for (const int j : around) mean += W.row(j);
      next.row(i) =
          around.empty() ? W.row(i) : (0.5f * W.row(i) + 0.5f * mean / around.size()).eval();
    }
    W.swap(next);
  }
  rig.bone.resize(to_size(rig.V.rows()));
  rig.weight.resize(to_size(rig.V.rows()));
  for (Eigen::Index i = 0; i < W.rows(); ++i) {
    std::array<int, kJointCount> order;
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + kInfluences, order.end(),
                      [&](int a, int b) { return W(i, a) > W(i, b); });
    float sum = 0;
    for (std::size_t k = 0; k < kInfluences; ++k) sum += W(i, order[k]);
    auto& bone = rig.bone[to_size(i)];
    auto& weight = rig.weight[to_size(i)];
    for (std::size_t k = 0; k < kInfluences; ++k) {
      // Bone 0 (HipCenter's self-loop) never carries weight; an unused slot points at bone 1.
      const bool used = W(i, order[k]) > 0 && order[k] > 0;
      bone[k] = static_cast<std::uint8_t>(used ? order[k] : 1);
      weight[k] = used ? W(i, order[k]) / sum : 0.0f;
    }
  }
}

void apply_girth(BodyRig& rig, double girth) {
  if (girth == 1.0) return;
  for (Eigen::Index i = 0; i < rig.V.rows(); ++i) {
    const std::uint8_t b = rig.bone[to_size(i)][0];
    const Vec3 a = rig.joints.row(kJointParent[b]), c = rig.joints.row(b), p = rig.V.row(i);
    const Vec3 q = a + segment_t(p, a, c) * (c - a);
    rig.V.row(i) = (q + girth * (p - q)).transpose();
  }
  // Keep the soles on the floor.
  const double floor = rig.V.col(1).minCoeff();
  rig.V.col(1).array() -= floor;
  rig.joints.col(1).array() -= floor;
}

Eigen::Matrix3d min_arc(const Vec3& from, const Vec3& to) {
  if (from.norm() < 1e-9 || to.norm() < 1e-9) return Eigen::Matrix3d::Identity();
  return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

// An orthonormal frame from an up direction and a left direction (columns left, up, forward).
Eigen::Matrix3d frame(const Vec3& up, const Vec3& left) {
  const Vec3 u = up.normalized();
  const Vec3 l = (left - left.dot(u) * u).normalized();
  Eigen::Matrix3d F;
  F.col(0) = l;
  F.col(1) = u;
  F.col(2) = l.cross(u);
  return F;
}

}  // namespace

BodyRig rig_body(const geometry::TriMesh& mesh, const BodyOptions& options) {
  if (mesh.V.rows() < 100 || mesh.F.rows() < 100)
    throw Error(fmt::format("body mesh: {} vertices, {} triangles; a human body needs more",
                            mesh.V.rows(), mesh.F.rows()));
  if (!(options.height_mm >= 1199.999 && options.height_mm <= 2000.001))
    throw error_at("--height", fmt::format("{} m: expected a person's height, 1.2 .. 2.0 m",
                                           options.height_mm / 1000));
  if (!(options.girth >= 0.799999 && options.girth <= 1.200001))
    throw error_at("--girth", fmt::format("{} is outside 0.8 .. 1.2", options.girth));
  BodyRig rig;
  rig.V = canonical_vertices(mesh, options.height_mm);
  rig.F = mesh.F;
  const double H = options.height_mm;
  // The pelvis vertex the surface distances start from.
  Eigen::Index pelvis = 0;
  (rig.V.rowwise() - Eigen::RowVector3d(0, kHipCenterHeight * H, 0))
      .rowwise()
      .squaredNorm()
      .minCoeff(&pelvis);
  const Geodesic G = geodesic_from(rig.V, rig.F, static_cast<int>(pelvis));
  rig.joints = place_joints(rig.V, H, G);
  weigh(rig, G, 0.08 * H);
  apply_girth(rig, options.girth);
  return rig;
}

RigPose pose_rig(const BodyRig& rig, const KinectJoints& T) {
  const KinectJoints& R0 = rig.joints;
  auto row = [](const KinectJoints& M, Joint j) { return Vec3(M.row(index(j))); };
  const Eigen::Matrix3d pelvis = frame(row(T, Joint::Spine) - row(T, Joint::HipCenter),
                                       row(T, Joint::HipLeft) - row(T, Joint::HipRight)) *
                                 frame(row(R0, Joint::Spine) - row(R0, Joint::HipCenter),
                                       row(R0, Joint::HipLeft) - row(R0, Joint::HipRight))
                                     .transpose();
  const Eigen::Matrix3d chest = frame(row(T, Joint::ShoulderCenter) - row(T, Joint::Spine),
                                      row(T, Joint::ShoulderLeft) - row(T, Joint::ShoulderRight)) *
                                frame(row(R0, Joint::ShoulderCenter) - row(R0, Joint::Spine),
                                      row(R0, Joint::ShoulderLeft) - row(R0, Joint::ShoulderRight))
                                    .transpose();
  RigPose pose;
  pose.rotation[0] = pelvis;
  pose.joints.row(0) = T.row(0);
  for (int j = 1; j < kJointCount; ++j) {
    const int p = kJointParent[to_size(j)];
    // The frame this bone swings from: the pelvis or chest for bones leaving the torso's joints,
    // else the parent bone's rotation.
    Eigen::Matrix3d base;
    if (p == index(Joint::HipCenter))
      base = pelvis;
    else if (p == index(Joint::Spine) || p == index(Joint::ShoulderCenter))
      base = chest;
    else
      base = pose.rotation[to_size(p)];
    const Vec3 rest = Vec3(R0.row(j)) - Vec3(R0.row(p));
    const Vec3 target = Vec3(T.row(j)) - Vec3(T.row(p));
    Eigen::Matrix3d& rotation = pose.rotation[to_size(j)];
    rotation = min_arc(base * rest, target) * base;
    pose.joints.row(j) = pose.joints.row(p) + (rotation * rest).transpose();
  }
  return pose;
}

void skin(const BodyRig& rig, const RigPose& pose, Vertices& out) {
  out.resize(rig.V.rows(), 3);
  // Per bone: x' = R (x - rest parent) + posed parent, as a 3x4 affine map.
  std::array<Eigen::Matrix<double, 3, 4>, kJointCount> M;
  for (std::size_t b = 1; b < kJointCount; ++b) {
    const int p = kJointParent[b];
    M[b].leftCols<3>() = pose.rotation[b];
    M[b].col(3) = Vec3(pose.joints.row(p)) - pose.rotation[b] * Vec3(rig.joints.row(p));
  }
  for (Eigen::Index i = 0; i < rig.V.rows(); ++i) {
    const Eigen::Vector4d x(rig.V(i, 0), rig.V(i, 1), rig.V(i, 2), 1.0);
    const auto& b = rig.bone[to_size(i)];
    const auto& w = rig.weight[to_size(i)];
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < kInfluences; ++k)
      if (w[k] > 0) y += w[k] * (M[b[k]] * x);
    out.row(i) = y.transpose();
  }
}

}  // namespace mimic::simulate
