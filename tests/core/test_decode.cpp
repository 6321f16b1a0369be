// Decoding against the format as written down, not against our own encoder: the first test
// builds its bytes field by field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include <glm/geometric.hpp>

#include "support/helpers.hpp"

using namespace md2test;

namespace {

// Appends little-endian values, independently of the library's writer.
struct Raw {
  Bytes b;
  template <typename T>
  void put(T v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    b.insert(b.end(), p, p + sizeof v);
  }
  void name(const char* s, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i) b.push_back(std::byte(i < std::strlen(s) ? s[i] : 0));
  }
};

// Two frames of four vertices, two triangles, one skin, signed st, one strip glcmd.
Bytes hand_made() {
  Raw r;
  const int32_t num_xyz = 4, num_st = 4, num_tris = 2, num_frames = 2, num_skins = 1;
  const int32_t framesize = 40 + 4 * num_xyz;
  const int32_t num_glcmds = 1 + 3 * 4 + 1;
  const int32_t ofs_skins = 68, ofs_st = ofs_skins + 64, ofs_tris = ofs_st + 4 * num_st,
                ofs_frames = ofs_tris + 12 * num_tris, ofs_glcmds = ofs_frames + framesize * num_frames,
                ofs_end = ofs_glcmds + 4 * num_glcmds;
  for (int32_t v : {0x32504449, 8, 64, 32, framesize, num_skins, num_xyz, num_st, num_tris, num_glcmds, num_frames,
                    ofs_skins, ofs_st, ofs_tris, ofs_frames, ofs_glcmds, ofs_end})
    r.put(v);
  r.name("models/hand/skin.pcx", 64);
  for (int16_t v :
       {int16_t(-3), int16_t(0), int16_t(64), int16_t(0), int16_t(64), int16_t(32), int16_t(0), int16_t(32)})
    r.put(v);
  for (int v : {0, 2, 1, 0, 2, 1, 0, 3, 2, 0, 3, 2}) r.put(static_cast<uint16_t>(v));
  for (int f = 0; f < num_frames; ++f) {
    for (float v : {0.5f, 0.25f, 2.0f}) r.put(v);
    for (float v : {-10.0f, 5.5f, float(f) - 24.0f}) r.put(v);
    r.name(f == 0 ? "wave01" : "wave02", 16);
    const uint8_t verts[4][4] = {{0, 0, 0, 5}, {255, 0, 10, 84}, {255, 255, 20, 161}, {0, 255, uint8_t(30 + f), 0}};
    for (const auto& v : verts)
      for (uint8_t x : v) r.put(x);
  }
  r.put(int32_t(4));
  for (int k : {1, 0, 2, 3}) {
    r.put(float(k) / 4);
    r.put(float(k) / 8);
    r.put(int32_t(k));
  }
  r.put(int32_t(0));
  return r.b;
}

}  // namespace

