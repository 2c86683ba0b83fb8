// The one TOML reader of mimic (toml++ is compiled here only: it is slow to compile).
#include "firmware/config/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <string_view>

#include <fmt/format.h>
#include <toml++/toml.h>
#include <Eigen/Geometry>

#include "firmware/config/toml_limits.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"

#ifndef MIMIC_DEFAULT_SAMPLES_DIR
#define MIMIC_DEFAULT_SAMPLES_DIR "/usr/share/mimic/samples"
#endif

namespace mimic::config {
namespace fs = std::filesystem;

namespace {

// Every TOML file goes through here: a regular file of bounded size (no FIFO, device or huge
// file), its nesting bounded before toml++ recurses into it.
toml::table parse_toml_file(const fs::path& file) {
  const std::string text = read_regular_file(file, input_limit::config);
  check_toml_limits(text, file.string());
  return toml::parse(text, file.string());
}

}  // namespace

std::string Where::str() const {
  if (line <= 0) return file;
  return fmt::format("{}:{}:{}", file, line, column);
}

void Diagnostics::error(const Where& where, std::string message) {
  items.push_back({where, std::move(message)});
}

std::string Diagnostics::str() const {
  std::string out;
  for (const auto& d : items) out += d.where.str() + ": " + d.message + "\n";
  return out;
}

std::string AxisMask::str() const {
  std::string s;
  if (x) s += 'x';
  if (y) s += 'y';
  if (z) s += 'z';
  return s.empty() ? "-" : s;
}

int Character::handle_index(const std::string& handle_name) const {
  for (std::size_t i = 0; i < handles.size(); ++i)
    if (handles[i].name == handle_name) return static_cast<int>(i);
  return -1;
}

bool Preset::anchors_handle(const std::string& handle) const {
  for (const auto& a : anchors)
    if (a == handle) return true;
  return false;
}

LoadOptions default_load_options() {
  LoadOptions o;
  const char* samples = std::getenv("MIMIC_SAMPLES");
  o.variables["MIMIC_SAMPLES"] = samples && *samples ? samples : MIMIC_DEFAULT_SAMPLES_DIR;
  const char* cache = std::getenv("MIMIC_CACHE");
  o.variables["MIMIC_CACHE"] =
      cache && *cache ? std::string(cache) : o.variables["MIMIC_SAMPLES"] + "/caches";
  return o;
}

namespace {

// Reads typed values out of one parsed file, reporting each problem at its line and column.
class Reader {
 public:
  Reader(const fs::path& file, const LoadOptions& options, Diagnostics& diag)
      : file_(fs::absolute(file).lexically_normal()), options_(options), diag_(diag) {}

  const fs::path& file() const { return file_; }
  Where at_file() const { return {file_.string(), 0, 0}; }
  Where at(const toml::node& n) const {
    const auto& s = n.source();
    if (s.begin.line == 0) return {file_.string(), 1, 1};
    return {file_.string(), static_cast<int>(s.begin.line), static_cast<int>(s.begin.column)};
  }
  void error(const Where& w, std::string message) { diag_.error(w, std::move(message)); }

  std::optional<toml::table> parse() {
    try {
      return parse_toml_file(file_);
    } catch (const Error& e) {
      // The diagnostic names the file already: the reason alone.
      std::string reason = e.what();
      if (const std::string prefix = file_.string() + ": "; reason.starts_with(prefix))
        reason.erase(0, prefix.size());
      error(at_file(),
            fmt::format("cannot read the file: {} (expected an existing TOML file)", reason));
      return std::nullopt;
    } catch (const toml::parse_error& e) {
      const auto& b = e.source().begin;
      error({file_.string(), static_cast<int>(b.line), static_cast<int>(b.column)},
            fmt::format("TOML syntax error: {}", e.description()));
      return std::nullopt;
    }
  }

  // Flags keys not in `allowed` (typos would otherwise be silently ignored).
  void only_keys(const toml::table& t, std::initializer_list<std::string_view> allowed,
                 std::string_view context) {
    for (const auto& [key, node] : t) {
      bool ok = false;
      for (auto a : allowed) ok = ok || key.str() == a;
      if (!ok) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        error(at(node), fmt::format("unknown key '{}' in {} (expected one of: {})", key.str(),
                                    context, list));
      }
    }
  }

