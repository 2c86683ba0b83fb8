#include "firmware/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <GLES3/gl3.h>
#include <fmt/format.h>
#include <Eigen/LU>

#include "firmware/core/index.hpp"
#include "firmware/core/log.hpp"
#include "firmware/render/framing.hpp"
#include "firmware/render/gl_object.hpp"
#include "firmware/render/normals.hpp"
#include "firmware/render/shaders.hpp"
#include "firmware/render/skin_attributes.hpp"

namespace mimic::render {

GlesVersion parse_gles_version(const char* version) {
  GlesVersion v;
  if (version == nullptr) return v;
  if (std::sscanf(version, "OpenGL ES %d.%d", &v.major, &v.minor) != 2) return {};
  return v;
}

namespace {

constexpr const char* kWhere = "renderer";

GlShader compile(GLenum type, const std::string& source, const char* name) {
  GlShader shader(glCreateShader(type));
  const char* text = source.c_str();
  glShaderSource(shader.get(), 1, &text, nullptr);
  glCompileShader(shader.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(shader.get(), sizeof log, nullptr, log);
    throw error_at(kWhere, fmt::format("the {} shader does not compile: {}", name, log));
  }
  return shader;
}

// captured: the vertex outputs a transform-feedback pass records, interleaved (none: a draw).
GlProgram link(const std::string& vertex, const std::string& fragment, const char* name,
               std::vector<const char*> captured = {}) {
  const GlShader vs = compile(GL_VERTEX_SHADER, vertex, name);
  const GlShader fs = compile(GL_FRAGMENT_SHADER, fragment, name);
  GlProgram program(glCreateProgram());
  glAttachShader(program.get(), vs.get());
  glAttachShader(program.get(), fs.get());
  if (!captured.empty())
    glTransformFeedbackVaryings(program.get(), static_cast<GLsizei>(captured.size()),
                                captured.data(), GL_INTERLEAVED_ATTRIBS);
  glLinkProgram(program.get());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(program.get(), sizeof log, nullptr, log);
    throw error_at(kWhere, fmt::format("the {} program does not link: {}", name, log));
  }
  return program;
}

void set(GLuint program, const char* name, const Eigen::Vector3f& v) {
  glUniform3f(glGetUniformLocation(program, name), v.x(), v.y(), v.z());
}
void set(GLuint program, const char* name, const Eigen::Matrix4f& m) {
  glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, m.data());  // column-major
}
void set(GLuint program, const char* name, float f) {
  glUniform1f(glGetUniformLocation(program, name), f);
}
void set(GLuint program, const char* name, int i) {
  glUniform1i(glGetUniformLocation(program, name), i);
}

void validate(const Character& character) {
  const deform::BlendSkin& skin = character.skin;
  if (skin.vertex_count <= 0 || skin.slots <= 0 || skin.transform_count <= 0)
    throw error_at("character", fmt::format("skin has #V = {}, K = {}, T = {}: all must be > 0",
                                            skin.vertex_count, skin.slots, skin.transform_count));
  if (skin.rest.size() != static_cast<std::size_t>(skin.vertex_count) * 3)
    throw error_at("character", fmt::format("rest positions hold {} floats, expected #V x 3 = {}",
                                            skin.rest.size(), skin.vertex_count * 3));
  if (character.faces.empty() || character.faces.size() % 3 != 0)
    throw error_at("character", fmt::format("faces hold {} indices, expected #F x 3 with #F > 0",
                                            character.faces.size()));
  for (std::size_t i = 0; i < character.faces.size(); ++i)
    if (character.faces[i] < 0 || character.faces[i] >= skin.vertex_count)
      throw error_at("character", fmt::format("face {} corner {}: vertex {} is not in [0, {})",
                                              i / 3, i % 3, character.faces[i], skin.vertex_count));
}

}  // namespace

struct Renderer::State {
  Surface& surface;
  RendererOptions options;

  // Set by set_character; the GPU side is (re)built at the next frame.
  Character character;
  Look look;
  bool have_character = false;
  bool character_uploaded = false;
  PackedSkin packed;
  std::vector<float> blended;  // CPU path: #V by 3 positions then #V by 3 normals
  std::size_t upload_bytes = 0;

