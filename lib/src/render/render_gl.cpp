// The GL pieces render.cpp and render_vat.cpp share: shaders, camera, framebuffer, skin.
#include "render_gl.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "camera.hpp"

namespace md2::gl {

const char* const kFragment = R"(#version 330 core
in vec3 v_normal;
in vec2 v_uv;
uniform sampler2D skin;
uniform int textured;
uniform vec3 light;
out vec4 color;
void main() {
  vec3 base = textured != 0 ? texture(skin, v_uv).rgb : vec3(0.72);
  float n = length(v_normal) > 0.0 ? max(dot(normalize(v_normal), light), 0.0) : 0.5;
  color = vec4(base * (0.38 + 0.62 * n), 1.0);
})";

Current::Current(Renderer::State& s) : lock_(s.mu), display_(s.display) {
  eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, s.context);
}

Current::~Current() { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

GLuint compile(GLenum type, const char* src, std::string& error) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    error = std::string("shader: ") + log;
  }
  return s;
}

GLuint link_program(const char* vertex, const char* fragment, std::string& error) {
  std::string why;  // the caller's `error` may hold text already
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex, why);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, why);
  GLuint program = 0;
  if (why.empty()) {
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
  }
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = 0;
  if (program) glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (program && !linked) {
    glDeleteProgram(program);
    program = 0;
    why = "shader program did not link";
  }
  if (!program) error = why;
  return program;
}

Camera fit_camera(std::span<const glm::vec3> fit_quake, const RenderOptions& o) {
  std::vector<glm::vec3> fit(fit_quake.size());
  std::transform(fit_quake.begin(), fit_quake.end(), fit.begin(), gltf_direction);
  const detail::CameraFit c = detail::fit_camera(fit, o);
  return {c.proj * c.view, c.light};
}

namespace {

constexpr std::size_t kCameraMemos = 16;  // a batch's jobs interleave on one renderer

// 64-bit mixing over the points' bytes and the options the fit reads: a change detector for
// the memo (equal keys and counts are taken as equal fits).
uint64_t camera_key(std::span<const glm::vec3> points, const RenderOptions& o) {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  const auto mix = [&h](uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
  };
  const auto bits = [](float f) {
    uint32_t u = 0;
    std::memcpy(&u, &f, 4);
    return u;
  };
  for (const glm::vec3& p : points) mix((uint64_t{bits(p.x)} << 32 | bits(p.y)) ^ (uint64_t{bits(p.z)} << 17));
  mix(uint64_t{o.width} << 32 | o.height);
  mix(uint64_t{bits(o.yaw)} << 32 | bits(o.pitch));
  mix(uint64_t{bits(o.margin)} << 1 | (o.ortho ? 1u : 0u));
  return h;
}

}  // namespace

Camera fit_camera(Renderer::State& s, std::span<const glm::vec3> fit_quake, const RenderOptions& o) {
  const uint64_t key = camera_key(fit_quake, o);
  {
    const std::lock_guard<std::mutex> lock(s.memo_mu);
    for (const CameraMemo& m : s.memo)
      if (m.key == key && m.points == fit_quake.size()) return {m.mvp, m.light};
  }
  const Camera cam = fit_camera(fit_quake, o);  // outside the lock: other jobs go on
  const std::lock_guard<std::mutex> lock(s.memo_mu);
  const CameraMemo m{key, fit_quake.size(), cam.mvp, cam.light};
  if (s.memo.size() < kCameraMemos)
    s.memo.push_back(m);
  else
    s.memo[s.memo_next++ % kCameraMemos] = m;
  return cam;
}

Target make_target(GLsizei w, GLsizei h) {
  Target t{.w = w, .h = h};
  glGenFramebuffers(2, t.fbo);
  glGenRenderbuffers(3, t.rb);
  glBindRenderbuffer(GL_RENDERBUFFER, t.rb[0]);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_RGBA8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, t.rb[1]);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_DEPTH_COMPONENT24, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo[0]);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.rb[0]);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.rb[1]);
  glBindRenderbuffer(GL_RENDERBUFFER, t.rb[2]);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo[1]);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.rb[2]);
  return t;
}

void destroy(Target& t) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(2, t.fbo);
  glDeleteRenderbuffers(3, t.rb);
}

void begin_frame(const Target& t, GLuint program, const Camera& cam, const RenderOptions& o) {
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo[0]);
  glViewport(0, 0, t.w, t.h);
  glEnable(GL_DEPTH_TEST);  // meshes drawn together hide each other where they overlap
  glEnable(GL_CULL_FACE);   // back faces are not drawn, as in the engine
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glEnable(GL_MULTISAMPLE);
  glClearColor(o.background[0], o.background[1], o.background[2], o.background[3]);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(program);
  glUniformMatrix4fv(glGetUniformLocation(program, "mvp"), 1, GL_FALSE, glm::value_ptr(cam.mvp));
  glUniform3fv(glGetUniformLocation(program, "light"), 1, glm::value_ptr(cam.light));
  glUniform1i(glGetUniformLocation(program, "skin"), 0);
}

GLuint upload_skin(const RgbaImage& skin) {
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, static_cast<GLsizei>(skin.width), static_cast<GLsizei>(skin.height), 0,
               GL_RGBA, GL_UNSIGNED_BYTE, skin.pixels.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  return tex;
}

RgbaImage read_back(const Target& t) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo[0]);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, t.fbo[1]);
  glBlitFramebuffer(0, 0, t.w, t.h, 0, 0, t.w, t.h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo[1]);
  RgbaImage img;
  img.width = static_cast<uint32_t>(t.w);
  img.height = static_cast<uint32_t>(t.h);
  img.pixels.resize(static_cast<std::size_t>(t.w) * static_cast<std::size_t>(t.h) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, t.w, t.h, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
  // GL's rows run bottom to top; images run top to bottom.
  const std::size_t row = static_cast<std::size_t>(t.w) * 4, h = static_cast<std::size_t>(t.h);
  for (std::size_t y = 0; y < h / 2; ++y)
    std::swap_ranges(img.pixels.begin() + static_cast<std::ptrdiff_t>(y * row),
                     img.pixels.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                     img.pixels.begin() + static_cast<std::ptrdiff_t>((h - 1 - y) * row));
  return img;
}

}  // namespace md2::gl
