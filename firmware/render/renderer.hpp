#pragma once
// The renderer: draws one deforming character on a Surface (surface.hpp) with OpenGL ES 3.0.
//
// Per frame the CPU sends only the T control transforms (T by 12 floats, deform/blend.hpp) and a
// few uniforms; a vertex shader blends them, X = W R (Eq. 8), from per-vertex slot attributes
// uploaded once per character (skin_attributes.hpp), in one transform-feedback pass whose output
// both the shadow and the lit pass draw (so the blend runs once a frame, not once a pass).
// BlendPath::cpu is the fallback: blend on the CPU (deform::blend_vertices), recompute normals,
// upload #V by 6 floats a frame.
//
// Passes: the character flattened onto the floor as its shadow (into alpha), the backdrop (a
// gradient and a floor with a soft contact shade, darkened by that shadow) in one full-screen
// pass, the character lit; all into a multisampled framebuffer resolved into the surface's target.
#include <cstdint>
#include <memory>
#include <span>

#include <Eigen/Core>

#include "firmware/deform/blend.hpp"
#include "firmware/render/overlay.hpp"
#include "firmware/render/surface.hpp"

namespace mimic::render {

enum class BlendPath { gpu, cpu };

struct RendererOptions {
  BlendPath blend = BlendPath::gpu;
  int samples = 4;  // multisampling (clamped to GL_MAX_SAMPLES; 0 or 1: none)
};

// How a character looks and stands (config::Character's colour and [display] give the first).
struct Look {
  Eigen::Vector3f colour{0.70f, 0.26f, 0.15f};  // linear RGB albedo, 0..1
  // model -> view (x right on screen, y up, z towards the viewer); orientation_from(up, front)
  Eigen::Matrix3f orientation = Eigen::Matrix3f::Identity();
  float margin = 0.04f;  // fraction of the frame kept free around the character
  float zoom = 1.0f;     // > 1 fills more of the frame
  // Backdrop, sRGB 0..1.
  Eigen::Vector3f background_top{0.70f, 0.74f, 0.79f};
  Eigen::Vector3f background_bottom{0.91f, 0.90f, 0.88f};
  Eigen::Vector3f floor{0.93f, 0.92f, 0.90f};
};

// What the renderer draws: the skin (rest positions and slots) and the triangles.
//   faces  #F by 3 vertex indices, counter-clockwise seen from outside
// The spans must stay valid while the renderer draws this character (they usually point into
// the mapped cache, which the caller keeps open); the GPU copies are made at the next frame.
struct Character {
  deform::BlendSkin skin;
  std::span<const std::int32_t> faces;
};

// "OpenGL ES 3.2 Mesa 22.3.6" -> 3, 2; nullopt-like {0, 0} when the string is not a GLES version.
struct GlesVersion {
  int major = 0;
  int minor = 0;
};
GlesVersion parse_gles_version(const char* version);

class Renderer {
 public:
  // The surface must outlive the renderer (its context owns the renderer's GL objects).
  explicit Renderer(Surface& surface, const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Switches the character (between frames). Validates the skin and faces (mimic::Error naming
  // what is wrong). Throws when T exceeds what one transform texture holds.
  void set_character(const Character& character, const Look& look);

  // The pictures drawn over every following frame, after the character (overlay.hpp; at most
  // kMaxOverlays, an empty span: none). Their pixels must stay valid until the next render(),
  // which uploads those whose version changed. Allocates nothing. Throws mimic::Error for more
  // than kMaxOverlays or an image whose pixels do not match its size.
  void set_overlays(std::span<const Overlay> overlays);

  // Draws a frame with these control transforms (T by 12) and presents it. Returns false when
  // the surface has nothing to draw on right now (display unplugged). Throws mimic::Error when
  // GLES 3 is missing or a shader does not build, SurfaceLost when the surface is gone.
  bool render(std::span<const float> transforms);

  // The target of the last frame drawn (to read it back from an offscreen surface).
  FrameTarget last_target() const;
  BlendPath blend_path() const;
  // Bytes the last frame sent to the GPU for the character (transforms, or positions+normals).
  std::size_t last_upload_bytes() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mimic::render