  std::optional<std::string> string(const toml::table& t, std::string_view key, bool required,
                                    std::string_view context) {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) error(at(t), fmt::format("{} needs '{}' (a string)", context, key));
      return std::nullopt;
    }
    if (auto v = n->value<std::string>()) return *v;
    error(at(*n), fmt::format("'{}' must be a string", key));
    return std::nullopt;
  }

  std::optional<double> number(const toml::table& t, std::string_view key, double lo, double hi,
                               bool required, std::string_view context) {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) error(at(t), fmt::format("{} needs '{}' (a number)", context, key));
      return std::nullopt;
    }
    return number_of(*n, key, lo, hi);
  }

  std::optional<double> number_of(const toml::node& n, std::string_view key, double lo, double hi) {
    std::optional<double> v;
    if (n.is_integer()) v = static_cast<double>(n.as_integer()->get());
    if (n.is_floating_point()) v = n.as_floating_point()->get();
    if (!v) {
      error(at(n), fmt::format("'{}' must be a number in [{}, {}]", key, lo, hi));
      return std::nullopt;
    }
    if (!std::isfinite(*v) || *v < lo || *v > hi) {
      error(at(n), fmt::format("'{}' is {} (expected a number in [{}, {}])", key, *v, lo, hi));
      return std::nullopt;
    }
    return v;
  }

  std::optional<std::int64_t> integer(const toml::table& t, std::string_view key, std::int64_t lo,
                                      std::int64_t hi, bool required, std::string_view context) {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) error(at(t), fmt::format("{} needs '{}' (an integer)", context, key));
      return std::nullopt;
    }
    auto v = n->value_exact<std::int64_t>();
    if (!v) {
      error(at(*n), fmt::format("'{}' must be an integer in [{}, {}]", key, lo, hi));
      return std::nullopt;
    }
    if (*v < lo || *v > hi) {
      error(at(*n), fmt::format("'{}' is {} (expected an integer in [{}, {}])", key, *v, lo, hi));
      return std::nullopt;
    }
    return v;
  }

  std::optional<bool> boolean(const toml::table& t, std::string_view key) {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (auto v = n->value_exact<bool>()) return *v;
    error(at(*n), fmt::format("'{}' must be true or false", key));
    return std::nullopt;
  }

  // [x, y, z] of numbers.
  std::optional<Eigen::Vector3d> vec3(const toml::node& n, std::string_view key, double lo,
                                      double hi) {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) {
      error(at(n), fmt::format("'{}' must be an array of 3 numbers [x, y, z]", key));
      return std::nullopt;
    }
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      auto v = number_of(*a->get(static_cast<std::size_t>(i)), key, lo, hi);
      if (!v) return std::nullopt;
      out[i] = *v;
    }
    return out;
  }

  // "${VAR}" expanded, then relative to this file's folder.
  std::optional<fs::path> path(const toml::node& n, std::string_view key) {
    auto s = n.value<std::string>();
    if (!s || s->empty()) {
      error(at(n), fmt::format("'{}' must be a non-empty path string", key));
      return std::nullopt;
    }
    std::string out;
    for (std::size_t i = 0; i < s->size();) {
      if (s->compare(i, 2, "${") == 0) {
        auto close = s->find('}', i);
        if (close == std::string::npos) {
          error(at(n), fmt::format("'{}': unterminated '${{' in \"{}\"", key, *s));
          return std::nullopt;
        }
        std::string var = s->substr(i + 2, close - i - 2);
        auto it = options_.variables.find(var);
        if (it == options_.variables.end()) {
          std::string known;
          for (const auto& [k, v] : options_.variables) known += (known.empty() ? "" : ", ") + k;
          error(at(n), fmt::format("'{}': unknown variable ${{{}}} (expected one of: {})", key, var,
                                   known));
          return std::nullopt;
        }
        out += it->second;
        i = close + 1;
      } else {
        out += (*s)[i++];
      }
    }
    fs::path p(out);
    if (p.is_relative()) p = file_.parent_path() / p;
    return p.lexically_normal();
  }

  std::optional<fs::path> path(const toml::table& t, std::string_view key, bool required,
                               std::string_view context) {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) error(at(t), fmt::format("{} needs '{}' (a path)", context, key));
      return std::nullopt;
    }
    return path(*n, key);
  }

  std::optional<Joint> joint(const toml::node& n, std::string_view key) {
    auto s = n.value<std::string>();
    if (s) {
      if (auto j = joint_from_name(*s)) return j;
    }
    std::string names;
    for (auto name : kJointNames) names += (names.empty() ? "" : ", ") + std::string(name);
    error(at(n), fmt::format("'{}': {} is not a Kinect joint (expected one of: {})", key,
                             s ? "\"" + *s + "\"" : std::string("this value"), names));
    return std::nullopt;
  }

  // A sub-table [key]; nullptr (and an error when present but not a table) otherwise.
  const toml::table* table(const toml::table& t, std::string_view key) {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    if (const auto* tt = n->as_table()) return tt;
    error(at(*n), fmt::format("'{}' must be a table [{}]", key, key));
    return nullptr;
  }

  // An array of tables [[key]]; empty when absent.
  std::vector<const toml::table*> tables(const toml::table& t, std::string_view key) {
    std::vector<const toml::table*> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) {
      error(at(*n), fmt::format("'{}' must be an array of tables [[{}]]", key, key));
      return out;
    }
    for (const auto& e : *a) {
      if (const auto* tt = e.as_table())
        out.push_back(tt);
      else
        error(at(e), fmt::format("each '{}' entry must be a table [[{}]]", key, key));
    }
    return out;
  }

  // An array of strings; nullopt when absent.
  std::optional<std::vector<std::pair<std::string, const toml::node*>>> strings(
      const toml::table& t, std::string_view key) {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    std::vector<std::pair<std::string, const toml::node*>> out;
    const toml::array* a = n->as_array();
    if (!a) {
      error(at(*n), fmt::format("'{}' must be an array of strings", key));
      return out;
    }
    for (const auto& e : *a) {
      if (auto s = e.value<std::string>())
        out.emplace_back(*s, &e);
      else
        error(at(e), fmt::format("each entry of '{}' must be a string", key));
    }
    return out;
  }

 private:
  fs::path file_;
  const LoadOptions& options_;
  Diagnostics& diag_;
};

