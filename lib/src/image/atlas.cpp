// One skin from every material of an imported mesh: each textured material's used region of its
// texture (repeated where its UVs tile) times its base colour factor, each flat colour a small
// swatch, vertex colours baked in; the islands sized by each material's share of the surface,
// packed by stb_rect_pack with gutters of repeated edge texels, and the texcoords remapped.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#define STB_RECT_PACK_IMPLEMENTATION
#include <stb_rect_pack.h>

#include <glm/common.hpp>

#include "atlas_internal.hpp"
#include "md2/image.hpp"

namespace md2 {
namespace {

using detail::atlas::Island;

// Where each island lands: a square power of two from 64 up to max_side, its height then cut to
// what is used. False when they do not fit max_side.
bool pack(std::vector<Island>& islands, uint32_t gutter, uint32_t max_side, uint32_t& width, uint32_t& height) {
  for (uint32_t side = 64; side <= max_side; side *= 2) {
    std::vector<stbrp_rect> rects(islands.size());
    for (std::size_t i = 0; i < islands.size(); ++i)
      rects[i] = {static_cast<int>(i),
                  static_cast<int>(islands[i].pixels.width + 2 * gutter),
                  static_cast<int>(islands[i].pixels.height + 2 * gutter),
                  0,
                  0,
                  0};
    std::vector<stbrp_node> nodes(side);
    stbrp_context ctx;
    stbrp_init_target(&ctx, static_cast<int>(side), static_cast<int>(side), nodes.data(), static_cast<int>(side));
    if (!stbrp_pack_rects(&ctx, rects.data(), static_cast<int>(rects.size()))) continue;
    height = 0;
    for (const stbrp_rect& r : rects) {
      Island& is = islands[static_cast<std::size_t>(r.id)];
      is.x = static_cast<uint32_t>(r.x) + gutter, is.y = static_cast<uint32_t>(r.y) + gutter;
      height = std::max(height, static_cast<uint32_t>(r.y + r.h));
    }
    width = side, height = std::min(side, (height + 7) / 8 * 8);
    return true;
  }
  return false;
}

// The island's pixels at (x, y), its edge repeated `gutter` texels around it (so filtering and
// mipmaps sample the island's own colour at its border).
void blit(RgbaImage& atlas, const Island& is, uint32_t gutter) {
  const auto gx = static_cast<int64_t>(is.x) - gutter, gy = static_cast<int64_t>(is.y) - gutter;
  for (int64_t y = gy; y < static_cast<int64_t>(is.y + is.pixels.height + gutter); ++y)
    for (int64_t x = gx; x < static_cast<int64_t>(is.x + is.pixels.width + gutter); ++x) {
      if (x < 0 || y < 0 || x >= atlas.width || y >= atlas.height) continue;
      const auto sx = static_cast<uint32_t>(std::clamp<int64_t>(x - is.x, 0, is.pixels.width - 1));
      const auto sy = static_cast<uint32_t>(std::clamp<int64_t>(y - is.y, 0, is.pixels.height - 1));
      const uint8_t* from = &is.pixels.pixels[(std::size_t{sy} * is.pixels.width + sx) * 4];
      std::copy(from, from + 4,
                &atlas.pixels[(static_cast<std::size_t>(y) * atlas.width + static_cast<std::size_t>(x)) * 4]);
    }
}

// Every vertex's texcoord in the atlas: its island's rectangle, scaled from the region it
// covers in its own texture (a swatch: its centre).
void remap(ImportedMesh& m, const std::vector<Island>& islands, const std::vector<uint32_t>& island_of, uint32_t width,
           uint32_t height) {
  for (std::size_t v = 0; v < m.texcoords.size(); ++v) {
    const Island& is = islands[island_of[v]];
    glm::dvec2 at(0.5 * is.pixels.width, 0.5 * is.pixels.height);
    if (is.texture) {
      const glm::dvec2 uv = detail::atlas::finite_uv(m.texcoords[v]);
      at = (uv * glm::dvec2(is.texture_size) - glm::dvec2(is.origin)) * is.scale;
    }
    at = glm::clamp(at, glm::dvec2(0.0), glm::dvec2(is.pixels.width, is.pixels.height));
    m.texcoords[v] = glm::vec2((is.x + at.x) / width, (is.y + at.y) / height);
  }
}

Diagnostic note(const ImportedMesh& m, const detail::atlas::Plan& plan, uint32_t width, uint32_t height) {
  char density[64] = "flat colours only";
  if (plan.texels_per_unit > 0.0)
    std::snprintf(density, sizeof density, "about %.1f texels per unit of surface", plan.texels_per_unit);
  const std::vector<bool> used = detail::atlas::used_materials(m);
  const auto n = static_cast<std::size_t>(std::count(used.begin(), used.end(), true));
  return diagnostic(
      Code::IMPORT_ATLAS, 0,
      {std::to_string(n) + (n == 1 ? " material is" : " materials are"),
       std::to_string(width) + "x" + std::to_string(height), density, std::to_string(plan.swatches), plan.unreadable});
}

// Swatches do not shrink with the texel budget: more than fill the largest atlas end the plan.
bool swatches_fit(const detail::atlas::Plan& plan, const AtlasOptions& o) {
  const uint64_t cell = uint64_t{std::max(o.swatch, 1u) + 2 * o.gutter};
  return uint64_t{plan.swatches} * cell * cell <= uint64_t{o.max_side} * o.max_side;
}

Diagnostic skipped(const std::string& why) { return diagnostic(Code::IMPORT_ATLAS_SKIPPED, 0, {why}); }

}  // namespace

std::vector<Diagnostic> atlas_materials(ImportedMesh& mesh, const AtlasOptions& o) {
  if (!detail::atlas::needed(mesh)) return {};
  const detail::atlas::Sources src = detail::atlas::sources(mesh, o);
  detail::atlas::Plan plan;
  uint32_t width = 0, height = 0;
  for (double budget = 0.5 * o.max_side * o.max_side; budget >= 64.0; budget *= 0.6) {
    plan = detail::atlas::plan(mesh, src, o, budget);
    if (!swatches_fit(plan, o))
      return {skipped(std::to_string(plan.swatches) + " flat colours are more than one skin holds")};
    if (pack(plan.islands, o.gutter, o.max_side, width, height)) break;
    width = 0;
  }
  if (plan.islands.empty()) return {};  // no triangle to paint
  if (width == 0) return {skipped("the islands do not fit a " + std::to_string(o.max_side) + " square")};
  const uint64_t vertices = mesh.texcoords.size() + detail::atlas::splits(mesh, plan);
  if (vertices * mesh.frames.size() > kMaxImportVertexFrames)
    return {skipped("splitting the vertices its colours need makes " + std::to_string(vertices) + " vertices x " +
                    std::to_string(mesh.frames.size()) + " frames")};
  std::vector<Diagnostic> out = {note(mesh, plan, width, height)};  // before the split: its materials
  RgbaImage atlas{width, height, std::vector<uint8_t>(std::size_t{width} * height * 4, 0)};
  for (const Island& is : plan.islands) blit(atlas, is, o.gutter);
  detail::atlas::split_for(mesh, plan);
  remap(mesh, plan.islands, plan.island_of, width, height);
  mesh.image = encode_png(atlas);
  mesh.image_name = "atlas.png";
  mesh.materials.clear(), mesh.vertex_material.clear(), mesh.colours.clear();
  std::erase_if(mesh.notes, [](const Diagnostic& d) { return d.code == Code::IMPORT_MATERIALS_MERGED; });
  return out;
}

}  // namespace md2