TEST(Decode, HandMadeFileMatchesTheFormula) {
  const Bytes b = hand_made();
  const md2::DecodeResult r = md2::decode(b);
  ASSERT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
  const md2::Model& m = *r.model;
  EXPECT_EQ(r.header.ident, md2::kIdent);
  EXPECT_EQ(r.header.ofs_end, static_cast<int32_t>(b.size()));
  EXPECT_EQ(m.skinwidth, 64);
  EXPECT_EQ(m.skinheight, 32);
  ASSERT_EQ(m.skins.size(), 1u);
  EXPECT_EQ(m.skins[0], "models/hand/skin.pcx");
  ASSERT_EQ(m.st.size(), 4u);
  EXPECT_EQ(m.st[0].s, -3);  // st is signed
  EXPECT_EQ(m.st[2].t, 32);
  ASSERT_EQ(m.tris.size(), 2u);
  EXPECT_EQ(m.tris[1].xyz, (std::array<uint16_t, 3>{0, 3, 2}));
  ASSERT_EQ(m.frames.size(), 2u);
  EXPECT_EQ(m.frames[1].name, "wave02");
  // Position = byte * scale + translate, every vertex of every frame.
  const uint8_t bytes[4][3] = {{0, 0, 0}, {255, 0, 10}, {255, 255, 20}, {0, 255, 30}};
  for (int f = 0; f < 2; ++f) {
    for (uint32_t v = 0; v < 4; ++v) {
      const glm::vec3 p = md2::position(m.frames[f], v);
      const float z_byte = v == 3 ? float(30 + f) : float(bytes[v][2]);
      EXPECT_FLOAT_EQ(p.x, bytes[v][0] * 0.5f - 10.0f);
      EXPECT_FLOAT_EQ(p.y, bytes[v][1] * 0.25f + 5.5f);
      EXPECT_FLOAT_EQ(p.z, z_byte * 2.0f + float(f) - 24.0f);
    }
  }
  EXPECT_EQ(m.frames[0].verts[2].normal, 161);
  // glcmds: a strip of four vertices.
  ASSERT_EQ(m.glcmds.size(), 1u);
  EXPECT_FALSE(m.glcmds[0].fan);
  ASSERT_EQ(m.glcmds[0].verts.size(), 4u);
  EXPECT_EQ(m.glcmds[0].verts[0].xyz, 1u);
  EXPECT_FLOAT_EQ(m.glcmds[0].verts[3].s, 0.75f);
  // st -3 lies outside the skin: a note, not a failure.
  const md2::Diagnostic* d = find(r, md2::Code::MD2_ST_OUTSIDE_SKIN);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->offset, 68u + 64u);
}

TEST(Decode, NormalTable) {
  const auto table = md2::normal_table();
  ASSERT_EQ(table.size(), 162u);
  for (const glm::vec3& n : table) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  EXPECT_FLOAT_EQ(md2::normal(5).z, 1.0f);  // table entry 5 is straight up
  EXPECT_EQ(md2::normal(162), glm::vec3(0.0f));
  EXPECT_EQ(md2::normal(255), glm::vec3(0.0f));
  for (uint8_t i = 0; i < 162; ++i) EXPECT_EQ(md2::nearest_normal(md2::normal(i)), i);
}

TEST(Decode, SampleDecodesWithExpectedCounts) {
  const md2::DecodeResult r = md2::decode(sample_bytes());
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.diagnostics.empty()) << md2::message(r.diagnostics.front());
  EXPECT_EQ(r.model->num_xyz, 48u);
  EXPECT_EQ(r.model->tris.size(), 72u);
  EXPECT_EQ(r.model->frames.size(), 19u);
  EXPECT_FALSE(r.model->glcmds.empty());
  for (const md2::EngineVerdict& e : r.engines)
    EXPECT_EQ(e.outcome, md2::EngineOutcome::loads) << e.engine << ": " << e.reason;
}

TEST(Decode, SampleIsAQuake2PlayerSizedFigure) {
  const md2::Model m = md2::make_sample().model;
  const md2::Bounds b = md2::frame_bounds(m.frames[0]);
  EXPECT_NEAR(b.min.z, -24.0f, 0.2f);
  EXPECT_NEAR(b.max.z, 32.0f, 0.2f);
}