  bool gl_ready = false;
  GlProgram character_program, backdrop_program, blend_program, normal_program;
  GlVertexArray character_vao, blend_vao, normal_vao, empty_vao;
  // blended_buffer: positions then #V by 3 normals (from normals_offset), what the draws read.
  // CPU path: #V by 3 positions. GPU path: the blend pass writes #V by 4 positions (w = 1, padded
  // to the size of positions_texture, into which they are copied on the GPU), then the normal
  // pass writes the normals (from ring_buffer and rings_texture).
  GlBuffer rest_buffer, slot_buffer, ring_buffer, index_buffer, blended_buffer;
  GlTexture transform_texture, positions_texture, rings_texture;
  int positions_width = 0, positions_height = 0;
  std::size_t normals_offset = 0;  // bytes
  GLint max_texture_size = 0;
  int samples = 0;

  // The overlays (set_overlays) and their textures, one per slot.
  struct OverlaySlot {
    GlTexture texture;
    int width = 0, height = 0, channels = 0;
    std::uint64_t version = 0;
    bool uploaded = false;
  };
  std::array<Overlay, kMaxOverlays> overlays{};
  std::array<OverlaySlot, kMaxOverlays> overlay_slots;
  int overlay_count = 0;
  GlProgram overlay_program;

  GlFramebuffer msaa_framebuffer;
  GlRenderbuffer msaa_colour, msaa_depth;
  // For a target without alpha only (a KMS window, XRGB8888): the multisampled frame resolved
  // here first, then copied into the target (see ensure_framebuffer).
  GlFramebuffer resolve_framebuffer;
  GlRenderbuffer resolve_colour;
  FrameTarget target;
  Framing framing;
  float framed_aspect = 0.0f;

  State(Surface& s, const RendererOptions& o) : surface(s), options(o) {}

  void init_gl();
  void upload_character();
  void ensure_framebuffer(const FrameTarget& t);
  void upload_transforms(std::span<const float> transforms);
  void upload_cpu_blend(std::span<const float> transforms);
  void upload_gpu_blend();
  void blend_on_gpu();
  void draw_frame();
  void draw_character(bool shadow);
  void draw_overlays();
};

void Renderer::State::init_gl() {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const GlesVersion v = parse_gles_version(version);
  if (v.major < 3)
    throw error_at(kWhere, fmt::format("OpenGL ES 3.0 is needed, the context offers '{}'",
                                       version != nullptr ? version : "no GL_VERSION"));
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture_size);
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples = std::min(options.samples, static_cast<int>(max_samples));
  if (samples <= 1) samples = 0;
  backdrop_program = link(shaders::background_vertex(), shaders::backdrop_fragment(), "backdrop");
  overlay_program = link(shaders::overlay_vertex(), shaders::overlay_fragment(), "overlay");
  empty_vao = make_vertex_array();
  gl_ready = true;
  // At info: which rasterizer draws (a board's GPU, or Mesa's llvmpipe or softpipe on the CPU)
  // is the first thing to know about a slow screen.
  log::info("renderer: {} on {}, {}x multisampling", version,
            reinterpret_cast<const char*>(glGetString(GL_RENDERER)), samples);
}

void Renderer::State::upload_character() {
  const deform::BlendSkin& skin = character.skin;
  const bool gpu = options.blend == BlendPath::gpu;
  if (gpu && skin.transform_count > max_texture_size)
    throw error_at(kWhere, fmt::format("T = {} transforms exceed the GPU's texture height {}",
                                       skin.transform_count, max_texture_size));
  const int groups = gpu ? packed.groups : 0;
  GLint max_attributes = 0;
  glGetIntegerv(GL_MAX_VERTEX_ATTRIBS, &max_attributes);
  if (2 + groups > max_attributes)
    throw error_at(kWhere, fmt::format("K = {} slots need {} vertex attributes, the GPU has {}",
                                       skin.slots, 2 + groups, max_attributes));
  character_program = link(shaders::character_vertex(), shaders::character_fragment(), "character");

  const auto V = static_cast<std::size_t>(skin.vertex_count);
  if (gpu) {
    upload_gpu_blend();  // sets positions_width, positions_height
    normals_offset = to_size(positions_width) * to_size(positions_height) * 4 * sizeof(float);
  } else {
    blended.assign(V * 6, 0.0f);
    normals_offset = V * 3 * sizeof(float);
  }
  blended_buffer = make_buffer();
  glBindBuffer(GL_ARRAY_BUFFER, blended_buffer.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(normals_offset + V * 3 * sizeof(float)),
               nullptr, gpu ? GL_DYNAMIC_COPY : GL_STREAM_DRAW);

  // The draws (shadow and lit) read the blended positions and normals.
  character_vao = make_vertex_array();
  glBindVertexArray(character_vao.get());
  index_buffer = make_buffer();
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer.get());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(character.faces.size() * sizeof(std::int32_t)),
               character.faces.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, blended_buffer.get());
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE,
                        static_cast<GLsizei>((gpu ? 4 : 3) * sizeof(float)), nullptr);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, reinterpret_cast<const void*>(normals_offset));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glBindVertexArray(0);
  character_uploaded = true;
  framed_aspect = 0.0f;
}

