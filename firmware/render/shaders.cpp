#include "firmware/render/shaders.hpp"

#include <fmt/format.h>

namespace mimic::render::shaders {
namespace {

constexpr const char* kHeader = R"(#version 300 es
precision highp float;
precision highp int;
)";

}  // namespace

namespace {

// GLSL ES 3.00 has no attribute arrays: one uvec4 input per group, and a call per group.
std::string slot_inputs(int groups) {
  std::string out;
  for (int g = 0; g < groups; ++g)
    out += fmt::format("layout(location = {}) in uvec4 a_slots{};\n", 2 + g, g);
  return out;
}
std::string slot_calls(int groups) {
  std::string out;
  for (int g = 0; g < groups; ++g)
    out += fmt::format("  accumulate(a_slots{}, r0, r1, r2, total);\n", g);
  return out;
}

}  // namespace

std::string blend_vertex(int blend_groups) {
  // Transforms: an RGBA32F texture 3 wide and T high; texel (r, t) is row r of transform t's
  // 3x4 [A | t] (deform/blend.hpp), so the frame's upload is the transforms array as it is.
  return std::string(kHeader) + slot_inputs(blend_groups) + R"(
layout(location = 0) in vec3 a_position;  // rest, model space
uniform highp sampler2D u_transforms;
out vec4 tf_position;  // captured by transform feedback (w = 1: RGBA texels for the copy)

void accumulate(uvec4 slots, inout vec4 r0, inout vec4 r1, inout vec4 r2, inout float total) {
  for (int k = 0; k < 4; ++k) {
    uint word = slots[k];
    float w = float(word & 0xffffu) * (1.0 / 65535.0);
    if (w > 0.0) {
      int t = int(word >> 16);
      r0 += w * texelFetch(u_transforms, ivec2(0, t), 0);
      r1 += w * texelFetch(u_transforms, ivec2(1, t), 0);
      r2 += w * texelFetch(u_transforms, ivec2(2, t), 0);
      total += w;
    }
  }
}

void main() {
  vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
  float total = 0.0;
)" + slot_calls(blend_groups) +
         R"(
  // The weights were quantized to 16 bits: renormalize so they sum to 1 again.
  float s = total > 0.0 ? 1.0 / total : 0.0;
  vec4 q = vec4(a_position, 1.0);
  tf_position = vec4(s * vec3(dot(r0, q), dot(r1, q), dot(r2, q)), 1.0);
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
)";
}

std::string normal_vertex() {
  // The normals of the blended surface, as vertex_normals computes them on the CPU (normals.hpp):
  // the cross products of the faces around the vertex, from the blended positions (copied into
  // a texture) and the vertex's ring of faces (vertex_rings, an integer texture).
  return std::string(kHeader) + R"(
layout(location = 0) in ivec2 a_ring;  // first entry, entry count
uniform highp sampler2D u_positions;   // texel v: blended position of vertex v (row-wrapped)
uniform highp isampler2D u_rings;      // texel e: the other two corners of face e of a ring
out vec3 tf_normal;

vec3 position(int v) {
  int w = textureSize(u_positions, 0).x;
  return texelFetch(u_positions, ivec2(v % w, v / w), 0).xyz;
}

void main() {
  vec3 p = position(gl_VertexID);
  vec3 n = vec3(0.0);
  int w = textureSize(u_rings, 0).x;
  for (int i = 0; i < a_ring.y; ++i) {
    int e = a_ring.x + i;
    ivec2 bc = texelFetch(u_rings, ivec2(e % w, e / w), 0).xy;
    n += cross(position(bc.x) - p, position(bc.y) - p);
  }
  float l = length(n);
  tf_normal = l > 0.0 ? n / l : vec3(0.0, 0.0, 1.0);
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
)";
}

std::string character_vertex() {
  return std::string(kHeader) + R"(
layout(location = 0) in vec3 a_position;  // blended (on the GPU or the CPU), model space
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;            // model -> world (upright, on the floor)
uniform mat4 u_view_projection;  // world -> clip
uniform bool u_shadow;           // flatten onto the floor along u_light (the shadow pass)
uniform vec3 u_light;            // direction the shadow light travels, world, y < 0
uniform float u_height;          // character height, world units
out vec3 v_world;
out vec3 v_normal;
out float v_lift;                // height above the floor / character height (shadow pass)

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_lift = 0.0;
  if (u_shadow) {
    v_lift = max(world.y, 0.0) / u_height;
    world.xyz -= (world.y / u_light.y) * u_light;
    world.y = 0.0;
  }
  v_world = world.xyz;
  v_normal = mat3(u_model) * a_normal;
  gl_Position = u_view_projection * world;
}
)";
}