// "+x", "-y", ... as a unit vector.
std::optional<Eigen::Vector3d> axis_of(const std::string& s) {
  if (s.size() != 2 || (s[0] != '+' && s[0] != '-')) return std::nullopt;
  int i = s[1] - 'x';
  if (i < 0 || i > 2) return std::nullopt;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  v[i] = s[0] == '+' ? 1.0 : -1.0;
  return v;
}

void read_display_transform(Reader& r, const toml::table& t, DisplayTransform& d) {
  r.only_keys(t, {"up", "facing", "yaw", "margin", "zoom"}, "[display]");
  if (auto v = r.string(t, "up", false, "[display]")) d.up = *v;
  if (auto v = r.string(t, "facing", false, "[display]")) d.facing = *v;
  if (auto v = r.number(t, "yaw", -360, 360, false, "[display]")) d.yaw_degrees = *v;
  if (auto v = r.number(t, "margin", 0, 0.45, false, "[display]")) d.margin = *v;
  if (auto v = r.number(t, "zoom", 0.1, 10, false, "[display]")) d.zoom = *v;
  auto up = axis_of(d.up);
  auto facing = axis_of(d.facing);
  const toml::node* where = t.get("up") ? t.get("up") : static_cast<const toml::node*>(&t);
  if (!up) r.error(r.at(*where), "'up' must be one of +x -x +y -y +z -z");
  if (t.get("facing")) where = t.get("facing");
  if (!facing) r.error(r.at(*where), "'facing' must be one of +x -x +y -y +z -z");
  if (!up || !facing) return;
  if (std::abs(up->dot(*facing)) > 0.5) {
    r.error(r.at(*where),
            fmt::format("'facing' ({}) must be perpendicular to 'up' ({})", d.facing, d.up));
    return;
  }
  // Rows: the model-space directions of the view's x (right), y (up) and z (towards the viewer).
  Eigen::Matrix3d base;
  base.row(0) = up->cross(*facing).transpose();
  base.row(1) = up->transpose();
  base.row(2) = facing->transpose();
  const double a = d.yaw_degrees * M_PI / 180.0;
  Eigen::Matrix3d yaw;
  yaw << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  d.rotation = yaw * base;
}

void read_handle(Reader& r, const toml::table& t, Character& c) {
  r.only_keys(t, {"name", "center", "radius", "vertices", "auto", "rank", "anchor"}, "[[handle]]");
  HandleRegion h;
  h.where = r.at(t);
  if (auto v = r.string(t, "name", true, "[[handle]]")) h.name = *v;
  if (!h.name.empty() && c.handle_index(h.name) >= 0)
    r.error(r.at(*t.get("name")), fmt::format("handle '{}' is defined twice", h.name));
  const bool has_vertices = t.get("vertices") != nullptr;
  const bool is_auto = r.boolean(t, "auto").value_or(false);
  const bool has_center = t.get("center") != nullptr;
  if (has_vertices && (is_auto || has_center || t.get("radius"))) {
    r.error(h.where, fmt::format("handle '{}': give either 'vertices' or a region "
                                 "('center' + 'radius', or 'auto' + 'radius'), not both",
                                 h.name));
  }
  if (has_vertices) {
    h.kind = RegionKind::vertices;
    if (auto p = r.path(t, "vertices", true, "[[handle]]")) h.vertex_file = *p;
  } else {
    h.kind = is_auto ? RegionKind::automatic : RegionKind::sphere;
    if (has_center) {
      if (auto v = r.vec3(*t.get("center"), "center", -1e9, 1e9)) h.center = *v;
      h.has_hint = true;
    } else if (!is_auto) {
      r.error(h.where, fmt::format("handle '{}' needs 'center' = [x, y, z] and 'radius' "
                                   "(or 'vertices' = \"file\", or 'auto' = true)",
                                   h.name));
    }
    if (auto v = r.number(t, "radius", 1e-9, 1e9, true, "handle '" + h.name + "'")) h.radius = *v;
    if (auto v = r.integer(t, "rank", 0, 63, false, "[[handle]]")) {
      if (!is_auto) r.error(r.at(*t.get("rank")), "'rank' is only meaningful with 'auto' = true");
      h.rank = static_cast<int>(*v);
    }
  }
  if (auto v = r.boolean(t, "anchor")) h.anchor = *v;
  c.handles.push_back(std::move(h));
}

