// The skin atlas's plan: each material's surface and texcoord range, its island (the used region
// of its texture times its factor, vertex colours rasterised over it) sized by its share of the
// surface, or swatches of flat colour; and the vertex splits that per-triangle colours need.
#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "atlas_internal.hpp"

namespace md2::detail::atlas {

glm::dvec2 finite_uv(glm::vec2 uv) {
  const auto one = [](float x) {
    return std::isfinite(x) ? std::clamp(static_cast<double>(x), -65536.0, 65536.0) : 0.0;
  };
  return {one(uv.x), one(uv.y)};
}

namespace {

std::vector<Usage> usage(const ImportedMesh& m) {
  std::vector<Usage> u(m.materials.size());
  const std::vector<glm::vec3>& p = m.frames.front().positions;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    Usage& mu = u[m.vertex_material[m.indices[t]]];
    const glm::vec3 a = p[m.indices[t]], b = p[m.indices[t + 1]], c = p[m.indices[t + 2]];
    const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
    if (std::isfinite(area)) mu.area += area;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec2 uv = finite_uv(m.texcoords[m.indices[t + static_cast<std::size_t>(k)]]);
      mu.lo = glm::min(mu.lo, uv), mu.hi = glm::max(mu.hi, uv);
    }
    mu.tris.push_back(t);
  }
  return u;
}

// sRGB <-> linear light (IEC 61966-2-1), for the factor and the vertex colours, which glTF
// gives in linear light, over the texture's sRGB texels.
float linear(uint8_t c) {
  const float s = static_cast<float>(c) / 255.0f;
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}
float unit(float x) { return std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f; }
uint8_t srgb(float l) {
  l = unit(l);
  const float s = l <= 0.0031308f ? l * 12.92f : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::lround(s * 255.0f));
}
const std::array<float, 256>& to_linear() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = linear(static_cast<uint8_t>(i));
    return t;
  }();
  return table;
}

void multiply(uint8_t* px, glm::vec4 by) {
  const std::array<float, 256>& lin = to_linear();
  for (int k = 0; k < 3; ++k) px[k] = srgb(lin[px[k]] * by[k]);
  px[3] = static_cast<uint8_t>(std::lround(static_cast<float>(px[3]) * unit(by[3])));
}

glm::vec4 factor_of(const ImportMaterial& mat) { return {mat.factor[0], mat.factor[1], mat.factor[2], mat.factor[3]}; }

// The texels the texcoords cover, a texel of margin around, repeated where they tile; at most
// max_region a side: its first texel and its size.
std::pair<glm::dvec2, glm::dvec2> region_box(const RgbaImage& tex, const Usage& u, uint32_t max_region) {
  const glm::dvec2 size(tex.width, tex.height);
  const glm::dvec2 lo = glm::floor(u.lo * size) - 1.0, hi = glm::ceil(u.hi * size) + 1.0;
  return {lo, glm::clamp(hi - lo, glm::dvec2(1.0), glm::dvec2(max_region))};
}

// Texel v of a texture n texels wide, as its sampler wraps it.
uint32_t wrapped(int64_t v, uint32_t n, ImportMaterial::Wrap how) {
  const auto size = static_cast<int64_t>(n);
  if (how == ImportMaterial::Wrap::clamp) return static_cast<uint32_t>(std::clamp<int64_t>(v, 0, size - 1));
  const int64_t period = how == ImportMaterial::Wrap::mirror ? 2 * size : size;
  const int64_t r = ((v % period) + period) % period;
  return static_cast<uint32_t>(r < size ? r : period - 1 - r);
}

Island region(const RgbaImage& tex, const Usage& u, const ImportMaterial& mat, uint32_t max_region) {
  const glm::vec4 factor = factor_of(mat);
  Island is;
  is.texture = true;
  is.texture_size = glm::dvec2(tex.width, tex.height);
  const auto [lo, size] = region_box(tex, u, max_region);
  is.origin = lo;
  is.pixels = {static_cast<uint32_t>(size.x), static_cast<uint32_t>(size.y), {}};
  is.pixels.pixels.resize(std::size_t{is.pixels.width} * is.pixels.height * 4);
  for (uint32_t y = 0; y < is.pixels.height; ++y)
    for (uint32_t x = 0; x < is.pixels.width; ++x) {
      const uint32_t sx = wrapped(static_cast<int64_t>(lo.x) + x, tex.width, mat.wrap[0]),
                     sy = wrapped(static_cast<int64_t>(lo.y) + y, tex.height, mat.wrap[1]);
      uint8_t* to = &is.pixels.pixels[(std::size_t{y} * is.pixels.width + x) * 4];
      std::copy_n(&tex.pixels[(std::size_t{sy} * tex.width + sx) * 4], 4, to);
      multiply(to, factor);
    }
  return is;
}

