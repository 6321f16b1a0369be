// Offscreen rendering with OpenGL 3.3 core through EGL, no window system: EGL_MESA_platform_
// surfaceless (Mesa; llvmpipe on a machine without a GPU) or an EGL device. libepoxy loads GL;
// it aborts the process when no EGL vendor offers EGL_EXT_platform_base, so the client
// extensions are checked first.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numbers>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include "camera.hpp"
#include "md2/md2.hpp"

namespace md2 {

struct Renderer::State {
  std::mutex mu;  // one thread draws at a time; the context is current only while it does
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint program = 0;
  std::string description;
};

namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
uniform mat4 mvp;
out vec3 v_normal;
out vec2 v_uv;
void main() {
  v_normal = normal;
  v_uv = uv;
  gl_Position = mvp * vec4(position, 1.0);
})";

constexpr const char* kFragment = R"(#version 330 core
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

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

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

EGLDisplay open_display(std::string& error) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_platform_base")) {
    error = "no EGL with EGL_EXT_platform_base (install libegl1 and libegl-mesa0)";
    return EGL_NO_DISPLAY;
  }
  EGLDisplay d = EGL_NO_DISPLAY;
  if (has_extension(client, "EGL_MESA_platform_surfaceless"))
    d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY && has_extension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[8];
    EGLint n = 0;
    if (eglQueryDevicesEXT(8, devices, &n) && n > 0)
      d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
  }
  if (d == EGL_NO_DISPLAY) error = "no surfaceless or device EGL platform";
  return d;
}

}  // namespace

Renderer::Renderer(std::unique_ptr<State> s) : s_(std::move(s)) {}

Renderer::~Renderer() {
  if (!s_) return;
  if (s_->context != EGL_NO_CONTEXT) {
    eglMakeCurrent(s_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(s_->display, s_->context);
  }
  if (s_->display != EGL_NO_DISPLAY) eglTerminate(s_->display);
}

std::string Renderer::description() const { return s_->description; }

std::unique_ptr<Renderer> Renderer::create(std::string& error) {
  auto s = std::make_unique<State>();
  s->display = open_display(error);
  if (s->display == EGL_NO_DISPLAY) return nullptr;
  EGLint major = 0, minor = 0;
  if (!eglInitialize(s->display, &major, &minor)) {
    error = "eglInitialize failed (no usable driver)";
    return nullptr;
  }
  auto r = std::unique_ptr<Renderer>(new Renderer(std::move(s)));
  State& st = *r->s_;
  if (!eglBindAPI(EGL_OPENGL_API)) {
    error = "EGL cannot bind OpenGL";
    return nullptr;
  }
  const EGLint config_attrs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  eglChooseConfig(st.display, config_attrs, &config, 1, &configs);
  const EGLint context_attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  st.context = eglCreateContext(st.display, configs > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, context_attrs);
  if (st.context == EGL_NO_CONTEXT || !eglMakeCurrent(st.display, EGL_NO_SURFACE, EGL_NO_SURFACE, st.context)) {
    error = "no OpenGL 3.3 core context without a surface";
    return nullptr;
  }
  st.description = std::string(reinterpret_cast<const char*>(glGetString(GL_VERSION))) + ", " +
                   reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertex, error);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragment, error);
  if (!error.empty()) return nullptr;
  st.program = glCreateProgram();
  glAttachShader(st.program, vs);
  glAttachShader(st.program, fs);
  glLinkProgram(st.program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = 0;
  glGetProgramiv(st.program, GL_LINK_STATUS, &linked);
  if (!linked) {
    error = "shader program did not link";
    return nullptr;
  }
  eglMakeCurrent(st.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);  // render() binds it
  return r;
}

Bounds float_frame_bounds(const FloatFrame& f) {
  Bounds b;
  for (std::size_t i = 0; i < f.positions.size(); ++i) {
    b.min = i == 0 ? f.positions[i] : glm::min(b.min, f.positions[i]);
    b.max = i == 0 ? f.positions[i] : glm::max(b.max, f.positions[i]);
  }
  return b;
}