Character read_character_table(Reader& r, const toml::table& root) {
  Character c;
  c.file = r.file();
  c.where = r.at_file();
  r.only_keys(root, {"name", "mesh", "cache", "color", "presets", "display", "handle"},
              "a character file");
  if (auto v = r.string(root, "name", true, "a character file")) c.name = *v;
  if (auto p = r.path(root, "mesh", true, "a character file")) c.mesh = *p;
  if (auto p = r.path(root, "cache", true, "a character file")) c.cache = *p;
  c.mesh_where = root.get("mesh") ? r.at(*root.get("mesh")) : r.at_file();
  c.cache_where = root.get("cache") ? r.at(*root.get("cache")) : r.at_file();
  if (const toml::node* n = root.get("color")) {
    if (auto v = r.vec3(*n, "color", 0, 1)) c.color = v->cast<float>();
  }
  if (const toml::table* d = r.table(root, "display")) read_display_transform(r, *d, c.display);
  for (const toml::table* h : r.tables(root, "handle")) read_handle(r, *h, c);
  if (c.handles.empty())
    r.error(r.at_file(), "a character needs at least one [[handle]] (name + region)");
  if (auto list = r.strings(root, "presets")) {
    for (const auto& [s, node] : *list)
      if (auto p = r.path(*node, "presets")) {
        c.presets.push_back(*p);
        c.preset_wheres.push_back(r.at(*node));
      }
  }
  return c;
}

// "xyz", "xy", "z", ... (any order, no repeats), or "" / "-" for none.
std::optional<AxisMask> mask_of(const std::string& s) {
  AxisMask m{false, false, false};
  if (s == "-" || s.empty()) return m;
  for (char ch : s) {
    bool* b = ch == 'x' ? &m.x : ch == 'y' ? &m.y : ch == 'z' ? &m.z : nullptr;
    if (!b || *b) return std::nullopt;
    *b = true;
  }
  return m;
}

void read_filter(Reader& r, const toml::table& t, FilterParams& f) {
  r.only_keys(
      t, {"beta", "gamma", "prediction", "jitter_radius", "max_deviation", "reacquire_seconds"},
      "[filter]");
  if (auto v = r.number(t, "beta", 1e-3, 1, false, "[filter]")) f.beta = *v;
  if (auto v = r.number(t, "gamma", 0, 1, false, "[filter]")) f.gamma = *v;
  if (auto v = r.number(t, "prediction", 0, 10, false, "[filter]")) f.prediction = *v;
  if (auto v = r.number(t, "jitter_radius", 0, 500, false, "[filter]")) f.jitter_radius = *v;
  if (auto v = r.number(t, "max_deviation", 0, 2000, false, "[filter]")) f.max_deviation = *v;
  if (auto v = r.number(t, "reacquire_seconds", 0, 10, false, "[filter]")) f.reacquire_seconds = *v;
}

void read_mapping(Reader& r, const toml::table& t, const Character& c, Preset& p) {
  r.only_keys(t, {"handle", "joint", "joints", "axes", "scale"}, "[[map]]");
  Mapping m;
  m.where = r.at(t);
  if (auto v = r.string(t, "handle", true, "[[map]]")) {
    m.handle = *v;
    if (c.handle_index(m.handle) < 0) {
      std::string names;
      for (const auto& h : c.handles) names += (names.empty() ? "" : ", ") + h.name;
      r.error(r.at(*t.get("handle")),
              fmt::format("'{}' is not a handle of character '{}' (expected one of: {})", m.handle,
                          c.name, names));
    } else if (c.handles[static_cast<std::size_t>(c.handle_index(m.handle))].anchor) {
      r.error(r.at(*t.get("handle")),
              fmt::format("handle '{}' is a fixed anchor of '{}'; it cannot follow a joint",
                          m.handle, c.name));
    }
    for (const auto& other : p.mappings)
      if (other.handle == m.handle)
        r.error(r.at(*t.get("handle")),
                fmt::format("handle '{}' is mapped twice (list several joints in 'joints' "
                            "instead)",
                            m.handle));
  }
  const toml::node* one = t.get("joint");
  const toml::node* many = t.get("joints");
  if ((one != nullptr) == (many != nullptr)) {
    r.error(m.where,
            "[[map]] needs exactly one of 'joint' = \"Name\" or 'joints' = [\"A\", \"B\"]");
  } else if (one) {
    if (auto j = r.joint(*one, "joint")) m.joints.push_back(*j);
  } else if (const toml::array* a = many->as_array(); a && !a->empty()) {
    for (const auto& e : *a)
      if (auto j = r.joint(e, "joints")) m.joints.push_back(*j);
  } else {
    r.error(r.at(*many), "'joints' must be a non-empty array of joint names");
  }
  if (auto s = r.string(t, "axes", false, "[[map]]")) {
    if (auto mask = mask_of(*s))
      m.axes = *mask;
    else
      r.error(r.at(*t.get("axes")),
              fmt::format("'axes' is \"{}\" (expected a subset of \"xyz\", e.g. \"xy\", or \"-\")",
                          *s));
  }
  if (const toml::node* n = t.get("scale")) {
    if (n->is_array()) {
      if (auto v = r.vec3(*n, "scale", -10, 10)) m.scale = *v;
    } else if (auto v = r.number_of(*n, "scale", -10, 10)) {
      m.scale.setConstant(*v);
    }
  }
  p.mappings.push_back(std::move(m));
}

