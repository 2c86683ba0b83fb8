#include "firmware/simulate/kinect_mapping.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"

namespace mimic::simulate {
namespace {

enum class Side { none, left, right };

struct Name {
  Side side = Side::none;
  std::string stem;  // lower case, letters and digits, side word removed
};

// "mixamorig:LeftForeArm" -> (left, "forearm"); "LHipJoint" -> (left, "hipjoint");
// "Bip01 R UpperArm" -> (right, "upperarm"); "hand_l" -> (left, "hand").
Name parse_name(std::string raw) {
  if (auto c = raw.rfind(':'); c != std::string::npos) raw = raw.substr(c + 1);
  Name n;
  // Split into words at separators and lower-to-upper case changes.
  std::vector<std::string> words;
  std::string cur;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const char c = raw[i];
    if (!std::isalnum(static_cast<unsigned char>(c))) {
      if (!cur.empty()) words.push_back(cur), cur.clear();
      continue;
    }
    // A word starts at an upper-case letter after a lower-case one ("LeftArm") or at the last
    // capital of a run followed by lower case ("LHip" -> "L", "Hip").
    const auto up = [&](std::size_t k) {
      return std::isupper(static_cast<unsigned char>(raw[k])) != 0;
    };
    const auto low = [&](std::size_t k) {
      return std::islower(static_cast<unsigned char>(raw[k])) != 0;
    };
    if (up(i) && !cur.empty() && i > 0 &&
        (low(i - 1) || (up(i - 1) && i + 1 < raw.size() && low(i + 1))))
      words.push_back(cur), cur.clear();
    cur += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (!cur.empty()) words.push_back(cur);
  std::vector<std::string> kept;
  for (std::size_t k = 0; k < words.size(); ++k) {
    const std::string& w = words[k];
    if (w == "left" || w == "l")
      n.side = Side::left;
    else if (w == "right" || w == "r")
      n.side = Side::right;
    else if (w == "mixamorig" || w == "bip01" || w == "bip001" || w == "character1")
      continue;
    else
      kept.push_back(w);
  }
  for (const auto& w : kept) n.stem += w;
  return n;
}

bool helper(const std::string& stem) {
  return stem.find("twist") != std::string::npos || stem.find("roll") != std::string::npos;
}

bool contains_any(const std::string& s, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (s.find(k) != std::string::npos) return true;
  return false;
}

struct Tree {
  const BvhClip& clip;
  std::vector<Name> names;
  explicit Tree(const BvhClip& c) : clip(c) {
    for (const auto& j : c.joints) names.push_back(parse_name(j.name));
  }
  // Joint ids are ints (-1: none) as BvhJoint::parent holds them.
  const BvhJoint& joint(int j) const { return clip.joints[to_size(j)]; }
  const Name& name(int j) const { return names[to_size(j)]; }
  std::vector<int> children(int j) const {
    std::vector<int> out;
    for (std::size_t k = 0; k < clip.joints.size(); ++k)
      if (clip.joints[k].parent == j) out.push_back(static_cast<int>(k));
    return out;
  }
  int parent_skipping_helpers(int j) const {
    int p = joint(j).parent;
    while (p >= 0 && helper(name(p).stem)) p = joint(p).parent;
    return p;
  }
  // The first child (skipping helpers), preferring one whose stem has a key.
  int child(int j, std::initializer_list<const char*> prefer) const {
    std::vector<int> kids = children(j);
    for (int k : kids)
      if (helper(name(k).stem) && !joint(k).end_site) return child(k, prefer);
    for (int k : kids)
      if (contains_any(name(k).stem, prefer)) return k;
    return kids.empty() ? -1 : kids.front();
  }
  int find(Side side, std::initializer_list<const char*> keys,
           std::initializer_list<const char*> exact,
           std::initializer_list<const char*> exclude) const {
    for (std::size_t k = 0; k < names.size(); ++k) {
      const Name& n = names[k];
      if (n.side != side || clip.joints[k].end_site || helper(n.stem)) continue;
      if (contains_any(n.stem, exclude)) continue;
      bool hit = contains_any(n.stem, keys);
      for (const char* e : exact) hit = hit || n.stem == e;
      if (hit) return static_cast<int>(k);
    }
    return -1;
  }
  std::vector<int> path_to_root(int j) const {
    std::vector<int> p;
    for (; j >= 0; j = joint(j).parent) p.push_back(j);
    return p;
  }
  int common_ancestor(int a, int b) const {
    const auto pa = path_to_root(a), pb = path_to_root(b);
    for (int x : pa)
      if (std::find(pb.begin(), pb.end(), x) != pb.end()) return x;
    return -1;
  }
};

using Sources = std::vector<std::pair<int, double>>;

std::string describe(const BvhClip& clip, const Sources& s) {
  std::string out;
  for (const auto& [j, w] : s) {
    if (!out.empty()) out += " + ";
    const std::string& name = clip.joints[to_size(j)].name;
    out += w == 1.0 ? name : fmt::format("{:.2f} {}", w, name);
  }
  return out;
}

// P[j]: the rest position of BVH joint j (an int id, as the tree and the sources hold them).
const Eigen::Vector3d& position(const std::vector<Eigen::Vector3d>& P, int j) {
  return P[to_size(j)];
}

// The point at arc-length fraction `s` of the polyline through `chain` (rest positions).
Sources along(const std::vector<int>& chain, const std::vector<Eigen::Vector3d>& P, double s) {
  double total = 0;
  for (std::size_t k = 1; k < chain.size(); ++k)
    total += (position(P, chain[k]) - position(P, chain[k - 1])).norm();
  double want = s * total;
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const double len = (position(P, chain[k]) - position(P, chain[k - 1])).norm();
    if (want <= len && len > 0) {
      const double t = want / len;
      if (t < 0.005) return {{chain[k - 1], 1.0}};
      if (t > 0.995) return {{chain[k], 1.0}};
      return {{chain[k - 1], 1 - t}, {chain[k], t}};
    }
    want -= len;
  }
  return {{chain.back(), 1.0}};
}

}  // namespace