namespace {

// One mesh on the CPU: interleaved position, normal, uv in glTF axes (Y up, facing +Z) and
// counter-clockwise triangles. Built before the lock, so worker threads do this in parallel.
struct MeshData {
  std::vector<float> vb;  // 8 floats a vertex
  std::vector<uint32_t> ib;
  const RgbaImage* skin = nullptr;  // null: shaded grey
};

constexpr std::size_t kStride = 8;
constexpr GLsizei kStrideBytes = kStride * sizeof(float);

glm::vec3 attribute(const std::vector<float>& vb, uint32_t vertex, std::size_t first) {
  const std::size_t i = vertex * kStride + first;
  return {vb[i], vb[i + 1], vb[i + 2]};
}

// Some tools wrote normals pointing inwards (gekk, the Mission64 crate): when most vertex
// normals disagree with their faces, light the model with them reversed so it is not black.
void face_normals_outwards(MeshData& d) {
  std::size_t agree = 0, total = 0;
  for (std::size_t t = 0; t + 2 < d.ib.size(); t += 3) {
    const auto p = [&](std::size_t k) { return attribute(d.vb, d.ib[t + k], 0); };
    const auto n = [&](std::size_t k) { return attribute(d.vb, d.ib[t + k], 3); };
    const glm::vec3 face = glm::cross(p(1) - p(0), p(2) - p(0));
    agree += glm::dot(face, n(0) + n(1) + n(2)) > 0.0f;
    ++total;
  }
  if (total > 0 && agree * 2 < total)
    for (std::size_t v = 0; v < d.vb.size() / kStride; ++v)
      for (std::size_t k = 3; k < 6; ++k) d.vb[v * kStride + k] = -d.vb[v * kStride + k];
}

MeshData mesh_data(const Model& m, const FloatFrame& frame, const RgbaImage* skin) {
  const ExpandedMesh e = expand(m);
  MeshData d;
  d.skin = skin && skin->width > 0 ? skin : nullptr;
  d.vb.reserve(e.xyz.size() * kStride);
  for (std::size_t v = 0; v < e.xyz.size(); ++v) {
    const glm::vec3 p = gltf_direction(frame.positions[e.xyz[v]]);
    const glm::vec3 n = gltf_direction(frame.normals[e.xyz[v]]);
    const St& st = m.st[e.st[v]];
    d.vb.insert(d.vb.end(), {p.x, p.y, p.z, n.x, n.y, n.z, static_cast<float>(st.s) / static_cast<float>(m.skinwidth),
                             static_cast<float>(st.t) / static_cast<float>(m.skinheight)});
  }
  d.ib.resize(e.indices.size());
  for (std::size_t t = 0; t + 2 < e.indices.size(); t += 3) {  // MD2 faces are clockwise
    d.ib[t] = e.indices[t];
    d.ib[t + 1] = e.indices[t + 2];
    d.ib[t + 2] = e.indices[t + 1];
  }
  face_normals_outwards(d);
  return d;
}

struct Camera {
  glm::mat4 mvp;
  glm::vec3 light;
};

Camera fit_camera(std::span<const glm::vec3> fit_quake, const RenderOptions& o) {
  std::vector<glm::vec3> fit(fit_quake.size());
  std::transform(fit_quake.begin(), fit_quake.end(), fit.begin(), gltf_direction);
  const detail::CameraFit c = detail::fit_camera(fit, o);
  return {c.proj * c.view, c.light};
}

// A 4x multisampled colour + depth framebuffer (fbo[0]) resolved into a plain one (fbo[1]).
struct Target {
  GLuint fbo[2] = {}, rb[3] = {};
  GLsizei w = 0, h = 0;
};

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
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, static_cast<GLsizei>(skin.width), static_cast<GLsizei>(skin.height), 0, GL_RGBA,
               GL_UNSIGNED_BYTE, skin.pixels.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  return tex;
}

// Uploads, draws and frees one mesh; its skin (if any) is the texture on unit 0 meanwhile.
void draw_mesh(const MeshData& d, GLuint program, bool textured) {
  GLuint vao = 0, buffers[2] = {};
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(2, buffers);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(d.vb.size() * 4), d.vb.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(d.ib.size() * 4), d.ib.data(), GL_STATIC_DRAW);
  for (GLuint a = 0; a < 3; ++a) glEnableVertexAttribArray(a);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStrideBytes, reinterpret_cast<void*>(0));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kStrideBytes, reinterpret_cast<void*>(12));
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, kStrideBytes, reinterpret_cast<void*>(24));
  textured = textured && d.skin;
  const GLuint tex = textured ? upload_skin(*d.skin) : 0;
  glUniform1i(glGetUniformLocation(program, "textured"), textured ? 1 : 0);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(d.ib.size()), GL_UNSIGNED_INT, nullptr);
  if (tex) glDeleteTextures(1, &tex);
  glDeleteBuffers(2, buffers);
  glDeleteVertexArrays(1, &vao);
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

}  // namespace

RgbaImage Renderer::render(const Model& m, const FloatFrame& frame, const Bounds& fit, const RgbaImage* skin,
                           const RenderOptions& o) {
  const Mesh mesh{&m, &frame, skin};
  return render(std::span(&mesh, 1), fit, o);
}

RgbaImage Renderer::render(std::span<const Mesh> meshes, const Bounds& fit, const RenderOptions& o) {
  const std::array<glm::vec3, 8> corners = detail::box_corners(fit);
  return render(meshes, corners, o);
}

RgbaImage Renderer::render(std::span<const Mesh> meshes, std::span<const glm::vec3> fit, const RenderOptions& o) {
  std::vector<MeshData> data;
  data.reserve(meshes.size());
  for (const Mesh& mesh : meshes) {
    assert(mesh.model && mesh.frame);  // the caller's contract: a skin may be null, a model not
    data.push_back(mesh_data(*mesh.model, *mesh.frame, mesh.skin));
  }
  const Camera cam = fit_camera(fit, o);

  // The context is made current on the calling thread for this draw only, so one Renderer
  // serves every worker thread of a batch (the mesh work above runs in parallel).
  std::lock_guard lock(s_->mu);
  eglMakeCurrent(s_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, s_->context);
  struct Release {
    EGLDisplay d;
    ~Release() { eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }
  } release{s_->display};
  Target target = make_target(static_cast<GLsizei>(o.width), static_cast<GLsizei>(o.height));
  begin_frame(target, s_->program, cam, o);
  for (const MeshData& d : data) draw_mesh(d, s_->program, o.textured);
  RgbaImage img = read_back(target);
  destroy(target);
  return img;
}

}  // namespace md2