std::string character_fragment() {
  // Soft studio lighting in linear light: a warm key from the upper left, a cool wrap-around
  // fill, a sky/ground hemisphere, a faint specular and a rim that separates the figure from the
  // background; darker near the floor, as ambient occlusion would.
  return std::string(kHeader) + R"(
in vec3 v_world;
in vec3 v_normal;
in float v_lift;
uniform bool u_shadow;
uniform vec3 u_colour;  // linear albedo
uniform vec3 u_eye;
uniform float u_height;
out vec4 o_colour;

void main() {
  if (u_shadow) {
    // Into the alpha channel only (colour writes masked): darkest where the body is low.
    o_colour = vec4(0.0, 0.0, 0.0, 0.42 * exp(-4.0 * v_lift));
    return;
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(u_eye - v_world);
  vec3 key = normalize(vec3(-0.5, 0.8, 0.55));
  vec3 fill = normalize(vec3(0.7, 0.25, 0.5));
  vec3 sky = vec3(0.58, 0.62, 0.70), ground = vec3(0.34, 0.31, 0.29);
  vec3 ambient = mix(ground, sky, 0.5 + 0.5 * n.y);
  float diffuse = max(dot(n, key), 0.0);
  float wrap = max((dot(n, fill) + 0.35) / 1.35, 0.0);
  float spec = pow(max(dot(n, normalize(key + v)), 0.0), 48.0) * 0.10;
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.22;
  float occlusion = mix(0.72, 1.0, smoothstep(0.0, 0.12 * u_height, v_world.y));
  vec3 light = 0.55 * ambient + 0.80 * diffuse * vec3(1.0, 0.96, 0.90) +
               0.22 * wrap * vec3(0.80, 0.86, 1.0);
  vec3 c = u_colour * light * occlusion + spec + rim * vec3(0.80, 0.86, 0.95);
  o_colour = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
)";
}

std::string background_vertex() {
  return std::string(kHeader) + R"(
out vec2 v_uv;
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  v_uv = 0.5 * p + 0.5;
  gl_Position = vec4(p, 0.0, 1.0);
}
)";
}

std::string backdrop_fragment() {
  // One full-screen pass: a vertical gradient, lighter towards the floor, with a faint vignette;
  // where the pixel's view ray meets the floor (y = 0), the floor, fading into the gradient with
  // distance, with a soft elliptical contact shade under the character (the projected shadow
  // adds the pose's own shape through the blending, see draw_frame).
  return std::string(kHeader) + R"(
in vec2 v_uv;
uniform vec3 u_top;
uniform vec3 u_bottom;
uniform vec3 u_floor;
uniform vec2 u_footprint;           // half extents of the character on the floor, x and z
uniform float u_height;             // character height, world units
uniform vec3 u_eye;                 // world
uniform mat4 u_inverse_view_projection;
out vec4 o_colour;
void main() {
  vec3 c = mix(u_bottom, u_top, smoothstep(0.0, 1.0, v_uv.y));
  vec2 d = v_uv - 0.5;
  c *= 1.0 - 0.18 * dot(d, d);
  vec4 far = u_inverse_view_projection * vec4(2.0 * v_uv - 1.0, 1.0, 1.0);
  vec3 ray = far.xyz / far.w - u_eye;
  if (ray.y < 0.0) {
    vec2 on_floor = u_eye.xz - ray.xz * (u_eye.y / ray.y);
    float fade = 1.0 - smoothstep(0.6, 2.2, length(on_floor) / u_height);
    vec2 e = on_floor / max(u_footprint * 1.25, vec2(1e-6));
    float contact = 0.30 * exp(-1.6 * dot(e, e));
    c = mix(c, u_floor * (1.0 - contact), fade);
  }
  o_colour = vec4(c, 1.0);
}
)";
}

std::string null_fragment() {
  return std::string(kHeader) + R"(
out vec4 o_colour;
void main() { o_colour = vec4(0.0); }
)";
}

std::string overlay_vertex() {
  return std::string(kHeader) + R"(
uniform vec4 u_rect;  // x0, y0, x1, y1 in normalized device coordinates
out vec2 v_uv;
void main() {
  vec2 corner = vec2(gl_VertexID % 2 == 1 ? 1.0 : 0.0, gl_VertexID >= 2 ? 1.0 : 0.0);
  v_uv = vec2(corner.x, 1.0 - corner.y);  // the image's first row is its top
  gl_Position = vec4(mix(u_rect.xy, u_rect.zw, corner), 0.0, 1.0);
}
)";
}

std::string overlay_fragment() {
  return std::string(kHeader) + R"(
in vec2 v_uv;
uniform sampler2D u_image;
uniform float u_opacity;
out vec4 o_colour;
void main() {
  vec4 c = texture(u_image, v_uv);
  o_colour = vec4(c.rgb, c.a * u_opacity);
}
)";
}

}  // namespace mimic::render::shaders