Preset read_preset_table(Reader& r, const toml::table& root, const Character& c) {
  Preset p;
  p.file = r.file();
  p.where = r.at_file();
  r.only_keys(root,
              {"name", "description", "mirror", "reference", "gain", "box_margin", "rest_seconds",
               "filter", "map", "anchors"},
              "a preset file");
  p.name = r.string(root, "name", false, "a preset file").value_or(r.file().stem().string());
  p.description = r.string(root, "description", false, "a preset file").value_or("");
  if (auto v = r.boolean(root, "mirror")) p.mirror = *v;
  if (const toml::node* n = root.get("reference")) {
    if (n->value<std::string>() == "none")
      p.reference.reset();
    else if (auto j = r.joint(*n, "reference"))
      p.reference = *j;
  }
  if (auto v = r.number(root, "gain", 0, 20, false, "a preset file")) p.gain = *v;
  if (auto v = r.number(root, "box_margin", 0, 5, false, "a preset file")) p.box_margin = *v;
  if (auto v = r.number(root, "rest_seconds", 0.05, 10, false, "a preset file"))
    p.rest_seconds = *v;
  if (const toml::table* f = r.table(root, "filter")) read_filter(r, *f, p.filter);
  for (const toml::table* m : r.tables(root, "map")) read_mapping(r, *m, c, p);
  if (auto list = r.strings(root, "anchors")) {
    for (const auto& [name, node] : *list) {
      if (c.handle_index(name) < 0)
        r.error(r.at(*node), fmt::format("'{}' is not a handle of character '{}' (anchors name "
                                         "handles to hold still)",
                                         name, c.name));
      for (const auto& m : p.mappings)
        if (m.handle == name)
          r.error(r.at(*node), fmt::format("handle '{}' is both mapped and anchored (expected "
                                           "one or the other)",
                                           name));
      p.anchors.push_back(name);
    }
  }
  if (p.mappings.empty())
    r.error(r.at_file(), "a preset needs at least one [[map]] (handle <- joint)");
  return p;
}

constexpr std::array<std::pair<ButtonAction, std::string_view>, 7> kActionNames = {{
    {ButtonAction::next_character, "next_character"},
    {ButtonAction::previous_character, "previous_character"},
    {ButtonAction::next_preset, "next_preset"},
    {ButtonAction::previous_preset, "previous_preset"},
    {ButtonAction::reset, "reset"},
    {ButtonAction::installer_view, "installer_view"},
    {ButtonAction::none, "none"},
}};

std::optional<ButtonAction> action_of(const std::string& s) {
  for (const auto& [action, name] : kActionNames)
    if (s == name) return action;
  return std::nullopt;
}

std::optional<ButtonAction> read_action(Reader& r, const toml::table& t, std::string_view key,
                                        std::string_view context) {
  auto s = r.string(t, key, false, context);
  if (!s) return std::nullopt;
  auto a = action_of(*s);
  if (!a)
    r.error(r.at(*t.get(key)),
            fmt::format("'{}' is \"{}\" (expected next_character, previous_character, "
                        "next_preset, previous_preset, reset, installer_view or none)",
                        key, *s));
  return a;
}

std::optional<LineBias> bias_of(const std::string& s) {
  if (s == "as_is") return LineBias::as_is;
  if (s == "disable") return LineBias::disable;
  if (s == "pull_up") return LineBias::pull_up;
  if (s == "pull_down") return LineBias::pull_down;
  return std::nullopt;
}