// Vertex colours over a textured island: each triangle rasterised in the region's texels, its
// corners' colours interpolated; a texel two triangles cover takes the first's.
void bake_colours(const ImportedMesh& m, const Usage& u, Island& is) {
  std::vector<bool> done(std::size_t{is.pixels.width} * is.pixels.height, false);
  // The texels visited, over every triangle, at most 8 times the island's: a file of many
  // triangles each over the whole region costs no more than a few passes over it.
  uint64_t budget = uint64_t{8} * done.size();
  for (const std::size_t t : u.tris) {
    glm::dvec2 p[3];
    glm::vec4 c[3];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[t + static_cast<std::size_t>(k)];
      p[k] = finite_uv(m.texcoords[v]) * is.texture_size - is.origin, c[k] = m.colours[v];
    }
    const double area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
    if (std::abs(area) < 1e-12) continue;
    const glm::dvec2 lo = glm::max(glm::floor(glm::min(p[0], glm::min(p[1], p[2]))), glm::dvec2(0.0));
    const glm::dvec2 hi = glm::min(glm::ceil(glm::max(p[0], glm::max(p[1], p[2]))),
                                   glm::dvec2(is.pixels.width - 1, is.pixels.height - 1));
    const double visits = std::max(0.0, hi.x - lo.x + 1) * std::max(0.0, hi.y - lo.y + 1);
    if (visits > static_cast<double>(budget)) break;
    budget -= static_cast<uint64_t>(visits);
    for (double y = lo.y; y <= hi.y; ++y)
      for (double x = lo.x; x <= hi.x; ++x) {
        const glm::dvec2 q(x + 0.5, y + 0.5);
        const double b1 = ((q.x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (q.y - p[0].y)) / area;
        const double b2 = ((p[1].x - p[0].x) * (q.y - p[0].y) - (q.x - p[0].x) * (p[1].y - p[0].y)) / area;
        const double b0 = 1.0 - b1 - b2, e = -0.5 / std::max({std::abs(area), 1.0});
        const std::size_t i = static_cast<std::size_t>(y) * is.pixels.width + static_cast<std::size_t>(x);
        if (b0 < e || b1 < e || b2 < e || done[i]) continue;
        done[i] = true;
        multiply(&is.pixels.pixels[i * 4],
                 static_cast<float>(b0) * c[0] + static_cast<float>(b1) * c[1] + static_cast<float>(b2) * c[2]);
      }
  }
}

// A flat colour's texel, as the swatch holds it.
std::array<uint8_t, 4> texel(glm::vec4 linear_colour) {
  return {srgb(linear_colour.r), srgb(linear_colour.g), srgb(linear_colour.b),
          static_cast<uint8_t>(std::lround(unit(linear_colour.a) * 255))};
}

Island swatch(std::array<uint8_t, 4> px, uint32_t side) {
  side = std::max(side, 1u);
  Island is;
  is.pixels = {side, side, {}};
  for (uint32_t i = 0; i < side * side; ++i) is.pixels.pixels.insert(is.pixels.pixels.end(), px.begin(), px.end());
  return is;
}

// The swatch of a colour (one per distinct 8-bit colour over the whole atlas).
struct Swatches {
  Plan& plan;
  uint32_t side;
  std::map<std::array<uint8_t, 4>, uint32_t> index;
  uint32_t of(glm::vec4 linear_colour) {
    const std::array<uint8_t, 4> px = texel(linear_colour);
    const auto [it, fresh] = index.try_emplace(px, static_cast<uint32_t>(plan.islands.size()));
    if (fresh) plan.islands.push_back(swatch(px, side)), ++plan.swatches;
    return it->second;
  }
};

