#pragma once
// RAII for OpenGL ES object names (buffers, vertex arrays, textures, renderbuffers, framebuffers,
// shaders, programs): the name is deleted when its owner goes, so a renderer torn down halfway
// through its set-up (an exception) leaks nothing. Deletion needs the owning context current,
// which the renderer guarantees by dying before its surface.
#include <utility>

#include <GLES3/gl3.h>

namespace mimic::render {

template <void (*Delete)(GLuint)>
class GlObject {
 public:
  GlObject() = default;
  explicit GlObject(GLuint name) : name_(name) {}
  GlObject(GlObject&& other) noexcept : name_(std::exchange(other.name_, 0)) {}
  GlObject& operator=(GlObject&& other) noexcept {
    if (this != &other) {
      reset();
      name_ = std::exchange(other.name_, 0);
    }
    return *this;
  }
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;
  ~GlObject() { reset(); }

  GLuint get() const { return name_; }
  explicit operator bool() const { return name_ != 0; }
  void reset() {
    if (name_ != 0) Delete(name_);
    name_ = 0;
  }

 private:
  GLuint name_ = 0;
};

namespace gl_delete {
inline void buffer(GLuint n) {
  glDeleteBuffers(1, &n);
}
inline void vertex_array(GLuint n) {
  glDeleteVertexArrays(1, &n);
}
inline void texture(GLuint n) {
  glDeleteTextures(1, &n);
}
inline void renderbuffer(GLuint n) {
  glDeleteRenderbuffers(1, &n);
}
inline void framebuffer(GLuint n) {
  glDeleteFramebuffers(1, &n);
}
inline void shader(GLuint n) {
  glDeleteShader(n);
}
inline void program(GLuint n) {
  glDeleteProgram(n);
}
}  // namespace gl_delete

using GlBuffer = GlObject<gl_delete::buffer>;
using GlVertexArray = GlObject<gl_delete::vertex_array>;
using GlTexture = GlObject<gl_delete::texture>;
using GlRenderbuffer = GlObject<gl_delete::renderbuffer>;
using GlFramebuffer = GlObject<gl_delete::framebuffer>;
using GlShader = GlObject<gl_delete::shader>;
using GlProgram = GlObject<gl_delete::program>;

inline GlBuffer make_buffer() {
  GLuint n = 0;
  glGenBuffers(1, &n);
  return GlBuffer(n);
}
inline GlVertexArray make_vertex_array() {
  GLuint n = 0;
  glGenVertexArrays(1, &n);
  return GlVertexArray(n);
}
inline GlTexture make_texture() {
  GLuint n = 0;
  glGenTextures(1, &n);
  return GlTexture(n);
}
inline GlRenderbuffer make_renderbuffer() {
  GLuint n = 0;
  glGenRenderbuffers(1, &n);
  return GlRenderbuffer(n);
}
inline GlFramebuffer make_framebuffer() {
  GLuint n = 0;
  glGenFramebuffers(1, &n);
  return GlFramebuffer(n);
}

}  // namespace mimic::render