void read_chord(Reader& r, const toml::table& e, Buttons& b) {
  r.only_keys(e, {"lines", "action"}, "[[buttons.chord]]");
  Chord chord;
  chord.where = r.at(e);
  const toml::node* lines = e.get("lines");
  const toml::array* list = lines ? lines->as_array() : nullptr;
  if (!lines) {
    r.error(chord.where, "[[buttons.chord]] needs 'lines' (the lines of 2 or more buttons)");
  } else if (!list || list->size() < 2) {
    r.error(r.at(*lines), "'lines' must be an array of 2 or more button lines");
  } else {
    for (const auto& n : *list) {
      auto v = n.value_exact<std::int64_t>();
      bool is_button = false;
      for (const auto& btn : b.buttons) is_button = is_button || (v && btn.line == *v);
      if (!v) {
        r.error(r.at(n), "each entry of 'lines' must be a line number");
      } else if (!is_button) {
        r.error(r.at(n), fmt::format("line {} is not a button's (expected the line of a "
                                     "[[buttons.button]]; give it action = \"none\" if it "
                                     "only serves in chords)",
                                     *v));
      } else if (std::find(chord.lines.begin(), chord.lines.end(), *v) != chord.lines.end()) {
        r.error(r.at(n), fmt::format("line {} is listed twice in this chord", *v));
      } else {
        chord.lines.push_back(static_cast<int>(*v));
      }
    }
  }
  if (!e.get("action")) r.error(chord.where, "[[buttons.chord]] needs 'action'");
  if (auto a = read_action(r, e, "action", "[[buttons.chord]]")) chord.action = *a;
  std::vector<int> sorted = chord.lines;
  std::sort(sorted.begin(), sorted.end());
  for (const auto& other : b.chords) {
    std::vector<int> o = other.lines;
    std::sort(o.begin(), o.end());
    if (o == sorted && !sorted.empty())
      r.error(chord.where, "this chord's lines are already another chord's");
  }
  b.chords.push_back(std::move(chord));
}

void read_buttons(Reader& r, const toml::table& t, Buttons& b) {
  r.only_keys(t,
              {"chip", "active_low", "bias", "debounce_ms", "long_press_ms", "led_line",
               "led_active_low", "button", "chord"},
              "[buttons]");
  b.configured = true;
  b.where = r.at(t);
  if (auto v = r.string(t, "chip", false, "[buttons]")) {
    if (v->empty())
      r.error(r.at(*t.get("chip")),
              "'chip' must name a GPIO chip (e.g. \"gpiochip0\", a path "
              "under /dev, a label or a number)");
    else
      b.chip = *v;
  }
  if (auto v = r.boolean(t, "active_low")) b.active_low = *v;
  if (auto v = r.string(t, "bias", false, "[buttons]")) {
    if (auto bias = bias_of(*v))
      b.bias = *bias;
    else
      r.error(r.at(*t.get("bias")),
              fmt::format("'bias' is \"{}\" (expected pull_up, pull_down, disable or as_is)", *v));
  }
  if (auto v = r.integer(t, "debounce_ms", 0, 1000, false, "[buttons]"))
    b.debounce_ms = static_cast<int>(*v);
  if (auto v = r.integer(t, "long_press_ms", 100, 10000, false, "[buttons]"))
    b.long_press_ms = static_cast<int>(*v);
  if (auto v = r.integer(t, "led_line", 0, 1023, false, "[buttons]"))
    b.led_line = static_cast<int>(*v);
  if (auto v = r.boolean(t, "led_active_low")) b.led_active_low = *v;
  for (const toml::table* e : r.tables(t, "button")) {
    r.only_keys(*e, {"line", "action", "long_action"}, "[[buttons.button]]");
    Button btn;
    btn.where = r.at(*e);
    if (auto v = r.integer(*e, "line", 0, 1023, true, "[[buttons.button]]"))
      btn.line = static_cast<int>(*v);
    for (const auto& other : b.buttons)
      if (other.line == btn.line && e->get("line"))
        r.error(r.at(*e->get("line")), fmt::format("line {} is used by two buttons", btn.line));
    if (b.led_line >= 0 && btn.line == b.led_line && e->get("line"))
      r.error(r.at(*e->get("line")),
              fmt::format("line {} is the LED's (led_line) and cannot be a button too", btn.line));
    if (!e->get("action")) r.error(btn.where, "[[buttons.button]] needs 'action'");
    if (auto a = read_action(r, *e, "action", "[[buttons.button]]")) btn.action = *a;
    btn.long_action = btn.action;
    if (auto a = read_action(r, *e, "long_action", "[[buttons.button]]")) btn.long_action = *a;
    b.buttons.push_back(btn);
  }
  for (const toml::table* e : r.tables(t, "chord")) read_chord(r, *e, b);
}

