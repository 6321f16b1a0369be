// Damaged files against the engine verdicts: header fields at their extremes, offsets past the
// end, truncations, wrong framesizes and counts past every limit, on the sample, a tiny model
// and the corpus models. Each verdict must be what its own table says (the deciding finding
// is the first rule that ends loading), and none may say a file loads where the engine's
// loader, as written here from its code independently of the tables, refuses it or reads
// outside it.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "core/engines/engine_rules.hpp"  // internal: the tables the verdicts must agree with
#include "support/helpers.hpp"

namespace {

using namespace md2test;
using md2::EngineOutcome;
namespace F = md2::field;

struct H {  // the header as the engines' C code reads it
  explicit H(const Bytes& b) : size(static_cast<int64_t>(b.size())) {
    int32_t* f[] = {&ident,   &version,  &skinwidth,  &skinheight, &framesize,  &num_skins,
                    &num_xyz, &num_st,   &num_tris,   &num_glcmds, &num_frames, &ofs_skins,
                    &ofs_st,  &ofs_tris, &ofs_frames, &ofs_glcmds, &ofs_end};
    for (std::size_t i = 0; i < 17; ++i)
      if (4 * i + 4 <= b.size()) *f[i] = get_i32(b, 4 * i);
  }
  int64_t size;
  int32_t ident = 0, version = 0, skinwidth = 0, skinheight = 0, framesize = 0, num_skins = 0, num_xyz = 0, num_st = 0,
          num_tris = 0, num_glcmds = 0, num_frames = 0, ofs_skins = 0, ofs_st = 0, ofs_tris = 0, ofs_frames = 0,
          ofs_glcmds = 0, ofs_end = 0;
  static uint64_t u(int32_t v) { return static_cast<uint32_t>(v); }
  bool ends_past(int32_t ofs, int64_t count, int64_t item) const { return ofs < 0 || ofs + count * item > size; }
};

// q2pro's R_RegisterModel -> MOD_LoadMD2 -> MOD_ValidateMD2 (src/refresh/models.c), uint32 fields.
bool q2pro_refuses(const H& h) {
  if (h.size < 68 || h.ident != md2::kIdent || h.version != 8) return true;
  const bool empty = h.num_tris == 0 || H::u(h.num_st) < 3 || H::u(h.num_xyz) < 3 || h.num_frames == 0;
  if (empty) return false;  // registered, drawn as nothing
  const auto past = [&](int32_t ofs, int32_t n, uint64_t item) {
    return H::u(ofs) + H::u(n) * item > static_cast<uint64_t>(h.size);
  };
  return H::u(h.num_tris) > 6144 || H::u(h.num_st) > 536870911 || H::u(h.num_xyz) > 2048 || H::u(h.num_frames) > 1024 ||
         H::u(h.num_skins) > 32 || H::u(h.framesize) < 40 + 4 * H::u(h.num_xyz) || H::u(h.framesize) > 8232 ||
         past(h.ofs_tris, h.num_tris, 12) || past(h.ofs_st, h.num_st, 4) ||
         past(h.ofs_frames, h.num_frames, H::u(h.framesize)) || past(h.ofs_skins, h.num_skins, 64) ||
         H::u(h.ofs_tris) % 2 || H::u(h.ofs_st) % 2 || H::u(h.ofs_frames) % 4 || H::u(h.framesize) % 4 ||
         h.skinwidth < 1 || H::u(h.skinwidth) > 8192 || h.skinheight < 1 || H::u(h.skinheight) > 8192;
}

// id's Mod_ForName + Mod_LoadAliasModel (ref_gl/gl_model.c): once the header is read and the
// version and the hunk allocation pass, the six count checks.
bool id_counts_refuse(const H& h) {
  return h.skinheight > 480 || h.num_xyz <= 0 || h.num_xyz > 2048 || h.num_st <= 0 || h.num_tris <= 0 ||
         h.num_frames <= 0;
}
// What id's loader can reach: false when it refuses or reads past the header first.
bool id_reaches_sections(const H& h) {
  return h.size >= 68 && h.ident == md2::kIdent && h.version == 8 && h.ofs_end > 64 && h.ofs_end <= 0x200000 &&
         !id_counts_refuse(h);
}
bool id_reads_outside(const H& h) {
  return h.ends_past(h.ofs_st, h.num_st, 4) || h.ends_past(h.ofs_tris, h.num_tris, 12) ||
         (h.num_glcmds > 0 && h.ends_past(h.ofs_glcmds, h.num_glcmds, 4)) || h.num_skins < 0 ||
         (h.num_skins > 0 && h.ends_past(h.ofs_skins, h.num_skins, 64)) ||  // no skins: a memcpy of nothing
         (h.framesize >= 0 &&
          h.ends_past(h.ofs_frames, 1, int64_t{h.num_frames - 1} * h.framesize + 40 + 4 * h.num_xyz));
}

// Yamagi's Mod_LoadMD2 (src/client/refresh/files/models.c): version, then ofs_end against the
// file, then the same six checks.
bool yamagi_refuses(const H& h) {
  if (h.size < 68 || h.ident != md2::kIdent) return h.size >= 4 && h.ident != md2::kIdent;
  if (h.version != 8 || h.ofs_end < 0 || h.ofs_end > h.size) return true;
  return h.ofs_end > 64 && id_counts_refuse(h);
}

// The verdict is what the table's findings make it.
void expect_consistent_with_table(const md2::EngineVerdict& v) {
  ASSERT_FALSE(v.findings.empty() && v.outcome != EngineOutcome::loads) << v.engine;
  EngineOutcome expect = EngineOutcome::loads;
  for (const md2::EngineFinding& f : v.findings) {
    if (ends_loading(f.outcome)) {
      expect = f.outcome;
      EXPECT_EQ(&f, &v.findings.back()) << v.engine << ": a rule applied after loading ended";
      break;
    }
    if (f.outcome == EngineOutcome::loads_changed) expect = EngineOutcome::loads_changed;
  }
  EXPECT_EQ(v.outcome, expect) << v.engine << " " << v.renderer << ": " << v.reason;
  EXPECT_EQ(v.loads, expect != EngineOutcome::refuses && expect != EngineOutcome::undefined) << v.engine;
}

void check(const Bytes& b, const std::string& what) {
  SCOPED_TRACE(what);
  const H h(b);
  const std::vector<md2::EngineVerdict> verdicts = md2::judge_engines(b);
  for (const md2::EngineVerdict& v : verdicts) {
    expect_consistent_with_table(v);
    const auto expect = [&](bool when, EngineOutcome o) {
      if (when) {
        EXPECT_EQ(v.outcome, o) << v.engine << " " << v.renderer << ": " << v.reason;
      }
    };
    if (v.engine == "q2pro") expect(q2pro_refuses(h), EngineOutcome::refuses);
    if (v.engine == "yamagi") expect(yamagi_refuses(h), EngineOutcome::refuses);
    if (v.engine != "quake2") continue;
    expect(h.size >= 4 && h.ident != md2::kIdent, EngineOutcome::refuses);
    expect(h.size >= 8 && h.ident == md2::kIdent && h.version != 8, EngineOutcome::refuses);
    expect(h.size < 68 && h.size >= 8 && h.ident == md2::kIdent && h.version == 8, EngineOutcome::undefined);
    expect(id_reaches_sections(h) && id_reads_outside(h), EngineOutcome::undefined);
    expect(h.size >= 68 && h.ident == md2::kIdent && h.version == 8 && h.ofs_end > 64 && h.ofs_end <= 0x200000 &&
               id_counts_refuse(h),
           EngineOutcome::refuses);
  }
}

std::vector<int32_t> extremes(const Bytes& b) {
  const int32_t n = static_cast<int32_t>(b.size());
  return {std::numeric_limits<int32_t>::min(),
          -65,
          -1,
          0,
          1,
          2,
          3,
          31,
          32,
          33,
          64,
          65,
          67,
          68,
          480,
          481,
          1024,
          1025,
          2048,
          2049,
          6144,
          6145,
          8192,
          8193,
          n - 1,
          n,
          n + 1,
          0x200000,
          0x200001,
          0x7FFFFFE0,
          0x7FFFFFE1,
          std::numeric_limits<int32_t>::max()};
}

void sweep(const Bytes& base, const std::string& name) {
  check(base, name);
  for (uint64_t field = 0; field < 68; field += 4)
    for (int32_t v : extremes(base)) {
      Bytes b = base;
      put_i32(b, static_cast<std::size_t>(field), v);
      check(b, name + " field@" + std::to_string(field) + "=" + std::to_string(v));
    }
  const std::size_t step = std::max<std::size_t>(1, base.size() / 97);
  for (std::size_t n = 0; n < base.size(); n += (n < 80 ? 1 : step))
    check(Bytes(base.begin(), base.begin() + static_cast<std::ptrdiff_t>(n)),
          name + " truncated to " + std::to_string(n));
  for (int32_t d : {-8, -4, -1, 1, 4, 8}) {
    Bytes b = base;
    put_i32(b, F::framesize, get_i32(b, F::framesize) + d);
    check(b, name + " framesize " + std::to_string(d));
  }
}

TEST(EngineSweeps, TheSampleAndATinyModel) {
  sweep(sample_bytes(), "sample");
  sweep(md2::encode(tiny_model()), "tiny");
}

TEST(EngineSweeps, TheCorpusModels) {
  const std::filesystem::path corpus = MD2_CORPUS_DIR;
  if (!std::filesystem::is_directory(corpus))
    GTEST_SKIP() << "no corpus at " << corpus << " (see ../shared/corpus/README)";
  int models = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(corpus)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (!e.is_regular_file() || ext != ".md2" || e.file_size() > (1u << 22)) continue;
    sweep(read_bytes(e.path()), e.path().filename().string());
    ++models;
  }
  EXPECT_GT(models, 0);
}

}  // namespace
