#include "firmware/simulate/bvh.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"
#include "firmware/core/index.hpp"
#include "firmware/core/log.hpp"

namespace mimic::simulate {
namespace {

// Far beyond a real skeleton (a full-body capture with fingers has about 70 joints, 10 deep).
constexpr int kMaxBvhDepth = 64;
constexpr std::size_t kMaxBvhJoints = 1024;
// Offsets and positions in the clip's unit (cm or m), angles in degrees: 1e6 covers them all.
constexpr double kMaxMagnitude = 1e6;

struct Token {
  std::string text;
  int line = 0;
};

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    out.push_back({text.substr(i, j - i), line});
    i = j;
  }
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

class Parser {
 public:
  Parser(const std::string& text, std::string name)
      : tokens_(tokenize(text)), name_(std::move(name)) {}

  BvhClip parse() {
    BvhClip clip;
    expect("HIERARCHY");
    const Token& root = next();
    if (lower(root.text) != "root") fail(root, "expected ROOT, found '" + root.text + "'");
    parse_joint(clip, -1, false, 1);
    std::size_t channels = 0;
    for (const BvhJoint& j : clip.joints) channels += j.channels.size();
    expect("MOTION");
    expect("Frames:");
    const Token& frames_tok = next();
    const double frames = number(frames_tok);
    if (frames < 1 || frames != std::floor(frames) || frames > 1e7)
      fail(frames_tok, "expected a positive frame count, found '" + frames_tok.text + "'");
    expect("Frame");
    expect("Time:");
    const Token& ft = next();
    clip.frame_time = number(ft);
    if (!(clip.frame_time > 0 && clip.frame_time < 10)) fail(ft, "frame time must be in (0, 10) s");
    const auto n = static_cast<Eigen::Index>(frames);
    const std::size_t available = tokens_.size() - pos_;
    if (available < to_size(n) * channels) {
      const std::size_t complete = channels ? available / channels : 0;
      const int line = pos_ < tokens_.size() ? tokens_.back().line : ft.line;
      throw Error(
          fmt::format("{}:{}: the header promises {} frames of {} values, the file holds "
                      "{} complete frames",
                      name_, line, n, channels, complete));
    }
    clip.motion.resize(n, static_cast<Eigen::Index>(channels));
    for (Eigen::Index f = 0; f < n; ++f)
      for (Eigen::Index c = 0; c < clip.motion.cols(); ++c)
        clip.motion(f, c) = bounded(next(), "a channel value");
    // Exporters miscount now and then (Boxing_Toes.bvh holds one frame more than it declares):
    // whole extra frames are ignored with a warning, anything else is an error.
    const std::size_t extra = tokens_.size() - pos_;
    if (extra > 0 && (channels == 0 || extra % channels != 0))
      fail(tokens_[pos_],
           fmt::format("{} values after the last of {} frames of {} values", extra, n, channels));
    if (extra > 0)
      log::warn("{}:{}: {} more frames than the header's {}; ignored", name_, tokens_[pos_].line,
                extra / channels, n);
    return clip;
  }

 private:
  [[noreturn]] void fail(const Token& t, const std::string& what) const {
    throw Error(fmt::format("{}:{}: {}", name_, t.line, what));
  }
  const Token& next() {
    if (pos_ >= tokens_.size()) {
      const int line = tokens_.empty() ? 1 : tokens_.back().line;
      throw Error(fmt::format("{}:{}: unexpected end of file", name_, line));
    }
    return tokens_[pos_++];
  }
  void expect(const std::string& word) {
    const Token& t = next();
    if (lower(t.text) != lower(word)) fail(t, "expected '" + word + "', found '" + t.text + "'");
  }
  double number(const Token& t) const {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(t.text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.text.size() || !std::isfinite(v))
      fail(t, "expected a number, found '" + t.text + "'");
    return v;
  }
  Eigen::Vector3d offset() {
    expect("OFFSET");
    Eigen::Vector3d o;
    for (int k = 0; k < 3; ++k) o[k] = bounded(next(), "an offset");
    return o;
  }

  // A number a skeleton can use: finite and within kMaxMagnitude (1e300 offsets would turn every
  // pose into infinities downstream).
  double bounded(const Token& t, const char* what) const {
    const double v = number(t);
    if (std::abs(v) > kMaxMagnitude)
      fail(t, fmt::format("{} of {} (expected at most {:g} in magnitude)", what, t.text,
                          kMaxMagnitude));
    return v;
  }