void read_display(Reader& r, const toml::table& t, Display& d) {
  r.only_keys(t,
              {"backend", "device", "width", "height", "fps", "samples", "hint", "installer_view",
               "frames_dir", "frames_every"},
              "[display]");
  if (auto v = r.string(t, "backend", false, "[display]")) {
    if (*v == "kms" || *v == "surfaceless")
      d.backend = *v;
    else
      r.error(r.at(*t.get("backend")),
              fmt::format("'backend' is \"{}\" (expected \"kms\" or \"surfaceless\")", *v));
  }
  if (auto v = r.string(t, "device", false, "[display]")) d.device = *v;
  if (auto v = r.integer(t, "width", 64, 8192, false, "[display]")) d.width = static_cast<int>(*v);
  if (auto v = r.integer(t, "height", 64, 8192, false, "[display]"))
    d.height = static_cast<int>(*v);
  if (auto v = r.integer(t, "fps", 1, 240, false, "[display]")) d.fps = static_cast<int>(*v);
  if (auto v = r.integer(t, "samples", 0, 16, false, "[display]")) d.samples = static_cast<int>(*v);
  if (auto v = r.boolean(t, "hint")) d.hint = *v;
  if (auto v = r.boolean(t, "installer_view")) d.installer_view = *v;
  if (auto p = r.path(t, "frames_dir", false, "[display]")) {
    d.frames_dir = *p;
    d.frames_where = r.at(*t.get("frames_dir"));
    if (d.backend != "surfaceless")
      r.error(d.frames_where,
              "'frames_dir' needs backend = \"surfaceless\" (frames are read "
              "back from the offscreen surface)");
  }
  if (auto v = r.integer(t, "frames_every", 1, 1000, false, "[display]"))
    d.frames_every = static_cast<int>(*v);
}

void read_tracking(Reader& r, const toml::table& t, Tracking& k) {
  r.only_keys(t, {"x_min", "x_max", "z_min", "z_max", "model"}, "[tracking]");
  k.where = r.at(t);
  if (auto v = r.number(t, "x_min", -10, 10, false, "[tracking]")) k.x_min = *v;
  if (auto v = r.number(t, "x_max", -10, 10, false, "[tracking]")) k.x_max = *v;
  if (auto v = r.number(t, "z_min", 0, 10, false, "[tracking]")) k.z_min = *v;
  if (auto v = r.number(t, "z_max", 0, 10, false, "[tracking]")) k.z_max = *v;
  if (k.x_min >= k.x_max)
    r.error(k.where, fmt::format("the play area's x_min ({}) must be below x_max ({}) (metres "
                                 "across the floor)",
                                 k.x_min, k.x_max));
  if (k.z_min >= k.z_max)
    r.error(k.where, fmt::format("the play area's z_min ({}) must be below z_max ({}) (metres "
                                 "away from the sensor)",
                                 k.z_min, k.z_max));
  if (auto p = r.path(t, "model", false, "[tracking]")) k.model = *p;
}

void read_kinect(Reader& r, const toml::table& t, Kinect& k) {
  r.only_keys(t, {"source", "replay", "device_index", "tilt", "lost_seconds"}, "[kinect]");
  if (auto v = r.string(t, "source", false, "[kinect]")) {
    if (*v == "device" || *v == "replay")
      k.source = *v;
    else
      r.error(r.at(*t.get("source")),
              fmt::format("'source' is \"{}\" (expected \"device\" or \"replay\")", *v));
  }
  if (auto p = r.path(t, "replay", k.source == "replay", "[kinect] with source = \"replay\"")) {
    k.replay = *p;
    k.replay_where = r.at(*t.get("replay"));
  }
  if (auto v = r.integer(t, "device_index", 0, 15, false, "[kinect]"))
    k.device_index = static_cast<int>(*v);
  if (auto v = r.number(t, "tilt", -27, 27, false, "[kinect]")) k.tilt_degrees = *v;
  if (auto v = r.number(t, "lost_seconds", 0, 10, false, "[kinect]")) k.lost_seconds = *v;
}

void read_logging(Reader& r, const toml::table& t, Logging& l) {
  r.only_keys(t, {"level", "journald"}, "[logging]");
  if (auto v = r.string(t, "level", false, "[logging]")) {
    if (*v == "debug" || *v == "info" || *v == "warn" || *v == "error")
      l.level = *v;
    else
      r.error(r.at(*t.get("level")),
              fmt::format("'level' is \"{}\" (expected debug, info, warn or error)", *v));
  }
  if (auto v = r.boolean(t, "journald")) l.journald = *v;
}

}  // namespace

std::string_view action_name(ButtonAction action) {
  for (const auto& [a, name] : kActionNames)
    if (a == action) return name;
  return "none";
}

Character read_character(const fs::path& file, const LoadOptions& options, Diagnostics& diag) {
  Reader r(file, options, diag);
  auto root = r.parse();
  if (!root) {
    Character c;
    c.file = r.file();
    c.where = r.at_file();
    return c;
  }
  return read_character_table(r, *root);
}

Preset read_preset(const fs::path& file, const Character& character, const LoadOptions& options,
                   Diagnostics& diag) {
  Reader r(file, options, diag);
  auto root = r.parse();
  if (!root) {
    Preset p;
    p.file = r.file();
    p.where = r.at_file();
    return p;
  }
  return read_preset_table(r, *root, character);
}