// The GPU blend's objects: the blend pass (rest positions and slots in), the normal pass (each
// vertex's ring of faces in), the transforms texture and the blended positions' texture.
void Renderer::State::upload_gpu_blend() {
  const deform::BlendSkin& skin = character.skin;
  const auto V = static_cast<std::size_t>(skin.vertex_count);
  const int groups = packed.groups;
  const VertexRings rings = vertex_rings(skin.vertex_count, character.faces);
  const int entries = static_cast<int>(rings.corners.size() / 2);
  const int rings_width = std::min(entries, 4096);
  const int rings_height = (entries + rings_width - 1) / rings_width;
  positions_width = std::min(skin.vertex_count, 2048);
  positions_height = (skin.vertex_count + positions_width - 1) / positions_width;
  if (rings_height > max_texture_size || positions_height > max_texture_size)
    throw error_at(kWhere,
                   fmt::format("#V = {} vertices, #F = {} faces exceed the GPU's texture "
                               "height {}",
                               skin.vertex_count, character.faces.size() / 3, max_texture_size));
  blend_program =
      link(shaders::blend_vertex(groups), shaders::null_fragment(), "blend", {"tf_position"});
  normal_program =
      link(shaders::normal_vertex(), shaders::null_fragment(), "normal", {"tf_normal"});

  blend_vao = make_vertex_array();
  glBindVertexArray(blend_vao.get());
  rest_buffer = make_buffer();
  glBindBuffer(GL_ARRAY_BUFFER, rest_buffer.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(V * 3 * sizeof(float)), skin.rest.data(),
               GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  slot_buffer = make_buffer();
  glBindBuffer(GL_ARRAY_BUFFER, slot_buffer.get());
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(packed.words.size() * sizeof(std::uint32_t)),
               packed.words.data(), GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(to_size(groups) * 4 * sizeof(std::uint32_t));
  for (int g = 0; g < groups; ++g) {
    glEnableVertexAttribArray(static_cast<GLuint>(2 + g));
    glVertexAttribIPointer(static_cast<GLuint>(2 + g), 4, GL_UNSIGNED_INT, stride,
                           reinterpret_cast<const void*>(to_size(g) * 4 * sizeof(std::uint32_t)));
  }

  normal_vao = make_vertex_array();
  glBindVertexArray(normal_vao.get());
  ring_buffer = make_buffer();
  glBindBuffer(GL_ARRAY_BUFFER, ring_buffer.get());
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(rings.first_count.size() * sizeof(std::int32_t)),
               rings.first_count.data(), GL_STATIC_DRAW);
  glVertexAttribIPointer(0, 2, GL_INT, 0, nullptr);
  glEnableVertexAttribArray(0);
  glBindVertexArray(0);

  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  std::vector<std::int32_t> padded(to_size(rings_width) * to_size(rings_height) * 2, 0);
  std::copy(rings.corners.begin(), rings.corners.end(), padded.begin());
  rings_texture = make_texture();
  glBindTexture(GL_TEXTURE_2D, rings_texture.get());
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RG32I, rings_width, rings_height);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, rings_width, rings_height, GL_RG_INTEGER, GL_INT,
                  padded.data());
  positions_texture = make_texture();
  glBindTexture(GL_TEXTURE_2D, positions_texture.get());
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, positions_width, positions_height);
  transform_texture = make_texture();
  glBindTexture(GL_TEXTURE_2D, transform_texture.get());
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, 3, skin.transform_count);
  for (const GlTexture* t : {&rings_texture, &positions_texture, &transform_texture}) {
    glBindTexture(GL_TEXTURE_2D, t->get());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
}