TEST(Decode, TruncationSweepFailsCleanlyAtEveryPrefix) {
  const Bytes full = sample_bytes();
  for (std::size_t n = 0; n < full.size(); ++n) {
    const Bytes prefix(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    const md2::DecodeResult r = md2::decode(prefix);
    ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes decoded";
    ASSERT_GT(r.count(md2::Severity::error), 0u) << n;
    for (const md2::Diagnostic& d : r.diagnostics) ASSERT_LE(d.offset, full.size()) << n;
  }
}

TEST(Decode, HeaderClaimingHugeCountsFailsWithoutAllocating) {
  Bytes b = sample_bytes();
  put_i32(b, md2::field::num_frames, 0x7FFFFFFF);
  put_i32(b, md2::field::num_xyz, 0x7FFFFFFF);
  const md2::DecodeResult r = md2::decode(b);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(find(r, md2::Code::MD2_COUNT_OVER_LIMIT), nullptr);
}

TEST(Decode, StrictMakesWarningsErrors) {
  Bytes b = sample_bytes();
  b.push_back(std::byte{0});  // a trailing byte: a warning
  EXPECT_TRUE(md2::decode(b).ok());
  const md2::DecodeResult strict = md2::decode(b, {.strict = true});
  EXPECT_FALSE(strict.ok());
  ASSERT_GE(strict.diagnostics.size(), 1u);
  EXPECT_EQ(strict.diagnostics[0].severity, md2::Severity::error);
  // The rest say that the engines load it all the same (trailing bytes are never read).
  for (std::size_t i = 1; i < strict.diagnostics.size(); ++i)
    EXPECT_EQ(strict.diagnostics[i].code, md2::Code::MD2_ENGINE_LOADS) << md2::message(strict.diagnostics[i]);
  EXPECT_EQ(strict.count(md2::Severity::error), 1u);
}

const md2::EngineVerdict& verdict(const md2::DecodeResult& r, std::string_view engine, std::string_view renderer = {}) {
  for (const md2::EngineVerdict& e : r.engines)
    if (e.engine == engine && (e.renderer.empty() || e.renderer == renderer)) return e;
  static const md2::EngineVerdict none{};
  ADD_FAILURE() << "no verdict for " << engine << " " << renderer;
  return none;
}

TEST(Decode, EngineVerdictsFollowTheirLoaders) {
  md2::Model m = tiny_model();
  m.skinheight = 512;  // over MAX_LBM_HEIGHT (480) in id's and Yamagi's loaders; q2pro takes 8192
  const md2::DecodeResult r = md2::decode(md2::encode(m));
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.engines.size(), 3u);
  EXPECT_EQ(verdict(r, "quake2").outcome, md2::EngineOutcome::refuses);
  EXPECT_EQ(verdict(r, "quake2").reason, "has a skin taller than 480");
  EXPECT_EQ(verdict(r, "quake2").source, "ref_gl/gl_model.c, ref_soft/r_model.c Mod_LoadAliasModel");
  EXPECT_FALSE(verdict(r, "yamagi").loads);
  EXPECT_EQ(verdict(r, "q2pro").outcome, md2::EngineOutcome::loads);

  md2::Model big = tiny_model();
  big.num_xyz = 2100;  // fine for our decoder, over every engine's 2048
  for (md2::Frame& f : big.frames) f.verts.resize(2100);
  const md2::DecodeResult rb = md2::decode(md2::encode(big));
  ASSERT_TRUE(rb.ok());
  for (const md2::EngineVerdict& e : rb.engines) EXPECT_EQ(e.outcome, md2::EngineOutcome::refuses) << e.engine;

  // q2pro drops a bad triangle and still draws; id's and Yamagi's GL renderers never read
  // triangles (they draw the glcmds), their software renderers read past the vertices.
  md2::Model bad = tiny_model();
  bad.tris.push_back({{0, 1, 9}, {0, 1, 2}});
  const md2::DecodeResult rd = md2::decode(md2::encode(bad));
  ASSERT_TRUE(rd.ok());
  EXPECT_EQ(rd.dropped_triangles, 1u);
  EXPECT_EQ(verdict(rd, "quake2", "gl").outcome, md2::EngineOutcome::loads);
  EXPECT_EQ(verdict(rd, "quake2", "soft").outcome, md2::EngineOutcome::undefined);
  EXPECT_EQ(verdict(rd, "q2pro").outcome, md2::EngineOutcome::loads_changed);
  EXPECT_TRUE(verdict(rd, "q2pro").draws());
  EXPECT_EQ(verdict(rd, "q2pro").reason, "drops 1 triangles with an index past num_xyz or num_st");
}

// What md2tool refuses but an engine loads is said in a note per engine, at the first error.
TEST(Decode, ARefusedFileSaysWhichEnginesLoadItAllTheSame) {
  Bytes b = sample_bytes();
  put_i32(b, md2::field::ofs_end, static_cast<int32_t>(b.size()) + 100);  // q2pro never reads ofs_end
  const md2::DecodeResult r = md2::decode(b);
  ASSERT_FALSE(r.ok());
  std::vector<std::string> notes;
  for (const md2::Diagnostic& d : r.diagnostics)
    if (d.code == md2::Code::MD2_ENGINE_LOADS) {
      EXPECT_EQ(d.offset, md2::field::ofs_end);
      notes.push_back(md2::message(d));
    }
  // id's loader sizes its hunk block by ofs_end and never compares it with the file.
  EXPECT_EQ(notes, (std::vector<std::string>{
                       "md2tool refuses this file, but quake2 loads it: its loader checks nothing md2tool refuses here "
                       "(ref_gl/gl_model.c, ref_soft/r_model.c Mod_LoadAliasModel)",
                       "md2tool refuses this file, but q2pro loads it: glcmds and ofs_end are bad but never read "
                       "(src/refresh/models.c MOD_LoadMD2)"}));
  EXPECT_EQ(verdict(r, "yamagi").outcome, md2::EngineOutcome::refuses);
}