Appliance read_appliance(const fs::path& file, const LoadOptions& options, Diagnostics& diag) {
  Reader r(file, options, diag);
  Appliance a;
  a.file = r.file();
  auto root = r.parse();
  if (!root) return a;
  r.only_keys(*root,
              {"solver", "solver_iterations", "display", "kinect", "tracking", "logging", "buttons",
               "character"},
              "the appliance file");
  if (auto v = r.string(*root, "solver", false, "the appliance file")) {
    if (const std::optional<deform::SolverKind> kind = deform::parse_solver_kind(*v))
      a.solver = *kind;
    else
      r.error(r.at(*root->get("solver")),
              fmt::format("'solver' is \"{}\" (expected \"paper\" or \"arap\")", *v));
  }
  if (auto v = r.integer(*root, "solver_iterations", 1, 100, false, "the appliance file"))
    a.solver_iterations = static_cast<int>(*v);
  if (const toml::table* t = r.table(*root, "display")) read_display(r, *t, a.display);
  if (const toml::table* t = r.table(*root, "kinect")) read_kinect(r, *t, a.kinect);
  if (const toml::table* t = r.table(*root, "logging")) read_logging(r, *t, a.logging);
  if (const toml::table* t = r.table(*root, "tracking")) read_tracking(r, *t, a.tracking);
  if (const toml::table* t = r.table(*root, "buttons")) read_buttons(r, *t, a.buttons);
  for (const toml::table* t : r.tables(*root, "character")) {
    r.only_keys(*t, {"file", "presets"}, "[[character]]");
    ApplianceCharacter ac;
    ac.where = r.at(*t);
    auto path = r.path(*t, "file", true, "[[character]]");
    if (!path) continue;
    ac.character = read_character(*path, options, diag);
    for (const auto& other : a.characters)
      if (!ac.character.name.empty() && other.character.name == ac.character.name)
        r.error(ac.where, fmt::format("character '{}' is listed twice", ac.character.name));
    // Presets: the names listed here (button order), or all of the character's, in its order.
    std::vector<Preset> all;
    for (const auto& pf : ac.character.presets)
      all.push_back(read_preset(pf, ac.character, options, diag));
    if (auto names = r.strings(*t, "presets")) {
      for (const auto& [name, node] : *names) {
        bool found = false;
        for (const auto& p : all)
          if (p.name == name) {
            ac.presets.push_back(p);
            found = true;
          }
        if (!found) {
          std::string known;
          for (const auto& p : all) known += (known.empty() ? "" : ", ") + p.name;
          r.error(r.at(*node), fmt::format("character '{}' has no preset '{}' (expected one of: "
                                           "{})",
                                           ac.character.name, name, known));
        }
      }
    } else {
      ac.presets = std::move(all);
    }
    if (ac.presets.empty())
      r.error(ac.where, fmt::format("character '{}' has no presets (its file lists them in "
                                    "'presets')",
                                    ac.character.name));
    a.characters.push_back(std::move(ac));
  }
  if (a.characters.empty())
    r.error(r.at_file(), "the appliance needs at least one [[character]] (file + presets)");
  return a;
}

namespace {
template <class T, class F>
T throwing(F&& read) {
  Diagnostics diag;
  T out = read(diag);
  if (!diag.ok()) {
    std::string s = diag.str();
    if (!s.empty() && s.back() == '\n') s.pop_back();
    throw Error(s);
  }
  return out;
}
}  // namespace

Character load_character(const fs::path& file, const LoadOptions& options) {
  return throwing<Character>([&](Diagnostics& d) { return read_character(file, options, d); });
}

Preset load_preset(const fs::path& file, const Character& character, const LoadOptions& options) {
  return throwing<Preset>([&](Diagnostics& d) { return read_preset(file, character, options, d); });
}

Appliance load_appliance(const fs::path& file, const LoadOptions& options) {
  return throwing<Appliance>([&](Diagnostics& d) { return read_appliance(file, options, d); });
}

ConfigKind config_kind(const fs::path& file) {
  try {
    const toml::table root = parse_toml_file(file);
    if (root.contains("character")) return ConfigKind::appliance;
    if (root.contains("mesh")) return ConfigKind::character;
    if (root.contains("map")) return ConfigKind::preset;
  } catch (const toml::parse_error&) {
  } catch (const Error&) {  // unreadable: the reader it falls to describes why
  }
  return ConfigKind::unknown;
}

Preset load_preset_named(const Character& character, const std::string& name_or_path,
                         const LoadOptions& options) {
  if (name_or_path.size() > 5 && name_or_path.ends_with(".toml"))
    return load_preset(fs::path(name_or_path), character, options);
  std::string known;
  for (const auto& file : character.presets) {
    Preset p = load_preset(file, character, options);
    if (p.name == name_or_path || file.stem() == name_or_path) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw error_at(character.file.string(),
                 fmt::format("character '{}' has no preset '{}' (expected one of: {})",
                             character.name, name_or_path, known));
}

}  // namespace mimic::config