  // Recursive on the hierarchy's nesting, which `depth` bounds (a deep file would overflow the
  // stack otherwise); the joint count bounds the work.
  void parse_joint(BvhClip& clip, int parent, bool end_site, int depth) {
    if (depth > kMaxBvhDepth)
      fail(tokens_[pos_ - 1], fmt::format("joints nested more than {} deep", kMaxBvhDepth));
    if (clip.joints.size() >= kMaxBvhJoints)
      fail(tokens_[pos_ - 1], fmt::format("more than {} joints", kMaxBvhJoints));
    BvhJoint j;
    j.parent = parent;
    j.end_site = end_site;
    if (end_site) {
      expect("Site");
      j.name = clip.joints[to_size(parent)].name + "_End";
    } else {
      j.name = next().text;
    }
    const Token& brace = next();
    if (brace.text != "{") fail(brace, "expected '{' after joint '" + j.name + "'");
    j.offset = offset();
    const int index = static_cast<int>(clip.joints.size());
    if (!end_site) {
      expect("CHANNELS");
      const Token& count_tok = next();
      const double count = number(count_tok);
      if (count < 0 || count > 6 || count != std::floor(count))
        fail(count_tok, "a joint has 0 to 6 channels");
      std::size_t first = 0;
      for (const BvhJoint& o : clip.joints) first += o.channels.size();
      j.first_channel = first;
      for (int k = 0; k < static_cast<int>(count); ++k) j.channels.push_back(channel(next()));
    }
    clip.joints.push_back(j);
    while (true) {
      const Token& t = next();
      const std::string w = lower(t.text);
      if (w == "}") return;
      if (end_site)
        fail(t, "expected '}' closing End Site of '" + clip.joints[to_size(parent)].name + "'");
      if (w == "joint")
        parse_joint(clip, index, false, depth + 1);
      else if (w == "end")
        parse_joint(clip, index, true, depth + 1);
      else
        fail(t,
             "expected JOINT, End Site or '}' in joint '" + j.name + "', found '" + t.text + "'");
    }
  }

  BvhChannel channel(const Token& t) const {
    const std::string w = lower(t.text);
    static const char* names[] = {"xposition", "yposition", "zposition",
                                  "xrotation", "yrotation", "zrotation"};
    for (int k = 0; k < 6; ++k)
      if (w == names[k]) return static_cast<BvhChannel>(k);
    fail(t, "unknown channel '" + t.text + "' (expected X/Y/Z position or rotation)");
  }

  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::string name_;
};

struct LocalPose {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

LocalPose local_pose(const BvhJoint& j, const double* values) {
  LocalPose p;
  p.translation = j.offset;
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    const double v = values ? values[j.first_channel + c] : 0.0;
    switch (j.channels[c]) {
      case BvhChannel::Xposition:
        p.translation.x() += v;
        break;
      case BvhChannel::Yposition:
        p.translation.y() += v;
        break;
      case BvhChannel::Zposition:
        p.translation.z() += v;
        break;
      case BvhChannel::Xrotation:
        p.rotation *=
            Eigen::Quaterniond(Eigen::AngleAxisd(v * M_PI / 180, Eigen::Vector3d::UnitX()));
        break;
      case BvhChannel::Yrotation:
        p.rotation *=
            Eigen::Quaterniond(Eigen::AngleAxisd(v * M_PI / 180, Eigen::Vector3d::UnitY()));
        break;
      case BvhChannel::Zrotation:
        p.rotation *=
            Eigen::Quaterniond(Eigen::AngleAxisd(v * M_PI / 180, Eigen::Vector3d::UnitZ()));
        break;
    }
  }
  return p;
}

JointFrames compose(const BvhClip& clip, const std::vector<LocalPose>& local) {
  JointFrames g(clip.joints.size());
  for (std::size_t k = 0; k < clip.joints.size(); ++k) {
    Eigen::Isometry3d l = Eigen::Isometry3d::Identity();
    l.linear() = local[k].rotation.toRotationMatrix();
    l.translation() = local[k].translation;
    const int p = clip.joints[k].parent;
    g[k] = p < 0 ? l : g[to_size(p)] * l;
  }
  return g;
}

}  // namespace

BvhClip parse_bvh(const std::string& text, const std::string& name) {
  BvhClip clip = Parser(text, name).parse();
  clip.path = name;
  return clip;
}

BvhClip read_bvh(const std::filesystem::path& path) {
  return parse_bvh(read_regular_file(path, input_limit::motion), path.string());
}

JointFrames bvh_rest_pose(const BvhClip& clip) {
  std::vector<LocalPose> local;
  for (const BvhJoint& j : clip.joints) local.push_back(local_pose(j, nullptr));
  return compose(clip, local);
}

JointFrames bvh_pose(const BvhClip& clip, double seconds) {
  if (clip.frame_count() == 0) return bvh_rest_pose(clip);
  const double f = std::clamp(seconds / clip.frame_time, 0.0, double(clip.frame_count() - 1));
  const int i0 = static_cast<int>(std::floor(f));
  const int i1 = std::min(i0 + 1, clip.frame_count() - 1);
  const double a = f - i0;
  const Eigen::MatrixXd& m = clip.motion;
  const Eigen::RowVectorXd r0 = m.row(i0), r1 = m.row(i1);  // contiguous, as local_pose reads
  std::vector<LocalPose> local;
  for (const BvhJoint& j : clip.joints) {
    const LocalPose p0 = local_pose(j, r0.data()), p1 = local_pose(j, r1.data());
    LocalPose p;
    p.rotation = p0.rotation.slerp(a, p1.rotation);
    p.translation = (1 - a) * p0.translation + a * p1.translation;
    local.push_back(p);
  }
  return compose(clip, local);
}

}  // namespace mimic::simulate