KinectMapping map_to_kinect(const BvhClip& clip) {
  const Tree tree(clip);
  std::vector<std::string> missing;
  KinectMapping m;
  auto set = [&](Joint j, const Sources& s) {
    m.sources[to_size(index(j))] = s;
    m.description[to_size(index(j))] = describe(clip, s);
  };
  int elbow[2], wrist[2], shoulder[2], knee[2], hip[2], ankle[2];
  const Side sides[2] = {Side::left, Side::right};
  const char* side_name[2] = {"left", "right"};
  for (int s = 0; s < 2; ++s) {
    elbow[s] =
        tree.find(sides[s], {"forearm", "elbow", "lowerarm", "lowarm"}, {}, {"hand", "finger"});
    knee[s] = tree.find(sides[s], {"knee", "shin", "calf", "lowerleg", "lowleg"}, {"leg"},
                        {"up", "thigh"});
    if (elbow[s] < 0)
      missing.push_back(fmt::format(
          "{} elbow (a joint named like {}ForeArm, {}Elbow or {}LowerArm)", side_name[s],
          s ? "Right" : "Left", s ? "Right" : "Left", s ? "Right" : "Left"));
    if (knee[s] < 0)
      missing.push_back(fmt::format(
          "{} knee (a joint named like {}Leg, {}Knee, {}Shin or {}LowerLeg)", side_name[s],
          s ? "Right" : "Left", s ? "Right" : "Left", s ? "Right" : "Left", s ? "Right" : "Left"));
  }
  const int head = tree.find(Side::none, {}, {"head"}, {});
  if (head < 0) missing.push_back("head (a joint named Head)");
  for (int s = 0; s < 2; ++s) {
    if (elbow[s] >= 0) {
      shoulder[s] = tree.parent_skipping_helpers(elbow[s]);
      wrist[s] = tree.child(elbow[s], {"hand", "wrist"});
      if (shoulder[s] < 0)
        missing.push_back(fmt::format("{} shoulder (the elbow's parent)", side_name[s]));
      if (wrist[s] < 0)
        missing.push_back(fmt::format("{} wrist (a child of the elbow)", side_name[s]));
    }
    if (knee[s] >= 0) {
      hip[s] = tree.parent_skipping_helpers(knee[s]);
      ankle[s] = tree.child(knee[s], {"foot", "ankle"});
      if (hip[s] < 0) missing.push_back(fmt::format("{} hip (the knee's parent)", side_name[s]));
      if (ankle[s] < 0)
        missing.push_back(fmt::format("{} ankle (a child of the knee)", side_name[s]));
    }
  }
  if (!missing.empty())
    throw Error(fmt::format("{}: cannot map this skeleton to the Kinect joints; missing: {}",
                            clip.path.string(), fmt::join(missing, "; ")));

  const JointFrames rest = bvh_rest_pose(clip);
  std::vector<Eigen::Vector3d> P;
  for (const auto& f : rest) P.push_back(f.translation());

  const Joint J_sh[2] = {Joint::ShoulderLeft, Joint::ShoulderRight};
  const Joint J_el[2] = {Joint::ElbowLeft, Joint::ElbowRight};
  const Joint J_wr[2] = {Joint::WristLeft, Joint::WristRight};
  const Joint J_ha[2] = {Joint::HandLeft, Joint::HandRight};
  const Joint J_hi[2] = {Joint::HipLeft, Joint::HipRight};
  const Joint J_kn[2] = {Joint::KneeLeft, Joint::KneeRight};
  const Joint J_an[2] = {Joint::AnkleLeft, Joint::AnkleRight};
  const Joint J_fo[2] = {Joint::FootLeft, Joint::FootRight};
  for (int s = 0; s < 2; ++s) {
    set(J_sh[s], {{shoulder[s], 1.0}});
    set(J_el[s], {{elbow[s], 1.0}});
    set(J_wr[s], {{wrist[s], 1.0}});
    const std::vector<int> fingers = tree.children(wrist[s]);
    if (fingers.empty()) {
      set(J_ha[s], {{wrist[s], 1.0}});
    } else {
      Sources hand = {{wrist[s], 0.5}};
      for (int f : fingers) hand.push_back({f, 0.5 / static_cast<double>(fingers.size())});
      set(J_ha[s], hand);
    }
    set(J_hi[s], {{hip[s], 1.0}});
    set(J_kn[s], {{knee[s], 1.0}});
    set(J_an[s], {{ankle[s], 1.0}});
    const int toe = tree.child(ankle[s], {"toe", "ball"});
    set(J_fo[s], {{toe >= 0 ? toe : ankle[s], 1.0}});
  }
  const int hip_center = tree.common_ancestor(hip[0], hip[1]);
  set(Joint::HipCenter, {{hip_center, 1.0}});
  const int head_end = tree.child(head, {"end", "top"});
  set(Joint::Head, head_end >= 0 ? Sources{{head, 0.5}, {head_end, 0.5}} : Sources{{head, 1.0}});

  // The spine chain from HipCenter up to the head; ShoulderCenter where it passes the shoulders.
  std::vector<int> chain = tree.path_to_root(head);
  const auto it = std::find(chain.begin(), chain.end(), hip_center);
  if (it == chain.end())
    throw Error(clip.path.string() +
                ": cannot map this skeleton to the Kinect joints; missing: a spine chain from the "
                "hips to the head");
  chain.erase(it + 1, chain.end());
  std::reverse(chain.begin(), chain.end());
  const Eigen::Vector3d mid = 0.5 * (position(P, shoulder[0]) + position(P, shoulder[1]));
  double best = 1e300, best_s = 1.0, total = 0, run = 0;
  for (std::size_t k = 1; k < chain.size(); ++k)
    total += (position(P, chain[k]) - position(P, chain[k - 1])).norm();
  for (std::size_t k = 1; k < chain.size() && total > 0; ++k) {
    const Eigen::Vector3d a = position(P, chain[k - 1]), b = position(P, chain[k]);
    const double len = (b - a).norm();
    const double t = len > 0 ? std::clamp((mid - a).dot(b - a) / (len * len), 0.0, 1.0) : 0.0;
    const double d = (a + t * (b - a) - mid).norm();
    if (d < best) best = d, best_s = (run + t * len) / total;
    run += len;
  }
  set(Joint::ShoulderCenter, chain.size() > 1 ? along(chain, P, best_s) : Sources{{head, 1.0}});
  set(Joint::Spine, chain.size() > 1 ? along(chain, P, 0.2 * best_s) : Sources{{hip_center, 1.0}});
  return m;
}

KinectJoints kinect_joints(const KinectMapping& mapping, const JointFrames& frames) {
  KinectJoints J = KinectJoints::Zero();
  for (int j = 0; j < kJointCount; ++j)
    for (const auto& [b, w] : mapping.sources[to_size(j)])
      J.row(j) += w * frames[to_size(b)].translation().transpose();
  return J;
}

}  // namespace mimic::simulate
