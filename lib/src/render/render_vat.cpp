// A vertex animation texture drawn as a VAT shader draws it (docs/vat.md): the static mesh, and
// a vertex shader that fetches each vertex's texel in the rows of frames a and b (TEXCOORD_1
// plus whole frames down the image) and lerps them. What it shows should be the baked frame that
// Renderer::render draws from the geometry: the tests compare the two.
#include <span>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "md2/render.hpp"
#include "render_gl.hpp"

namespace md2 {

namespace gl {

const char* const kVatVertex = R"(#version 330 core
layout(location = 0) in vec3 position;  // metres, glTF axes
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv0;
layout(location = 3) in vec2 uv1;
uniform sampler2D vat_pos;
uniform sampler2D vat_nrm;
uniform float height, rows_per_frame, frame_a, frame_b, t;
uniform int remapped, offsets;
uniform vec3 bmin, bmax;
uniform float inv_scale;
uniform mat4 mvp;
uniform float normal_sign;
out vec3 v_normal;
out vec2 v_uv;
vec2 frame_uv(float frame) { return vec2(uv1.x, uv1.y + frame * rows_per_frame / height); }
vec3 frame_position(vec2 uv) {
  vec3 p = texture(vat_pos, uv).xyz;
  if (remapped != 0) p = bmin + p * (bmax - bmin);
  if (offsets != 0) p += position;
  return p;
}
vec3 frame_normal(vec2 uv) { return texture(vat_nrm, uv).xyz * 2.0 - 1.0; }
void main() {
  vec2 a = frame_uv(frame_a), b = frame_uv(frame_b);
  vec3 p = mix(frame_position(a), frame_position(b), t);
  vec3 n = mix(frame_normal(a), frame_normal(b), t);
  v_normal = length(n) > 1e-6 ? normalize(n) * normal_sign : vec3(0.0);  // 0: the fragment's flat light
  v_uv = uv0;
  gl_Position = mvp * vec4(p * inv_scale, 1.0);  // the camera works in Quake units
})";

}  // namespace gl

namespace {

constexpr std::size_t kStride = 10;  // position, normal, uv0, uv1
constexpr GLsizei kStrideBytes = kStride * sizeof(float);

// The caller's contract: one normal and two uvs a vertex, indices in range, whole textures.
[[maybe_unused]] bool well_formed(const Renderer::VatMesh& m) {
  const std::size_t n = m.positions.size(), texels = std::size_t{m.width} * m.height * 4;
  bool ok = m.normals.size() == n && m.uv0.size() == n && m.uv1.size() == n && m.indices.size() % 3 == 0;
  ok = ok && texels > 0 && m.position_texels.size() >= texels && m.normal_texels.size() >= texels;
  for (uint32_t i : m.indices) ok = ok && i < n;
  return ok && m.scale > 0.0f;
}

std::vector<float> interleave(const Renderer::VatMesh& m) {
  std::vector<float> vb;
  vb.reserve(m.positions.size() * kStride);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3 p = m.positions[v], n = m.normals[v];
    const glm::vec2 a = m.uv0[v], b = m.uv1[v];
    vb.insert(vb.end(), {p.x, p.y, p.z, n.x, n.y, n.z, a.x, a.y, b.x, b.y});
  }
  return vb;
}

// +1, or -1 where the static mesh's normals point inwards (as render() repairs them).
float normal_sign(const Renderer::VatMesh& m) {
  const auto position = [&](uint32_t v) { return m.positions[v]; };
  const auto normal = [&](uint32_t v) { return m.normals[v]; };
  return gl::normals_point_inwards(m.indices, position, normal) ? -1.0f : 1.0f;
}

struct VertexArray {
  GLuint vao = 0, buffers[2] = {};
};

VertexArray upload_vertices(const std::vector<float>& vb, std::span<const uint32_t> ib) {
  VertexArray va;
  glGenVertexArrays(1, &va.vao);
  glBindVertexArray(va.vao);
  glGenBuffers(2, va.buffers);
  glBindBuffer(GL_ARRAY_BUFFER, va.buffers[0]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vb.size() * 4), vb.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, va.buffers[1]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(ib.size() * 4), ib.data(), GL_STATIC_DRAW);
  const std::size_t offsets[4] = {0, 12, 24, 32}, sizes[4] = {3, 3, 2, 2};
  for (GLuint a = 0; a < 4; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, static_cast<GLint>(sizes[a]), GL_FLOAT, GL_FALSE, kStrideBytes,
                          reinterpret_cast<void*>(offsets[a]));
  }
  return va;
}