// An untextured material: one swatch of its factor, or with vertex colours one per triangle
// (its corners' mean).
void flat(const ImportedMesh& m, const ImportMaterial& mat, const Usage& u, Swatches& sw, Plan& plan) {
  for (const std::size_t t : u.tris) {
    glm::vec4 c = factor_of(mat);
    if (!m.colours.empty())
      c *= (m.colours[m.indices[t]] + m.colours[m.indices[t + 1]] + m.colours[m.indices[t + 2]]) / 3.0f;
    const uint32_t island = sw.of(c);
    for (std::size_t k = 0; k < 3; ++k) plan.corner_island[t + k] = island;
  }
}

// A textured material's island at its share of `budget` texels (never above its own texels).
void textured(const Island& native, const Usage& u, double share, double budget, Plan& plan) {
  Island is = native;
  const double texels = static_cast<double>(is.pixels.width) * is.pixels.height;
  const double k = std::min(1.0, std::sqrt(std::max(share * budget, 1.0) / texels));
  const auto w = static_cast<uint32_t>(std::max(1.0, std::round(is.pixels.width * k)));
  const auto h = static_cast<uint32_t>(std::max(1.0, std::round(is.pixels.height * k)));
  is.scale = glm::dvec2(static_cast<double>(w) / is.pixels.width, static_cast<double>(h) / is.pixels.height);
  is.pixels = resize_image(is.pixels, w, h);
  const auto island = static_cast<uint32_t>(plan.islands.size());
  plan.islands.push_back(std::move(is));
  for (const std::size_t t : u.tris)
    for (std::size_t k2 = 0; k2 < 3; ++k2) plan.corner_island[t + k2] = island;
}

}  // namespace

std::vector<bool> used_materials(const ImportedMesh& m) {
  std::vector<bool> used(m.materials.size(), false);
  for (const uint32_t i : m.indices) used[m.vertex_material[i]] = true;
  return used;
}

bool needed(const ImportedMesh& m) {
  if (m.materials.empty() || m.vertex_material.size() != m.texcoords.size() || m.frames.empty()) return false;
  for (const uint32_t i : m.indices)
    if (i >= m.texcoords.size() || m.vertex_material[i] >= m.materials.size()) return false;
  for (const FloatFrame& f : m.frames)
    if (f.positions.size() != m.texcoords.size()) return false;
  if (!m.colours.empty()) return m.colours.size() == m.texcoords.size();
  std::vector<const ImportMaterial*> used;  // the materials a triangle uses, in material order
  const std::vector<bool> uses = used_materials(m);
  for (std::size_t i = 0; i < uses.size(); ++i)
    if (uses[i]) used.push_back(&m.materials[i]);
  const auto white = [](const ImportMaterial* mat) { return mat->factor == std::array{1.0f, 1.0f, 1.0f, 1.0f}; };
  const auto plain = [&](const ImportMaterial* mat) { return mat->image_index < 0 && white(mat); };  // glTF's default
  if (used.empty() || std::all_of(used.begin(), used.end(), plain)) return false;  // IMPORT_SKIN_PLAIN, as before
  for (const ImportMaterial* mat : used)
    if (mat->image_index < 0 || mat->image_index != used.front()->image_index || !white(mat)) return true;
  return false;
}

// Each image once (by image_index), the first material that holds its bytes decoding it; one
// that does not decode, or would pass max_texels, is tried once and left out.
std::map<int, RgbaImage> decode_textures(const ImportedMesh& m, uint64_t max_texels, std::string& unreadable) {
  std::map<int, RgbaImage> out;
  std::map<int, bool> tried;
  uint64_t spent = 0;
  for (const ImportMaterial& mat : m.materials) {
    if (mat.image_index < 0 || tried.count(mat.image_index)) continue;
    tried[mat.image_index] = true;
    const auto size = image_size(mat.image);  // its header, before anything is decoded
    const uint64_t texels = size ? uint64_t{(*size)[0]} * (*size)[1] : 0;
    const bool fits = texels <= max_texels - std::min(spent, max_texels);
    ImageResult r = fits && !mat.image.empty() ? decode_image(mat.image, &quake2_palette()) : ImageResult{};
    const uint64_t got = r.image ? uint64_t{r.image->width} * r.image->height : 0;
    if (got > 0 && spent + got <= max_texels) {
      spent += got;
      out[mat.image_index] = std::move(*r.image);
    } else if (unreadable.empty()) {
      unreadable = "; " + (mat.image_name.empty() ? "image " + std::to_string(mat.image_index) : mat.image_name) +
                   (!fits || got > 0 ? " is past the atlas's texels" : " is missing or does not decode") +
                   ": its factor alone";
    }
  }
  return out;
}