void Renderer::State::ensure_framebuffer(const FrameTarget& t) {
  const bool resized = t.width != target.width || t.height != target.height;
  target = t;
  if (msaa_framebuffer && !resized) return;
  msaa_colour = make_renderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour.get());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, t.width, t.height);
  msaa_depth = make_renderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth.get());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, t.width,
                                   t.height);
  msaa_framebuffer = make_framebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_framebuffer.get());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                            msaa_colour.get());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth.get());
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw error_at(kWhere, fmt::format("cannot make a {}x{} framebuffer with {} samples", t.width,
                                       t.height, samples));
  // The frame keeps the shadow in alpha, so the multisampled buffer is RGBA8. GLES 3.0's
  // BlitFramebuffer refuses to resolve it into a target of another format (INVALID_OPERATION,
  // nothing drawn: a KMS window, XRGB8888, stayed black). Such a target gets the resolve in an
  // RGBA8 buffer of one sample first; a blit between single-sample buffers may change format.
  GLint alpha_bits = 8;
  glBindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER,
                                        t.framebuffer == 0 ? GL_BACK : GL_COLOR_ATTACHMENT0,
                                        GL_FRAMEBUFFER_ATTACHMENT_ALPHA_SIZE, &alpha_bits);
  resolve_framebuffer = GlFramebuffer();
  resolve_colour = GlRenderbuffer();
  if (samples > 0 && alpha_bits == 0) {
    resolve_colour = make_renderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour.get());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, t.width, t.height);
    resolve_framebuffer = make_framebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_framebuffer.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              resolve_colour.get());
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw error_at(kWhere,
                     fmt::format("cannot make a {}x{} resolve framebuffer", t.width, t.height));
  }
}

void Renderer::State::upload_transforms(std::span<const float> transforms) {
  glBindTexture(GL_TEXTURE_2D, transform_texture.get());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 3, character.skin.transform_count, GL_RGBA, GL_FLOAT,
                  transforms.data());
  upload_bytes = transforms.size_bytes();
}

void Renderer::State::upload_cpu_blend(std::span<const float> transforms) {
  const auto V = static_cast<std::size_t>(character.skin.vertex_count);
  const std::span<float> positions(blended.data(), V * 3);
  const std::span<float> normals(blended.data() + V * 3, V * 3);
  deform::blend_vertices(character.skin, transforms, positions);
  vertex_normals(positions, character.faces, normals);
  glBindBuffer(GL_ARRAY_BUFFER, blended_buffer.get());
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(blended.size() * sizeof(float)),
                  blended.data());
  upload_bytes = blended.size() * sizeof(float);
}

// X = W R for every vertex in one pass with the rasterizer off, captured by transform feedback
// into blended_buffer: the shadow and the lit pass then draw it without blending twice.
void Renderer::State::blend_on_gpu() {
  const auto V = static_cast<GLsizeiptr>(character.skin.vertex_count);
  const GLsizeiptr position_bytes = V * 4 * static_cast<GLsizeiptr>(sizeof(float));
  const GLsizeiptr normal_bytes = V * 3 * static_cast<GLsizeiptr>(sizeof(float));
  glEnable(GL_RASTERIZER_DISCARD);
  // X = W R: positions into the start of blended_buffer.
  glUseProgram(blend_program.get());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, transform_texture.get());
  set(blend_program.get(), "u_transforms", 0);
  glBindVertexArray(blend_vao.get());
  glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, blended_buffer.get(), 0, position_bytes);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(V));
  glEndTransformFeedback();
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  // The positions into a texture (a copy on the GPU: the buffer as pixel source; RGBA32F, which
  // drivers can copy into by rendering; the padding texels are never fetched).
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, blended_buffer.get());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glBindTexture(GL_TEXTURE_2D, positions_texture.get());
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, positions_width, positions_height, GL_RGBA, GL_FLOAT,
                  nullptr);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  // Normals after the (padded) positions.
  glUseProgram(normal_program.get());
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, rings_texture.get());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, positions_texture.get());
  set(normal_program.get(), "u_positions", 0);
  set(normal_program.get(), "u_rings", 1);
  glBindVertexArray(normal_vao.get());
  glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, blended_buffer.get(),
                    static_cast<GLintptr>(normals_offset), normal_bytes);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(V));
  glEndTransformFeedback();
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  glBindVertexArray(0);
  glDisable(GL_RASTERIZER_DISCARD);
}