void destroy(VertexArray& va) {
  glDeleteBuffers(2, va.buffers);
  glDeleteVertexArrays(1, &va.vao);
}

// The texels as they are in memory, first row first: GL puts that row at t = 0, so uv.y =
// (row + 0.5) / height fetches `row`, as TEXCOORD_1 (top-left origin) addresses it. NEAREST
// and no mipmaps: each texel is one vertex, never a blend of neighbours.
GLuint upload_texels(GLenum unit, std::span<const float> texels, uint32_t width, uint32_t height) {
  GLuint tex = 0;
  glActiveTexture(unit);
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, static_cast<GLsizei>(width), static_cast<GLsizei>(height), 0, GL_RGBA,
               GL_FLOAT, texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  return tex;
}

void set_vat_uniforms(GLuint program, const Renderer::VatMesh& m, float sign) {
  const auto at = [program](const char* name) { return glGetUniformLocation(program, name); };
  glUniform1i(at("vat_pos"), 1);
  glUniform1i(at("vat_nrm"), 2);
  glUniform1f(at("height"), static_cast<float>(m.height));
  glUniform1f(at("rows_per_frame"), static_cast<float>(m.rows_per_frame));
  glUniform1f(at("frame_a"), static_cast<float>(m.frame_a));
  glUniform1f(at("frame_b"), static_cast<float>(m.frame_b));
  glUniform1f(at("t"), m.t);
  glUniform1i(at("remapped"), m.remapped ? 1 : 0);
  glUniform1i(at("offsets"), m.offsets ? 1 : 0);
  glUniform3fv(at("bmin"), 1, glm::value_ptr(m.min));
  glUniform3fv(at("bmax"), 1, glm::value_ptr(m.max));
  glUniform1f(at("inv_scale"), 1.0f / m.scale);
  glUniform1f(at("normal_sign"), sign);
}

// Uploads, draws and frees the mesh: skin on unit 0 (as render()'s), positions 1, normals 2.
void draw_vat(const Renderer::VatMesh& m, const std::vector<float>& vb, GLuint program, bool textured) {
  VertexArray va = upload_vertices(vb, m.indices);
  textured = textured && m.skin && m.skin->width > 0;
  glActiveTexture(GL_TEXTURE0);
  const GLuint skin = textured ? gl::upload_skin(*m.skin) : 0;
  const GLuint textures[2] = {upload_texels(GL_TEXTURE1, m.position_texels, m.width, m.height),
                              upload_texels(GL_TEXTURE2, m.normal_texels, m.width, m.height)};
  glActiveTexture(GL_TEXTURE0);  // render() uploads its skins to the active unit
  glUniform1i(glGetUniformLocation(program, "textured"), textured ? 1 : 0);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(m.indices.size()), GL_UNSIGNED_INT, nullptr);
  glDeleteTextures(2, textures);
  if (skin) glDeleteTextures(1, &skin);
  destroy(va);
}

}  // namespace

RgbaImage Renderer::render_vat(const VatMesh& m, std::span<const glm::vec3> fit, const RenderOptions& o) {
  if (!well_formed(m)) return {};
  const std::vector<float> vb = interleave(m);
  const float sign = normal_sign(m);
  const gl::Camera cam = gl::fit_camera(*s_, fit, o);
  const gl::Current current(*s_);
  GLint max_side = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_side);
  if (m.width > static_cast<uint32_t>(max_side) || m.height > static_cast<uint32_t>(max_side)) return {};
  gl::Target target = gl::make_target(static_cast<GLsizei>(o.width), static_cast<GLsizei>(o.height));
  gl::begin_frame(target, s_->vat_program, cam, o);
  set_vat_uniforms(s_->vat_program, m, sign);
  draw_vat(m, vb, s_->vat_program, o.textured);
  RgbaImage img = gl::read_back(target);
  gl::destroy(target);
  return img;
}

}  // namespace md2
