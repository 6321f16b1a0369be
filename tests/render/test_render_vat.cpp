// Renderer::render_vat against Renderer::render: a vertex animation texture played in the vertex
// shader shows the baked frame that the geometry shows, for each way the texels are stored (float
// as in the EXR, offsets, 16- and 8-bit remapped as in the PNG, a layout wrapped onto two rows a
// frame). Compared by silhouette (alpha > 0 on a transparent background) and by colour inside it.
// Skipped with a message only when no GL context can be made.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "md2/md2.hpp"
#include "support/gl.hpp"
#include "support/pixels.hpp"

using md2test::compare;
using md2test::Match;

namespace {

using md2test::renderer;

// Every clip's frames baked in order, two output frames a keyframe interval, as bake-frames
// --format vat lays them out (the flipbook order).
std::vector<md2::FloatFrame> baked_frames(const md2::Model& m) {
  std::vector<md2::FloatFrame> frames;
  for (const md2::Clip& c : md2::make_clips(m, md2::ClipMode::automatic))
    for (const md2::BakeSample& s : md2::bake_clip(c, 2).samples) frames.push_back(md2::bake_frame(m, s));
  return frames;
}

// The static mesh as the .glb holds it: metres and glTF axes, the base frame's normals, the
// skin's uv and each vertex's VAT texel, counter-clockwise triangles.
struct StaticMesh {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uv0, uv1;
  std::vector<uint32_t> indices;
};

StaticMesh static_mesh(const md2::Model& m, const md2::Vat& vat, float scale) {
  const md2::ExpandedMesh e = md2::expand(m);
  StaticMesh s;
  for (std::size_t v = 0; v < e.xyz.size(); ++v) {
    s.positions.push_back(md2::gltf_direction(vat.base.positions[e.xyz[v]]) * scale);
    s.normals.push_back(md2::gltf_direction(vat.base.normals[e.xyz[v]]));
    const md2::St& st = m.st[e.st[v]];
    s.uv0.push_back({static_cast<float>(st.s) / static_cast<float>(m.skinwidth),
                     static_cast<float>(st.t) / static_cast<float>(m.skinheight)});
    s.uv1.push_back(vat.layout.texcoord(e.xyz[v]));
  }
  for (std::size_t t = 0; t + 2 < e.indices.size(); t += 3)  // MD2 faces are clockwise
    s.indices.insert(s.indices.end(), {e.indices[t], e.indices[t + 2], e.indices[t + 1]});
  return s;
}

std::vector<glm::vec3> all_positions(const std::vector<md2::FloatFrame>& frames) {
  std::vector<glm::vec3> points;
  for (const md2::FloatFrame& f : frames) points.insert(points.end(), f.positions.begin(), f.positions.end());
  return points;
}

// The sample's baked frames, their VAT and static mesh, and the points the camera fits.
struct VatScene {
  md2::Sample s = md2::make_sample();
  md2::RgbaImage skin = md2::to_rgba(s.skin);
  std::vector<md2::FloatFrame> frames = baked_frames(s.model);
  md2::VatOptions options;
  md2::Vat vat;
  StaticMesh mesh;
  std::vector<glm::vec3> fit = all_positions(frames);
  explicit VatScene(const md2::VatOptions& o = {})
      : options(o), vat(md2::make_vat(s.model, frames, o)), mesh(static_mesh(s.model, vat, o.scale)) {}
};

// Texels as the shader is given them: floats as the EXR holds them, or as a PNG's read back.
struct Texels {
  std::vector<float> positions, normals;
  bool remapped = false;
};

Texels float_texels(const md2::Vat& vat) { return {vat.positions, vat.normals, false}; }

std::vector<float> as_read(const std::vector<uint16_t>& q, uint32_t levels) {
  std::vector<float> out(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) out[i] = static_cast<float>(q[i]) / static_cast<float>(levels);
  return out;
}

Texels png_texels(const md2::Vat& vat, uint32_t levels) {
  return {as_read(md2::vat_quantize(vat.positions, vat.min, vat.max, levels), levels),
          as_read(md2::vat_quantize(vat.normals, glm::vec3(0.0f), glm::vec3(1.0f), levels), levels), true};
}

struct Pose {
  uint32_t a = 0, b = 0;
  float t = 0.0f;
};

md2::Renderer::VatMesh vat_mesh(const VatScene& sc, const Texels& tx, Pose p) {
  md2::Renderer::VatMesh m;
  m.positions = sc.mesh.positions;
  m.normals = sc.mesh.normals;
  m.uv0 = sc.mesh.uv0;
  m.uv1 = sc.mesh.uv1;
  m.indices = sc.mesh.indices;
  m.skin = &sc.skin;
  m.width = sc.vat.layout.width;
  m.height = sc.vat.layout.height;
  m.rows_per_frame = sc.vat.layout.rows_per_frame;
  m.position_texels = tx.positions;
  m.normal_texels = tx.normals;
  m.remapped = tx.remapped;
  m.min = sc.vat.min;
  m.max = sc.vat.max;
  m.offsets = sc.vat.mode == md2::VatMode::offset;
  m.scale = sc.options.scale;
  m.frame_a = p.a, m.frame_b = p.b, m.t = p.t;
  return m;
}

// The same pose as geometry: a baked frame, or two lerped as bake_frame lerps keyframes.
md2::FloatFrame geometry(const VatScene& sc, Pose p) {
  return md2test::lerp_frames(sc.frames[p.a], sc.frames[p.b], p.t);
}

md2::RenderOptions render_options() {
  md2::RenderOptions o;
  o.width = o.height = 160;
  o.background = {0, 0, 0, 0};  // the silhouette is alpha > 0
  return o;
}

md2::RgbaImage draw_vat(const VatScene& sc, const Texels& tx, Pose p) {
  return renderer()->render_vat(vat_mesh(sc, tx, p), sc.fit, render_options());
}

md2::RgbaImage draw_geometry(const VatScene& sc, Pose p) {
  const md2::FloatFrame f = geometry(sc, p);
  const md2::Renderer::Mesh mesh{&sc.s.model, &f, &sc.skin};
  return renderer()->render(std::span(&mesh, 1), std::span<const glm::vec3>(sc.fit), render_options());
}

// The first, a middle and the last baked frame, and halfway between a middle one and the next.
std::vector<Pose> poses(const VatScene& sc) {
  const auto n = static_cast<uint32_t>(sc.frames.size()), mid = n / 2;
  return {{0, 0, 0.0f}, {mid, mid, 0.0f}, {n - 1, n - 1, 0.0f}, {mid, mid + 1, 0.5f}};
}

void expect_matches(const VatScene& sc, const Texels& tx, double min_iou, double max_diff) {
  const std::size_t pixels = std::size_t{render_options().width} * render_options().height;
  for (const Pose& p : poses(sc)) {
    const Match m = compare(draw_vat(sc, tx, p), draw_geometry(sc, p));
    std::printf("    frames %u..%u t=%.1f: IoU %.4f, mean |diff| %.3f of 255\n", p.a, p.b, static_cast<double>(p.t),
                m.iou, m.mean_diff);
    EXPECT_GT(m.covered, pixels / 10) << "the figure fills a good part of the view";
    EXPECT_GE(m.iou, min_iou) << "frames " << p.a << ".." << p.b << " t " << p.t;
    EXPECT_LT(m.mean_diff, max_diff) << "frames " << p.a << ".." << p.b << " t " << p.t;
  }
}

}  // namespace

