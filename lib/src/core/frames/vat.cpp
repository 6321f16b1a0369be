// Vertex animation textures: every baked frame's positions and normals as texels, one column
// per MD2 vertex and one row per frame (a frame wraps onto more rows past max_width), in the
// glTF writer's axes and scale, as SideFX Labs' soft-body VAT lays them out (docs/vat.md).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/common.hpp>

#include "core/common/internal.hpp"
#include "md2/core.hpp"

namespace md2 {

VatLayout vat_layout(uint32_t vertices, uint32_t frames, uint32_t max_width) {
  VatLayout l;
  l.vertices = std::max(vertices, 1u);
  l.frames = std::max(frames, 1u);
  max_width = std::max(max_width, 1u);
  l.width = std::min(l.vertices, max_width);
  l.rows_per_frame = (l.vertices + l.width - 1) / l.width;
  const uint64_t height = uint64_t{l.rows_per_frame} * l.frames;
  l.height = height > UINT32_MAX ? UINT32_MAX : static_cast<uint32_t>(height);
  return l;
}

glm::vec2 VatLayout::texcoord(uint32_t vertex) const {
  return {(static_cast<float>(vertex % width) + 0.5f) / static_cast<float>(width),
          (static_cast<float>(vertex / width) + 0.5f) / static_cast<float>(height)};
}

std::size_t VatLayout::texel(uint32_t frame, uint32_t vertex) const {
  const std::size_t row = std::size_t{frame} * rows_per_frame + vertex / width;
  return row * width + vertex % width;
}

namespace {

void put(std::vector<float>& texels, std::size_t texel, glm::vec3 v) {
  float* p = texels.data() + texel * 4;
  p[0] = v.x, p[1] = v.y, p[2] = v.z, p[3] = 1.0f;
}

// Bounds of the stored values over every texel that holds a vertex.
void measure(Vat& vat) {
  const VatLayout& l = vat.layout;
  for (uint32_t f = 0; f < l.frames; ++f)
    for (uint32_t v = 0; v < l.vertices; ++v) {
      const float* p = vat.positions.data() + l.texel(f, v) * 4;
      const glm::vec3 x(p[0], p[1], p[2]);
      vat.min = f == 0 && v == 0 ? x : glm::min(vat.min, x);
      vat.max = f == 0 && v == 0 ? x : glm::max(vat.max, x);
    }
}

}  // namespace

Vat make_vat(const Model& model, std::span<const FloatFrame> frames, const VatOptions& o) {
  Vat vat;
  vat.mode = o.mode;
  vat.layout = vat_layout(model.num_xyz, static_cast<uint32_t>(frames.size()), o.max_width);
  const VatLayout& l = vat.layout;
  if (l.width > kVatMaxSide || l.height > kVatMaxSide || frames.size() != l.frames) return vat;
  const std::size_t texels = std::size_t{l.width} * l.height;
  vat.positions.assign(texels * 4, 0.0f);
  vat.normals.assign(texels * 4, 0.0f);
  if (model.num_xyz == 0) return vat;
  vat.base = frames[0];
  const ExpandedMesh e = expand(model);
  for (uint32_t f = 0; f < l.frames; ++f) {
    uint32_t repaired = 0;
    const std::vector<glm::vec3> n = gltf::xyz_normals(frames[f], e, repaired);
    for (uint32_t v = 0; v < l.vertices; ++v) {
      glm::vec3 p = gltf_direction(frames[f].positions[v]) * o.scale;
      if (o.mode == VatMode::offset) p -= gltf_direction(vat.base.positions[v]) * o.scale;
      put(vat.positions, l.texel(f, v), p);
      put(vat.normals, l.texel(f, v), n[v] * 0.5f + 0.5f);
    }
  }
  measure(vat);
  return vat;
}

std::vector<uint16_t> vat_quantize(std::span<const float> texels, glm::vec3 min, glm::vec3 max, uint32_t levels) {
  std::vector<uint16_t> out(texels.size());
  const float top = static_cast<float>(levels);
  for (std::size_t i = 0; i < texels.size(); ++i) {
    const std::size_t c = i % 4;
    float unit = 1.0f;
    if (c < 3) {
      const float extent = max[static_cast<int>(c)] - min[static_cast<int>(c)];
      unit = extent > 0.0f ? (texels[i] - min[static_cast<int>(c)]) / extent : 0.0f;
    }
    out[i] = static_cast<uint16_t>(std::lround(std::clamp(unit, 0.0f, 1.0f) * top));
  }
  return out;
}

}  // namespace md2