void Renderer::State::draw_character(bool shadow) {
  const GLuint p = character_program.get();
  glUseProgram(p);
  set(p, "u_shadow", shadow ? 1 : 0);
  set(p, "u_model", framing.model);
  set(p, "u_view_projection", Eigen::Matrix4f(framing.projection * framing.view));
  set(p, "u_light", Eigen::Vector3f(Eigen::Vector3f(0.22f, -1.0f, -0.30f).normalized()));
  set(p, "u_height", framing.extent.y());
  set(p, "u_colour", Eigen::Vector3f(look.colour.cwiseMax(0.0f).cwiseMin(1.0f)));
  set(p, "u_eye", framing.eye);
  glBindVertexArray(character_vao.get());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(character.faces.size()), GL_UNSIGNED_INT,
                 nullptr);
}

void Renderer::State::draw_frame() {
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_framebuffer.get());
  glViewport(0, 0, target.width, target.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  // The shadow first: the body flattened onto the floor, its darkness kept in alpha with MAX
  // blending so overlapping triangles do not darken twice.
  glEnable(GL_BLEND);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  glBlendEquation(GL_MAX);
  draw_character(true);
  glBlendEquation(GL_FUNC_ADD);

  // The backdrop (gradient and floor) in one full-screen pass, multiplied by 1 - shadow (rgb only).
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
  glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ZERO);
  const GLuint b = backdrop_program.get();
  glUseProgram(b);
  set(b, "u_top", look.background_top);
  set(b, "u_bottom", look.background_bottom);
  set(b, "u_floor", look.floor);
  set(b, "u_height", framing.extent.y());
  set(b, "u_eye", framing.eye);
  set(b, "u_inverse_view_projection",
      Eigen::Matrix4f((framing.projection * framing.view).inverse()));
  glUniform2f(glGetUniformLocation(b, "u_footprint"), framing.extent.x(), framing.extent.z());
  glBindVertexArray(empty_vao.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDisable(GL_BLEND);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  draw_character(false);
  glBindVertexArray(0);

  // Resolve into the surface's target.
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }  // earlier errors drained: the check below is the resolve's own
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_framebuffer.get());
  if (resolve_framebuffer) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_framebuffer.get());
    glBlitFramebuffer(0, 0, target.width, target.height, 0, 0, target.width, target.height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_framebuffer.get());
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.framebuffer);
  glBlitFramebuffer(0, 0, target.width, target.height, 0, 0, target.width, target.height,
                    GL_COLOR_BUFFER_BIT, GL_NEAREST);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw error_at(kWhere, fmt::format("resolving the {}x{} frame into the surface failed (GL "
                                       "error 0x{:04x})",
                                       target.width, target.height, e));
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
}

// The overlays over the resolved frame, in the surface's target: each image's texture is
// (re)made when its size changes and refilled when its version does.
void Renderer::State::draw_overlays() {
  if (overlay_count == 0) return;
  glViewport(0, 0, target.width, target.height);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  const GLuint p = overlay_program.get();
  glUseProgram(p);
  glActiveTexture(GL_TEXTURE0);
  set(p, "u_image", 0);
  glBindVertexArray(empty_vao.get());
  for (int i = 0; i < overlay_count; ++i) {
    const Overlay& o = overlays[static_cast<std::size_t>(i)];
    OverlaySlot& slot = overlay_slots[static_cast<std::size_t>(i)];
    if (!slot.texture || slot.width != o.width || slot.height != o.height ||
        slot.channels != o.channels) {
      slot.texture = make_texture();
      glBindTexture(GL_TEXTURE_2D, slot.texture.get());
      glTexStorage2D(GL_TEXTURE_2D, 1, o.channels == 4 ? GL_RGBA8 : GL_RGB8, o.width, o.height);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      slot.width = o.width;
      slot.height = o.height;
      slot.channels = o.channels;
      slot.uploaded = false;
    }
    glBindTexture(GL_TEXTURE_2D, slot.texture.get());
    if (!slot.uploaded || slot.version != o.version) {
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, o.width, o.height, o.channels == 4 ? GL_RGBA : GL_RGB,
                      GL_UNSIGNED_BYTE, o.pixels.data());
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      slot.version = o.version;
      slot.uploaded = true;
      upload_bytes += o.pixels.size();
    }
    // The quad in normalized device coordinates (y up; the overlay's y is from the top).
    const float w = static_cast<float>(target.width), h = static_cast<float>(target.height);
    const float x0 = 2.0f * static_cast<float>(o.x) / w - 1.0f;
    const float x1 = 2.0f * static_cast<float>(o.x + o.screen_width) / w - 1.0f;
    const float y1 = 1.0f - 2.0f * static_cast<float>(o.y) / h;
    const float y0 = 1.0f - 2.0f * static_cast<float>(o.y + o.screen_height) / h;
    glUniform4f(glGetUniformLocation(p, "u_rect"), x0, y0, x1, y1);
    set(p, "u_opacity", std::clamp(o.opacity, 0.0f, 1.0f));
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  glBindVertexArray(0);
  glDisable(GL_BLEND);
}

