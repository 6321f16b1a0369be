// The skin atlas's plan (atlas_plan.cpp), private to atlas*.cpp: what each material becomes (an
// island of its texture's used region, or a swatch of one colour) and which island each corner
// samples.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "md2/image.hpp"

namespace md2::detail::atlas {

struct Island {
  RgbaImage pixels;            // at its size in the atlas
  bool texture = false;        // a region of a texture; else a swatch (its texcoords its centre)
  glm::dvec2 texture_size{0};  // the source texture's size: texcoord * size = texel
  glm::dvec2 origin{0};        // the region's first texel in the texture (negative where it tiles)
  glm::dvec2 scale{1.0};       // atlas texels per source texel
  uint32_t x = 0, y = 0;       // where it lands (pack)
};

// A material's triangles at rest: their surface (Quake units squared) and texcoord bounds.
struct Usage {
  double area = 0.0;
  glm::dvec2 lo{INFINITY}, hi{-INFINITY};
  std::vector<std::size_t> tris;  // the first index of each
};

// What the islands are made from, once for every budget tried: each material's usage, and each
// textured one's region of its texture at full size (its factor and vertex colours applied).
struct Sources {
  std::vector<Usage> usage;              // per material
  std::map<std::size_t, Island> native;  // by material
  double area = 0.0;                     // the textured materials' surface
  std::string unreadable;                // as Plan's
};

struct Plan {
  std::vector<Island> islands;
  std::vector<uint32_t> corner_island;  // per index: the island that corner samples
  std::vector<uint32_t> island_of;      // per vertex, after split_for
  double texels_per_unit = 0.0;         // the density aimed at (texels per Quake unit)
  uint32_t swatches = 0;                // flat colours
  std::string unreadable;               // "" or "; IMAGE does not decode: its factor alone"
};

// A texcoord as the atlas reads it: finite, within +-65536 (a hostile file's NaN is 0).
glm::dvec2 finite_uv(glm::vec2 uv);

// Which materials a triangle uses (by the vertex_material of each index; the caller's checked).
std::vector<bool> used_materials(const ImportedMesh& m);
// Whether the mesh needs one: more than one look (textures, factors, flat colours) or vertex
// colours. One texture with a white factor and no colours is used as it is, and materials that
// are all glTF's default (white, no texture) give the plain skin they gave before.
bool needed(const ImportedMesh& m);
// Each textured material's texture decoded once (by image_index) and its region, at most
// max_texels of each in all (a header is read before its image is decoded); `unreadable` names
// one that does not decode or does not fit (its material is then its factor alone).
Sources sources(const ImportedMesh& m, const AtlasOptions& o);
// The islands for about `budget` texels of texture over the whole surface.
Plan plan(const ImportedMesh& m, const Sources& src, const AtlasOptions& o, double budget);
// How many vertex copies split_for would add.
uint64_t splits(const ImportedMesh& m, const Plan& plan);
// A vertex whose corners sample different islands (vertex colours baked per triangle) is split
// into one copy per island (every frame's position and normal copied); fills island_of.
void split_for(ImportedMesh& m, Plan& plan);

}  // namespace md2::detail::atlas
