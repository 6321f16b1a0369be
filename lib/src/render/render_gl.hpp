// What the two GL programs share (render.cpp draws meshes, render_vat.cpp a vertex animation
// texture through its own vertex shader): the renderer's state, shader building, the camera,
// the framebuffer and the skin. Not part of the public API; only the render*.cpp files use GL.
#pragma once

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "md2/render.hpp"

namespace md2 {

// The last cameras fitted, by a hash of their points and options: an animation fits every
// frame to the same points (all of its frames'), which costs more than drawing them.
struct CameraMemo {
  uint64_t key = 0;
  std::size_t points = 0;
  glm::mat4 mvp{1.0f};
  glm::vec3 light{0.0f};
};

struct Renderer::State {
  std::mutex mu;  // one thread draws at a time; the context is current only while it does
  std::mutex memo_mu;
  std::vector<CameraMemo> memo;  // at most kCameraMemos, the oldest replaced first
  std::size_t memo_next = 0;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint program = 0;      // meshes (render.cpp)
  GLuint vat_program = 0;  // vertex animation textures (render_vat.cpp)
  std::string description;
};

namespace gl {

extern const char* const kFragment;   // lit, optionally textured: both programs
extern const char* const kVatVertex;  // render_vat.cpp

// Locks the renderer and makes its context current on the calling thread for one draw, so
// one Renderer serves every worker thread of a batch.
class Current {
 public:
  explicit Current(Renderer::State& s);
  ~Current();
  Current(const Current&) = delete;
  Current& operator=(const Current&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
  EGLDisplay display_;
};

GLuint compile(GLenum type, const char* src, std::string& error);
// A linked program, or 0 with `error` set ("shader: <log>" or "shader program did not link").
GLuint link_program(const char* vertex, const char* fragment, std::string& error);

struct Camera {
  glm::mat4 mvp;
  glm::vec3 light;
};
// fit: points in Quake units (gltf_direction is applied here).
Camera fit_camera(std::span<const glm::vec3> fit_quake, const RenderOptions& o);
// The same, remembered in `s` for the next draw that fits the same points the same way.
Camera fit_camera(Renderer::State& s, std::span<const glm::vec3> fit_quake, const RenderOptions& o);

// A 4x multisampled colour + depth framebuffer (fbo[0]) resolved into a plain one (fbo[1]).
struct Target {
  GLuint fbo[2] = {}, rb[3] = {};
  GLsizei w = 0, h = 0;
};
Target make_target(GLsizei w, GLsizei h);
void destroy(Target& t);
// Binds and clears the target, uses `program` and sets its mvp, light and skin (unit 0).
void begin_frame(const Target& t, GLuint program, const Camera& cam, const RenderOptions& o);
GLuint upload_skin(const RgbaImage& skin);  // on the active texture unit
RgbaImage read_back(const Target& t);       // rows top to bottom

// Some tools wrote normals pointing inwards (gekk, the Mission64 crate): true when most vertex
// normals disagree with their faces (counter-clockwise triangles), so the model is lit with
// them reversed rather than drawn black. position(v) and normal(v) give vertex v's.
template <class Position, class Normal>
bool normals_point_inwards(std::span<const uint32_t> ib, Position position, Normal normal) {
  std::size_t agree = 0, total = 0;
  for (std::size_t t = 0; t + 2 < ib.size(); t += 3) {
    const glm::vec3 p0 = position(ib[t]);
    const glm::vec3 face = glm::cross(position(ib[t + 1]) - p0, position(ib[t + 2]) - p0);
    agree += glm::dot(face, normal(ib[t]) + normal(ib[t + 1]) + normal(ib[t + 2])) > 0.0f;
    ++total;
  }
  return total > 0 && agree * 2 < total;
}

}  // namespace gl
}  // namespace md2
