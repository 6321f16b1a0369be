// Offscreen rendering with OpenGL 3.3 core through EGL, no window system: EGL_MESA_platform_
// surfaceless (Mesa; llvmpipe on a machine without a GPU) or an EGL device. libepoxy loads GL;
// it aborts the process when no EGL vendor offers EGL_EXT_platform_base, so the client
// extensions are checked first.
#include <array>
#include <cassert>
#include <cstring>
#include <map>
#include <mutex>
#include <span>
#include <vector>

#include <glm/common.hpp>

#include "camera.hpp"
#include "md2/render.hpp"
#include "render_gl.hpp"

namespace md2 {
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

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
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

// Mesa hands every caller the same EGLDisplay for a platform, and eglTerminate ends it for all
// of them, their contexts included: the Renderers of a process share the display, counted, and
// the last one to go terminates it.
std::mutex display_mutex;
std::map<EGLDisplay, int> display_users;

bool retain_display(EGLDisplay d) {
  const std::lock_guard lock(display_mutex);
  EGLint major = 0, minor = 0;
  if (display_users[d] == 0 && !eglInitialize(d, &major, &minor)) {
    display_users.erase(d);
    return false;
  }
  ++display_users[d];
  return true;
}

void release_display(EGLDisplay d) {
  const std::lock_guard lock(display_mutex);
  if (--display_users[d] > 0) return;
  display_users.erase(d);
  eglTerminate(d);
}

// An OpenGL 3.3 core context, current, with no surface.
bool make_context(Renderer::State& st, std::string& error) {
  if (!eglBindAPI(EGL_OPENGL_API)) {
    error = "EGL cannot bind OpenGL";
    return false;
  }
  const EGLint config_attrs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  eglChooseConfig(st.display, config_attrs, &config, 1, &configs);
  const EGLint context_attrs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  st.context = eglCreateContext(st.display, configs > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, context_attrs);
  if (st.context == EGL_NO_CONTEXT || !eglMakeCurrent(st.display, EGL_NO_SURFACE, EGL_NO_SURFACE, st.context)) {
    error = "no OpenGL 3.3 core context without a surface";
    return false;
  }
  return true;
}

// The mesh program and the VAT program; a failure to build either is an error.
bool link_programs(Renderer::State& st, std::string& error) {
  st.program = gl::link_program(kVertex, gl::kFragment, error);
  if (!st.program) return false;
  st.vat_program = gl::link_program(gl::kVatVertex, gl::kFragment, error);
  if (!st.vat_program) error = "VAT " + error;
  return st.vat_program != 0;
}

}  // namespace

Renderer::Renderer(std::unique_ptr<State> s) : s_(std::move(s)) {}

Renderer::~Renderer() {
  if (!s_) return;
  if (s_->context != EGL_NO_CONTEXT) {
    eglMakeCurrent(s_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(s_->display, s_->context);
  }
  if (s_->display != EGL_NO_DISPLAY) release_display(s_->display);
}

std::string Renderer::description() const { return s_->description; }

std::unique_ptr<Renderer> Renderer::create(std::string& error) {
  auto s = std::make_unique<State>();
  const EGLDisplay display = open_display(error);
  if (display == EGL_NO_DISPLAY) return nullptr;
  if (!retain_display(display)) {
    error = "eglInitialize failed (no usable driver)";
    return nullptr;
  }
  s->display = display;  // from here on the destructor releases it
  auto r = std::unique_ptr<Renderer>(new Renderer(std::move(s)));
  State& st = *r->s_;
  if (!make_context(st, error)) return nullptr;
  st.description = std::string(reinterpret_cast<const char*>(glGetString(GL_VERSION))) + ", " +
                   reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  if (!link_programs(st, error)) return nullptr;
  eglMakeCurrent(st.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);  // render() binds it
  return r;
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

void face_normals_outwards(MeshData& d) {
  const auto position = [&](uint32_t v) { return attribute(d.vb, v, 0); };
  const auto normal = [&](uint32_t v) { return attribute(d.vb, v, 3); };
  if (gl::normals_point_inwards(d.ib, position, normal))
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
  const GLuint tex = textured ? gl::upload_skin(*d.skin) : 0;
  glUniform1i(glGetUniformLocation(program, "textured"), textured ? 1 : 0);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(d.ib.size()), GL_UNSIGNED_INT, nullptr);
  if (tex) glDeleteTextures(1, &tex);
  glDeleteBuffers(2, buffers);
  glDeleteVertexArrays(1, &vao);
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
  const gl::Camera cam = gl::fit_camera(*s_, fit, o);
  const gl::Current current(*s_);  // the mesh work above runs in parallel on a batch's threads
  gl::Target target = gl::make_target(static_cast<GLsizei>(o.width), static_cast<GLsizei>(o.height));
  gl::begin_frame(target, s_->program, cam, o);
  for (const MeshData& d : data) draw_mesh(d, s_->program, o.textured);
  RgbaImage img = gl::read_back(target);
  gl::destroy(target);
  return img;
}

}  // namespace md2