Sources sources(const ImportedMesh& m, const AtlasOptions& o) {
  Sources src;
  src.usage = usage(m);
  const std::map<int, RgbaImage> textures = decode_textures(m, o.max_texels, src.unreadable);
  uint64_t spent = 0;  // the regions' texels: tiling makes them larger than their textures
  for (std::size_t i = 0; i < src.usage.size(); ++i) {
    const auto tex = textures.find(m.materials[i].image_index);
    if (src.usage[i].tris.empty() || tex == textures.end()) continue;
    const glm::dvec2 size = region_box(tex->second, src.usage[i], o.max_region).second;
    spent += static_cast<uint64_t>(size.x) * static_cast<uint64_t>(size.y);  // before it is filled
    if (spent > o.max_texels) {
      if (src.unreadable.empty())
        src.unreadable = "; " + m.materials[i].image_name + "'s region is past the atlas's texels";
      continue;
    }
    Island is = region(tex->second, src.usage[i], m.materials[i], o.max_region);
    if (!m.colours.empty()) bake_colours(m, src.usage[i], is);
    src.area += src.usage[i].area;
    src.native.emplace(i, std::move(is));
  }
  return src;
}

Plan plan(const ImportedMesh& m, const Sources& src, const AtlasOptions& o, double budget) {
  Plan p;
  p.corner_island.assign(m.indices.size(), 0);
  p.texels_per_unit = src.area > 0.0 ? std::sqrt(budget / src.area) : 0.0;
  p.unreadable = src.unreadable;
  Swatches sw{p, o.swatch, {}};
  for (std::size_t i = 0; i < src.usage.size(); ++i) {
    if (src.usage[i].tris.empty()) continue;
    const auto native = src.native.find(i);
    if (native == src.native.end())
      flat(m, m.materials[i], src.usage[i], sw, p);
    else
      textured(native->second, src.usage[i], src.area > 0.0 ? src.usage[i].area / src.area : 1.0, budget, p);
  }
  return p;
}

uint64_t splits(const ImportedMesh& m, const Plan& plan) {
  std::vector<uint32_t> first(m.texcoords.size(), UINT32_MAX);
  std::set<std::pair<uint32_t, uint32_t>> copies;
  for (std::size_t c = 0; c < m.indices.size(); ++c) {
    const uint32_t v = m.indices[c], island = plan.corner_island[c];
    if (first[v] == UINT32_MAX) first[v] = island;
    if (first[v] != island) copies.insert({v, island});
  }
  return copies.size();
}

void split_for(ImportedMesh& m, Plan& plan) {
  constexpr uint32_t kUnset = UINT32_MAX;
  plan.island_of.assign(m.texcoords.size(), kUnset);
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> copies;  // (vertex, island) -> its copy
  for (std::size_t c = 0; c < m.indices.size(); ++c) {
    const uint32_t v = m.indices[c], island = plan.corner_island[c];
    if (plan.island_of[v] == kUnset) plan.island_of[v] = island;
    if (plan.island_of[v] == island) continue;
    const auto [it, fresh] = copies.try_emplace({v, island}, static_cast<uint32_t>(m.texcoords.size()));
    if (fresh) {
      m.texcoords.push_back(m.texcoords[v]);
      for (FloatFrame& f : m.frames) {
        f.positions.push_back(f.positions[v]);
        if (f.normals.size() + 1 == f.positions.size()) f.normals.push_back(f.normals[v]);
      }
      plan.island_of.push_back(island);
    }
    m.indices[c] = it->second;
  }
  for (uint32_t& i : plan.island_of)
    if (i == kUnset) i = 0;  // a vertex no triangle uses
}

}  // namespace md2::detail::atlas
