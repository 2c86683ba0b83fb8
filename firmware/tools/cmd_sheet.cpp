// `mimic sheet CHARACTER --preset P -o sheet.png`: the mapping of a preset drawn as the paper's
// configuration panel (Fig. 3): the character in its display orientation with each handle region
// coloured and named, the visitor's 20-joint stick figure, a line from each joint to the handles
// it drives, with the axis mask and scale written beside it. Drawn on the CPU (support_canvas),
// so it runs on a machine without a GPU.
#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include "firmware/config/config.hpp"
#include "firmware/config/handle_regions.hpp"
#include "firmware/config/validate.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "firmware/core/skeleton.hpp"
#include "firmware/tools/cli_policy.hpp"
#include "firmware/tools/support_canvas.hpp"

namespace mimic::tools {

namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;

struct SheetOptions {
  std::string character;
  std::string preset;
  std::string output = "sheet.png";
  int width = 1600;
  int height = 1000;
};

// Region colours: kHandlePalette, anchors kAnchorColour (support_canvas.hpp).
const Vector3f kInk{0.02f, 0.02f, 0.03f};

// A standing visitor in the SDK's joint order (mm; x the visitor's right, y up), for drawing.
constexpr float kStick[kJointCount][2] = {
    {0, 0},       {0, 110},     {0, 440},   {0, 620},    {-170, 400}, {-300, 180}, {-360, -20},
    {-380, -100}, {170, 400},   {300, 180}, {360, -20},  {380, -100}, {-95, -40},  {-115, -450},
    {-125, -850}, {-165, -910}, {95, -40},  {115, -450}, {125, -850}, {165, -910}};

std::string scale_text(const Eigen::Vector3d& s) {
  if (s.x() == s.y() && s.y() == s.z()) return fmt::format("x{:g}", s.x());
  return fmt::format("x({:g},{:g},{:g})", s.x(), s.y(), s.z());
}

struct Projection {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d centre;
  double scale = 1;
  Vector2f origin;  // pixel of the view-space centre
  Vector3f operator()(const Eigen::Vector3d& model) const {
    const Eigen::Vector3d v = rotation * (model - centre);
    return {origin.x() + static_cast<float>(v.x() * scale),
            origin.y() - static_cast<float>(v.y() * scale), static_cast<float>(v.z() * scale)};
  }
};

// Fits the character's view-space bbox into the box (x0, y0, w, h) of the canvas.
Projection fit(const geometry::TriMesh& mesh, const config::Character& c, float x0, float y0,
               float w, float h) {
  Projection p;
  p.rotation = c.display.rotation;
  const Eigen::MatrixXd view = mesh.V * p.rotation.transpose();
  const Eigen::Vector3d lo = view.colwise().minCoeff(), hi = view.colwise().maxCoeff();
  p.centre = p.rotation.transpose() * (0.5 * (lo + hi));
  const double fill = (1 - 2 * c.display.margin) * c.display.zoom;
  p.scale = fill * std::min(w / (hi.x() - lo.x()), h / (hi.y() - lo.y()));
  p.origin = {x0 + 0.5f * w, y0 + 0.5f * h};
  return p;
}

void draw_mesh(Canvas& canvas, const geometry::TriMesh& mesh, const Projection& proj,
               const std::vector<Vector3f>& vertex_colour) {
  std::vector<Vector3f> screen(static_cast<std::size_t>(mesh.vertex_count()));
  for (int v = 0; v < mesh.vertex_count(); ++v)
    screen[static_cast<std::size_t>(v)] = proj(mesh.V.row(v).transpose());
  const Vector3f light = Vector3f(-0.4f, 0.6f, 0.7f).normalized();
  for (int f = 0; f < mesh.face_count(); ++f) {
    Vector3f p[3], col[3];
    for (int k = 0; k < 3; ++k) p[k] = screen[static_cast<std::size_t>(mesh.F(f, k))];
    // Screen y points down: flip it back for the normal.
    Vector3f a = p[1] - p[0], b = p[2] - p[0];
    a.y() = -a.y();
    b.y() = -b.y();
    const Vector3f n = a.cross(b).normalized();
    const float shade = 0.30f + 0.70f * std::abs(n.dot(light));
    for (int k = 0; k < 3; ++k)
      col[k] = shade * vertex_colour[static_cast<std::size_t>(mesh.F(f, k))];
    draw_triangle(canvas, p, col);
  }
}

// The boxes of the labels drawn so far, so that a new one moves off those it would cover.
struct Placed {
  std::vector<Eigen::AlignedBox2f> boxes;
  bool free(const Eigen::AlignedBox2f& b) const {
    for (const auto& o : boxes)
      if (o.intersects(b)) return false;
    return true;
  }
};

Vector2f label_size(const std::string& text, int scale) {
  return {static_cast<float>(text_width(text, scale) + 4),
          static_cast<float>(text_height(scale) + 2)};
}

// Where a label of `size` wanted at `at` goes: inside the canvas, moved up or down by whole lines
// when it would cover an earlier label. Reserves the place.
Vector2f place(const Canvas& canvas, Placed& placed, const Vector2f& at, const Vector2f& size) {
  auto clamped = [&](Vector2f p) {
    p.x() = std::clamp(p.x(), 2.0f, static_cast<float>(canvas.width) - size.x() - 2);
    p.y() = std::clamp(p.y(), 2.0f, static_cast<float>(canvas.height) - size.y() - 2);
    return p;
  };
  Vector2f out = clamped(at);
  for (int step = 1; step <= 12 && !placed.free({out, out + size}); ++step) {
    const float dy =
        (step % 2 ? 1.0f : -1.0f) * static_cast<float>((step + 1) / 2) * (size.y() + 2);
    out = clamped(at + Vector2f(0, dy));
  }
  placed.boxes.emplace_back(out, out + size);
  return out;
}

// Text with a pale box behind it, so it reads over the mesh and the lines.
void draw_label(Canvas& canvas, const Vector2f& at, const std::string& text, const Vector3f& colour,
                int scale) {
  fill_rect(canvas, at, label_size(text, scale), {1, 1, 1}, 0.8f);
  draw_text(canvas, at + Vector2f(2, 2), text, colour, scale);
}

void run_sheet(const SheetOptions& o) {
  const auto options = config::default_load_options();
  const config::Character character = config::load_character(o.character, options);
  const config::Preset preset = config::load_preset_named(character, o.preset, options);
  const geometry::TriMesh mesh = config::read_rest_mesh(character.mesh);
  const auto regions = config::resolve_handle_regions(character, mesh);
  const auto centroids = config::region_centroids(mesh, regions);

  Canvas canvas = make_canvas(o.width, o.height, {0.93f, 0.93f, 0.95f});
  const float W = static_cast<float>(o.width), H = static_cast<float>(o.height);
  const float top = 70;
  const Projection proj = fit(mesh, character, 20, top, 0.55f * W, H - top - 20);

  // Region colours on the mesh.
  std::vector<Vector3f> colour(static_cast<std::size_t>(mesh.vertex_count()), character.color);
  std::vector<Vector3f> handle_colour(character.handles.size());
  for (std::size_t h = 0; h < character.handles.size(); ++h) {
    const auto& name = character.handles[h].name;
    handle_colour[h] = character.handles[h].anchor || preset.anchors_handle(name)
                           ? kAnchorColour
                           : kHandlePalette[h % std::size(kHandlePalette)];
    for (int v : regions[h]) colour[static_cast<std::size_t>(v)] = handle_colour[h];
  }
  draw_mesh(canvas, mesh, proj, colour);

  // The stick figure, drawn as the motion reaches the screen: mirrored or facing (retarget.hpp).
  const float sx = preset.mirror ? 1.0f : -1.0f;
  const float fig_scale = (H - top - 80) / 1650.0f;
  const Vector2f fig_origin(0.80f * W, top + 20 + 640 * fig_scale);
  auto joint_px = [&](int k) {
    return Vector2f(fig_origin.x() + sx * kStick[k][0] * fig_scale,
                    fig_origin.y() - kStick[k][1] * fig_scale);
  };
  for (int k = 1; k < kJointCount; ++k)
    draw_line(canvas, joint_px(kJointParent[static_cast<std::size_t>(k)]), joint_px(k),
              {0.35f, 0.35f, 0.40f}, 4);
  draw_disc(canvas, joint_px(index(Joint::Head)), 60 * fig_scale, {0.35f, 0.35f, 0.40f});

  // Handle names go beside their handles: placed first, drawn last (over the lines).
  Placed placed;
  std::vector<std::string> handle_text(character.handles.size());
  std::vector<Vector2f> handle_label(character.handles.size());
  for (std::size_t h = 0; h < character.handles.size(); ++h) {
    const Vector3f hp = proj(centroids.row(static_cast<Eigen::Index>(h)).transpose());
    const auto& name = character.handles[h].name;
    bool mapped = false;
    for (const auto& m : preset.mappings) mapped = mapped || m.handle == name;
    handle_text[h] = character.handles[h].anchor || preset.anchors_handle(name) ? name + " (anchor)"
                     : mapped                                                   ? name
                                                                                : name + " (free)";
    handle_label[h] =
        place(canvas, placed, {hp.x() + 8, hp.y() - 22}, label_size(handle_text[h], 2));
  }

  // Which joints drive something: lines from each to its handles, with mask and scale.
  std::vector<bool> used(kJointCount, false);
  std::vector<std::pair<Vector2f, std::size_t>> mask_labels;  // drawn after all the lines
  std::vector<std::string> mask_text;
  for (const auto& m : preset.mappings) {
    const int h = character.handle_index(m.handle);
    const Vector3f hp = proj(centroids.row(h).transpose());
    const Vector2f hpx(hp.x(), hp.y());
    for (Joint j : m.joints) {
      int k = index(j);
      if (preset.mirror) k = kJointMirror[static_cast<std::size_t>(k)];
      used[static_cast<std::size_t>(k)] = true;
      draw_line(canvas, joint_px(k), hpx, handle_colour[static_cast<std::size_t>(h)], 2.5f);
      const Vector2f mid = hpx + 0.3f * (joint_px(k) - hpx);
      mask_text.push_back(fmt::format("{} {}", m.axes.str(), scale_text(m.scale)));
      mask_labels.emplace_back(place(canvas, placed, mid, label_size(mask_text.back(), 2)),
                               static_cast<std::size_t>(h));
    }
  }
  for (std::size_t i = 0; i < mask_labels.size(); ++i)
    draw_label(canvas, mask_labels[i].first, mask_text[i], handle_colour[mask_labels[i].second], 2);
  for (int k = 0; k < kJointCount; ++k) {
    const bool u = used[static_cast<std::size_t>(k)];
    draw_disc(canvas, joint_px(k), u ? 7.0f : 5.0f, u ? kInk : Vector3f(0.55f, 0.55f, 0.6f));
    const bool left_side = sx * kStick[k][0] < 0;
    const std::string name(kJointNames[static_cast<std::size_t>(k)]);
    Vector2f at =
        joint_px(k) +
        Vector2f(left_side ? -10.0f - static_cast<float>(text_width(name, 1)) : 10.0f, -4);
    if (k == index(Joint::Head)) at = joint_px(k) + Vector2f(-18, -68 * fig_scale - 12);
    draw_text(canvas, at, name, u ? kInk : Vector3f(0.45f, 0.45f, 0.5f), 1);
  }

  // Handle names on the character.
  for (std::size_t h = 0; h < character.handles.size(); ++h) {
    const Vector3f hp = proj(centroids.row(static_cast<Eigen::Index>(h)).transpose());
    draw_disc(canvas, {hp.x(), hp.y()}, 5, kInk);
    draw_label(canvas, handle_label[h], handle_text[h], handle_colour[h], 2);
  }

  // Title and the preset's parameters.
  draw_text(canvas, {20, 16}, fmt::format("{} / {}", character.name, preset.name), kInk, 3);
  const auto& f = preset.filter;
  draw_text(
      canvas, {20, 48},
      fmt::format("{}   mirror: {}   reference: {}   filter beta {:g} gamma {:g} jitter {:g} "
                  "mm  max dev {:g} mm",
                  preset.description, preset.mirror ? "yes" : "no",
                  preset.reference
                      ? std::string(kJointNames[static_cast<std::size_t>(index(*preset.reference))])
                      : std::string("none"),
                  f.beta, f.gamma, f.jitter_radius, f.max_deviation),
      {0.25f, 0.25f, 0.3f}, 1);
  draw_text(canvas, {0.62f * W, H - 24},
            preset.mirror ? "visitor as seen in a mirror" : "visitor facing you",
            {0.3f, 0.3f, 0.35f}, 2);
  write_png(o.output, canvas);
  log::info("sheet: wrote {} ({} by {})", o.output, o.width, o.height);
}

}  // namespace

void register_sheet(CLI::App& app) {
  auto opts = std::make_shared<SheetOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sheet", "Draw a preset's mapping (handles, joints, axis masks, scales) as a PNG");
  cmd->add_option("character", opts->character, "Character file (TOML)")->required();
  cmd->add_option("-p,--preset", opts->preset, "Preset name (or a preset .toml file)")->required();
  output_file(cmd->add_option("-o,--output", opts->output, "Output PNG"))->capture_default_str();
  cmd->add_option("--width", opts->width, "Image width")->check(CLI::Range(400, 8192));
  cmd->add_option("--height", opts->height, "Image height")->check(CLI::Range(300, 8192));
  cmd->callback([opts] { run_sheet(*opts); });
}

}  // namespace mimic::tools