Renderer::Renderer(Surface& surface, const RendererOptions& options)
    : state_(std::make_unique<State>(surface, options)) {}

Renderer::~Renderer() {
  // The GL objects die with the state; their context must be current for that.
  try {
    state_->surface.begin_frame();
  } catch (const Error& e) {
    log::debug("renderer: releasing GL objects without a current context: {}", e.what());
  }
}

void Renderer::set_character(const Character& character, const Look& look) {
  validate(character);
  PackedSkin packed;
  if (state_->options.blend == BlendPath::gpu) packed = pack_skin(character.skin);
  upright_model(character.skin.rest, look.orientation);  // checks the orientation now
  state_->character = character;
  state_->look = look;
  state_->packed = std::move(packed);
  state_->have_character = true;
  state_->character_uploaded = false;
}

void Renderer::set_overlays(std::span<const Overlay> overlays) {
  if (overlays.size() > static_cast<std::size_t>(kMaxOverlays))
    throw error_at(kWhere,
                   fmt::format("{} overlays given, at most {}", overlays.size(), kMaxOverlays));
  for (std::size_t i = 0; i < overlays.size(); ++i) {
    const Overlay& o = overlays[i];
    if (o.width <= 0 || o.height <= 0 || (o.channels != 3 && o.channels != 4) ||
        o.pixels.size() != static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height) *
                               static_cast<std::size_t>(o.channels))
      throw error_at(kWhere, fmt::format("overlay {}: {} bytes for a {}x{} image of {} channels "
                                         "(expected width x height x 3 or 4, each > 0)",
                                         i, o.pixels.size(), o.width, o.height, o.channels));
    state_->overlays[i] = o;
  }
  state_->overlay_count = static_cast<int>(overlays.size());
}

bool Renderer::render(std::span<const float> transforms) {
  State& s = *state_;
  if (!s.have_character) throw error_at(kWhere, "render() before set_character()");
  const auto expected =
      static_cast<std::size_t>(s.character.skin.transform_count) * deform::kTransformFloats;
  if (transforms.size() != expected)
    throw error_at(kWhere, fmt::format("{} transform floats given, expected T x 12 = {}",
                                       transforms.size(), expected));
  const std::optional<FrameTarget> target = s.surface.begin_frame();
  if (!target) return false;
  if (!s.gl_ready) s.init_gl();
  if (!s.character_uploaded) s.upload_character();
  s.ensure_framebuffer(*target);
  const float aspect = static_cast<float>(target->width) / static_cast<float>(target->height);
  if (aspect != s.framed_aspect) {
    FramingOptions framing;
    framing.margin = s.look.margin;
    framing.zoom = s.look.zoom;
    s.framing = frame_character(s.character.skin.rest, s.look.orientation, aspect, framing);
    s.framed_aspect = aspect;
  }
  if (s.options.blend == BlendPath::gpu) {
    s.upload_transforms(transforms);
    s.blend_on_gpu();
  } else {
    s.upload_cpu_blend(transforms);
  }
  s.draw_frame();
  s.draw_overlays();
  s.surface.present();
  return true;
}

FrameTarget Renderer::last_target() const {
  return state_->target;
}
BlendPath Renderer::blend_path() const {
  return state_->options.blend;
}
std::size_t Renderer::last_upload_bytes() const {
  return state_->upload_bytes;
}

}  // namespace mimic::render