// Found by fuzz_md2: a finite but huge scale made positions overflow to infinity, and a later
// stage (quantize_frame) converted NaN to a byte.
TEST(Decode, HugeFiniteScaleIsRefusedBeforeItOverflows) {
  Bytes b = sample_bytes();
  const md2::DecodeResult ok = md2::decode(b);
  const std::size_t frame1 = static_cast<std::size_t>(ok.header.ofs_frames + ok.header.framesize);
  put_f32(b, frame1 + 4, 1e36f);
  const md2::DecodeResult r = md2::decode(b);
  EXPECT_FALSE(r.ok());
  const md2::Diagnostic* d = find(r, md2::Code::MD2_FRAME_NOT_FINITE);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->offset, frame1);
}

TEST(Encode, QuantiseTakesNonFiniteInputWithoutUndefinedBehaviour) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<glm::vec3> pos = {{nan, 0, 0}, {inf, 1, 2}, {-inf, 3, 4}};
  const md2::Frame f = md2::quantize_frame("x", pos, {});
  ASSERT_EQ(f.verts.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(f.scale[k]) && std::isfinite(f.translate[k])) << k;
}

// What quantize_frame writes decodes again, even for positions at or past the decoder's bound.
TEST(Encode, QuantisedFramesAtTheBoundDecodeAgain) {
  const float big = 1e30f, huge = 3e38f;
  md2::Model m = tiny_model();
  const std::vector<glm::vec3> sets[] = {
      {{big, -big, 0}, {-big, big, 1}, {0, 0, big}},
      {{huge, -huge, 0}, {-huge, huge, 1}, {0, 0, -huge}},
      {{std::nextafter(big, 0.0f), 0, 0}, {-std::nextafter(big, 0.0f), 1, 1}, {0, 2, 2}},
  };
  for (const auto& pos : sets) {
    for (md2::Frame& f : m.frames) f = md2::quantize_frame(f.name, pos, {});
    const md2::DecodeResult r = md2::decode(md2::encode(m));
    EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
  }
}

// Found by fuzz_md2 in CI: the bound was on 255*|scale| + |translate|, which re-quantising does
// not preserve (a negative scale with a positive translate keeps every position inside 1e30, but
// its re-quantised frame's translate is the minimum and its reach the whole extent). The bound
// is now on the positions themselves, which interpolation and quantize_frame keep.
TEST(Decode, ReQuantisedEdgeFrameDecodesAgain) {
  md2::Model m = tiny_model();
  for (md2::Frame& f : m.frames) {
    f.scale = {-8e29f / 255.0f, 0.25f, -4e29f / 255.0f};
    f.translate = {1e29f, 3.0f, 4e29f};
  }
  const md2::DecodeResult r = md2::decode(md2::encode(m));
  ASSERT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
  md2::Model again = *r.model;
  for (md2::Frame& f : again.frames) {
    const md2::FloatFrame ff = md2::decode_frame(f);
    f = md2::quantize_frame(f.name, ff.positions, ff.normals);
  }
  const md2::DecodeResult r2 = md2::decode(md2::encode(again));
  EXPECT_TRUE(r2.ok()) << (r2.diagnostics.empty() ? "" : md2::message(r2.diagnostics[0]));

  // Positions past 1e30 are still refused.
  md2::Model far = tiny_model();
  far.frames[1].translate[0] = 2e30f;
  far.frames[1].scale[0] = -1e28f;
  EXPECT_NE(find(md2::decode(md2::encode(far)), md2::Code::MD2_FRAME_NOT_FINITE), nullptr);
}