TEST(RenderVat, FloatTexelsShowTheBakedFrames) {
  NEED_GL();
  const VatScene sc;
  ASSERT_EQ(sc.vat.layout.rows_per_frame, 1u);
  expect_matches(sc, float_texels(sc.vat), 0.995, 1.0);
}

TEST(RenderVat, OffsetTexelsShowTheBakedFrames) {
  NEED_GL();
  const VatScene sc({.mode = md2::VatMode::offset});
  expect_matches(sc, float_texels(sc.vat), 0.995, 1.0);
}

TEST(RenderVat, RemappedSixteenBitTexelsShowTheBakedFrames) {
  NEED_GL();
  const VatScene sc;
  expect_matches(sc, png_texels(sc.vat, 65535), 0.995, 1.0);
}

TEST(RenderVat, RemappedEightBitTexelsShowTheBakedFramesWithinTheirPrecision) {
  NEED_GL();
  const VatScene sc;
  expect_matches(sc, png_texels(sc.vat, 255), 0.985, 3.0);
}

TEST(RenderVat, AWrappedLayoutShowsTheBakedFrames) {
  NEED_GL();
  const VatScene sc({.scale = 0.0254f, .max_width = 37});  // and a scale that is not a power of two
  ASSERT_EQ(sc.vat.layout.width, 37u);
  ASSERT_EQ(sc.vat.layout.rows_per_frame, 2u);
  expect_matches(sc, float_texels(sc.vat), 0.995, 1.0);
}

// The comparison discriminates: frame 0 from the VAT is not the last baked frame's geometry.
TEST(RenderVat, AnotherFramesGeometryDoesNotMatch) {
  NEED_GL();
  const VatScene sc;
  const auto last = static_cast<uint32_t>(sc.frames.size() - 1);
  const Match m = compare(draw_vat(sc, float_texels(sc.vat), {}), draw_geometry(sc, {last, last, 0.0f}));
  std::printf("    frame 0 against frame %u: IoU %.4f\n", last, m.iou);
  EXPECT_LT(m.iou, 0.9);
}

// A VAT draw leaves no GL state behind (texture units, program) that changes a later render().
TEST(RenderVat, LeavesRenderAsItWas) {
  NEED_GL();
  const VatScene sc;
  const md2::RgbaImage before = draw_geometry(sc, {});
  (void)draw_vat(sc, float_texels(sc.vat), {});
  EXPECT_EQ(draw_geometry(sc, {}), before);
}
