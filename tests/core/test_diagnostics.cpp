// One case per diagnostic code: a valid model with one defect, asserting the code, the byte
// offset and whether the file is still accepted. A test fails if a code has no case.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "support/helpers.hpp"

using namespace md2test;
using md2::Code;

namespace {

struct Layout {
  std::size_t size;
  md2::Header h;
};

Layout layout(const Bytes& b) {
  const md2::DecodeResult r = md2::decode(b);
  EXPECT_TRUE(r.ok());
  return {b.size(), r.header};
}

struct Case {
  Code code;
  // Returns the defective bytes and the offset the diagnostic must name.
  std::function<std::pair<Bytes, uint64_t>()> make;
};

std::vector<Case> cases() {
  using P = std::pair<Bytes, uint64_t>;
  const Bytes base = sample_bytes();
  const Layout L = layout(base);
  const auto fs = static_cast<std::size_t>(L.h.framesize);
  const auto frame_at = [=](std::size_t f) { return static_cast<std::size_t>(L.h.ofs_frames) + f * fs; };
  const auto patched = [base](std::function<void(Bytes&)> f) {
    Bytes b = base;
    f(b);
    return b;
  };
  return {
      {Code::MD2_TRUNCATED_HEADER,
       [=] {
         return P{Bytes(base.begin(), base.begin() + 40), 40};
       }},
      {Code::MD2_BAD_IDENT,
       [=] {
         return P{patched([](Bytes& b) { b[3] = std::byte{'3'}; }), 0};
       }},
      {Code::MD2_BAD_VERSION,
       [=] {
         return P{patched([](Bytes& b) { put_i32(b, 4, 7); }), 4};
       }},
      {Code::MD2_NEGATIVE_COUNT,
       [=] {
         return P{patched([](Bytes& b) { put_i32(b, md2::field::num_skins, -1); }), 20};
       }},
      {Code::MD2_COUNT_OVER_LIMIT,
       [=] {
         return P{patched([](Bytes& b) { put_i32(b, md2::field::num_frames, 1 << 20); }), 40};
       }},
      {Code::MD2_EMPTY_SECTION,
       [=] {
         return P{patched([](Bytes& b) { put_i32(b, md2::field::num_frames, 0); }), 40};
       }},
      {Code::MD2_BAD_SKIN_SIZE,
       [=] {
         return P{patched([](Bytes& b) { put_i32(b, md2::field::skinheight, 0); }), 12};
       }},
      {Code::MD2_BAD_FRAMESIZE,
       [=] {
         return P{patched([](Bytes& b) { put_i32(b, md2::field::framesize, 40); }), 16};
       }},
      {Code::MD2_SECTION_INSIDE_HEADER,
       [=] {
         return P{patched([](Bytes& b) { put_i32(b, md2::field::ofs_st, 10); }), 48};
       }},
      {Code::MD2_SECTION_OUT_OF_BOUNDS,
       [=] {
         return P{patched([&](Bytes& b) { put_i32(b, md2::field::ofs_frames, int32_t(L.size - 10)); }), 56};
       }},
      {Code::MD2_OFS_END_OUT_OF_BOUNDS,
       [=] {
         return P{patched([&](Bytes& b) { put_i32(b, md2::field::ofs_end, int32_t(L.size + 1)); }), 64};
       }},
      {Code::MD2_NO_USABLE_TRIANGLES,
       [=] {
         md2::Model m = tiny_model();
         m.tris[0].xyz[0] = 7;
         const Bytes b = md2::encode(m);
         return P{b, static_cast<uint64_t>(get_i32(b, md2::field::ofs_tris))};
       }},
      {Code::MD2_FRAME_NOT_FINITE,
       [=] {
         return P{patched([&](Bytes& b) { put_f32(b, frame_at(2) + 4, std::numeric_limits<float>::quiet_NaN()); }),
                  frame_at(2)};
       }},
      {Code::MD2_TRIANGLE_INDEX_OUT_OF_RANGE,
       [=] {
         const std::size_t at = static_cast<std::size_t>(L.h.ofs_tris) + 12 * 3;
         return P{patched([&](Bytes& b) { put_u16(b, at, 0xFFFF); }), at};
       }},
      {Code::MD2_NORMAL_INDEX_OUT_OF_RANGE,
       [=] {
         const std::size_t at = frame_at(1) + 40 + 4 * 2 + 3;
         return P{patched([&](Bytes& b) { put_u8(b, at, 200); }), at};
       }},
      {Code::MD2_SKIN_NAME_UNTERMINATED,
       [=] {
         return P{patched([&](Bytes& b) {
                    for (int i = 0; i < 64; ++i) put_u8(b, std::size_t(L.h.ofs_skins) + i, 'a');
                  }),
                  uint64_t(L.h.ofs_skins)};
       }},
      {Code::MD2_SKIN_NAME_NOT_PRINTABLE,
       [=] {
         return P{patched([&](Bytes& b) { put_u8(b, std::size_t(L.h.ofs_skins) + 3, 0x01); }),
                  uint64_t(L.h.ofs_skins) + 3};
       }},
      {Code::MD2_SKIN_NAME_EMPTY,
       [=] {
         return P{patched([&](Bytes& b) { put_u8(b, std::size_t(L.h.ofs_skins), 0); }), uint64_t(L.h.ofs_skins)};
       }},
      {Code::MD2_FRAME_NAME_NOT_PRINTABLE,
       [=] {
         const std::size_t at = frame_at(2) + 24 + 1;
         return P{patched([&](Bytes& b) { put_u8(b, at, 0x7F); }), at};
       }},
      {Code::MD2_GLCMD_OVERRUN,
       [=] {
         return P{patched([&](Bytes& b) { put_i32(b, std::size_t(L.h.ofs_glcmds), 1000); }), uint64_t(L.h.ofs_glcmds)};
       }},
      {Code::MD2_GLCMD_INDEX_OUT_OF_RANGE,
       [=] {
         const std::size_t at = std::size_t(L.h.ofs_glcmds) + 4 + 8;
         return P{patched([&](Bytes& b) { put_i32(b, at, 999); }), at};
       }},
      {Code::MD2_GLCMD_UNTERMINATED,
       [=] {
         // Leave the terminating 0 out of num_glcmds: the stream then ends without one.
         const int32_t n = L.h.num_glcmds - 1;
         return P{patched([&](Bytes& b) { put_i32(b, md2::field::num_glcmds, n); }),
                  uint64_t(L.h.ofs_glcmds) + 4 * uint64_t(n - 1)};
       }},
      {Code::MD2_FRAMESIZE_PADDED,
       [=] {
         // Re-lay the frames with 4 bytes of padding each.
         Bytes b(base.begin(), base.begin() + L.h.ofs_frames);
         for (int f = 0; f < L.h.num_frames; ++f) {
           b.insert(b.end(), base.begin() + std::ptrdiff_t(frame_at(f)),
                    base.begin() + std::ptrdiff_t(frame_at(f) + fs));
           b.insert(b.end(), 4, std::byte{0xEE});
         }
         const auto new_glcmds = static_cast<int32_t>(b.size());
         b.insert(b.end(), base.begin() + L.h.ofs_glcmds, base.end());
         put_i32(b, md2::field::framesize, L.h.framesize + 4);
         put_i32(b, md2::field::ofs_glcmds, new_glcmds);
         put_i32(b, md2::field::ofs_end, static_cast<int32_t>(b.size()));
         return P{b, 16};
       }},
      {Code::MD2_TRAILING_BYTES,
       [=] {
         return P{patched([](Bytes& b) { b.insert(b.end(), 3, std::byte{0}); }), uint64_t(L.size)};
       }},
      {Code::MD2_NO_GLCMDS,
       [=] {
         md2::Model m = md2::make_sample().model;
         m.glcmds.clear();
         return P{md2::encode(m), 36};
       }},
      {Code::MD2_DEGENERATE_TRIANGLE,
       [=] {
         const std::size_t at = std::size_t(L.h.ofs_tris) + 12 * 5;
         return P{patched([&](Bytes& b) { put_u16(b, at + 2, static_cast<uint16_t>(get_i32(b, at) & 0xFFFF)); }), at};
       }},
      {Code::MD2_EMPTY_FRAME_NAME,
       [=] {
         const std::size_t at = frame_at(3) + 24;
         return P{patched([&](Bytes& b) { put_u8(b, at, 0); }), at};
       }},
      {Code::MD2_DUPLICATE_FRAME_NAME,
       [=] {
         const std::size_t at = frame_at(1) + 24;
         return P{patched([&](Bytes& b) {
                    std::copy_n(b.begin() + std::ptrdiff_t(frame_at(0) + 24), 16, b.begin() + std::ptrdiff_t(at));
                  }),
                  at};
       }},
      {Code::MD2_ENGINE_LOADS,  // refused here, loaded by q2pro: the note points at md2tool's error
       [=] {
         return P{patched([&](Bytes& b) { put_i32(b, md2::field::ofs_end, int32_t(L.size + 1)); }), 64};
       }},
      {Code::MD2_ST_OUTSIDE_SKIN,
       [=] {
         const std::size_t at = std::size_t(L.h.ofs_st) + 4 * 2;
         return P{patched([&](Bytes& b) { put_i16(b, at, -5); }), at};
       }},
  };
}

}  // namespace

TEST(Diagnostics, EveryCodeHasACase) {
  std::set<Code> covered;
  for (const Case& c : cases()) covered.insert(c.code);
  // The MD2 codes are decode's; SKIN_, IMAGE_ and CLIPS_ codes are tested with convert.
  for (const md2::CodeInfo& info : md2::diagnostic_table())
    if (info.name.starts_with("MD2_")) {
      EXPECT_TRUE(covered.count(info.code)) << info.name << " has no test case";
    }
}

TEST(Diagnostics, EachDefectGivesItsCodeAndOffset) {
  for (const Case& c : cases()) {
    const md2::CodeInfo& info = md2::code_info(c.code);
    SCOPED_TRACE(std::string(info.name));
    const auto [bytes, offset] = c.make();
    const md2::DecodeResult r = md2::decode(bytes);
    const md2::Diagnostic* d = find(r, c.code);
    ASSERT_NE(d, nullptr) << "not reported; got "
                          << (r.diagnostics.empty() ? "nothing"
                                                    : std::string(md2::code_info(r.diagnostics[0].code).name));
    EXPECT_EQ(d->offset, offset);
    EXPECT_EQ(d->severity, info.severity);
    // A note about engines that load a file md2tool refuses comes with that refusal.
    EXPECT_EQ(r.ok(), info.severity != md2::Severity::error && c.code != Code::MD2_ENGINE_LOADS);
    // The message fills every placeholder.
    EXPECT_EQ(md2::message(*d).find('?'), std::string::npos) << md2::message(*d);
    EXPECT_EQ(md2::message(*d).find('{'), std::string::npos) << md2::message(*d);
  }
}

TEST(Diagnostics, RepairsAreTheDocumentedOnes) {
  const Bytes base = sample_bytes();
  const md2::Model original = *md2::decode(base).model;
  for (const Case& c : cases()) {
    const auto [bytes, offset] = c.make();
    const md2::DecodeResult r = md2::decode(bytes);
    if (c.code == Code::MD2_TRIANGLE_INDEX_OUT_OF_RANGE) {
      ASSERT_TRUE(r.ok());
      EXPECT_EQ(r.dropped_triangles, 1u);
      EXPECT_EQ(r.model->tris.size(), original.tris.size() - 1);
    }
    if (c.code == Code::MD2_NORMAL_INDEX_OUT_OF_RANGE) {
      ASSERT_TRUE(r.ok());
      EXPECT_EQ(r.model->frames[1].verts[2].normal, 200);
      EXPECT_EQ(md2::normal(r.model->frames[1].verts[2].normal), glm::vec3(0.0f));
    }
    if (c.code == Code::MD2_FRAMESIZE_PADDED || c.code == Code::MD2_TRAILING_BYTES) {
      ASSERT_TRUE(r.ok());
      EXPECT_EQ(*r.model, original) << "padding and trailing bytes must not change the model";
    }
    if (c.code == Code::MD2_GLCMD_OVERRUN || c.code == Code::MD2_GLCMD_INDEX_OUT_OF_RANGE ||
        c.code == Code::MD2_GLCMD_UNTERMINATED) {
      ASSERT_TRUE(r.ok());
      EXPECT_TRUE(r.model->glcmds.empty());
      EXPECT_EQ(r.model->tris, original.tris);
    }
    if (c.code == Code::MD2_SKIN_NAME_UNTERMINATED || c.code == Code::MD2_SKIN_NAME_NOT_PRINTABLE) {
      ASSERT_TRUE(r.ok());
      ASSERT_EQ(r.model->skins.size(), 1u);
      EXPECT_EQ(r.model->skins[0], "");  // ignored, never used as a path
    }
  }
}

TEST(Diagnostics, StrictRefusesEveryWarningCase) {
  for (const Case& c : cases()) {
    if (md2::code_info(c.code).severity != md2::Severity::warning) continue;
    const auto [bytes, offset] = c.make();
    EXPECT_FALSE(md2::decode(bytes, {.strict = true}).ok()) << md2::code_info(c.code).name;
  }
}

TEST(Diagnostics, CodeNamesAreUniqueAndStable) {
  std::set<std::string_view> names;
  for (const md2::CodeInfo& info : md2::diagnostic_table()) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    const bool known_prefix = info.name.starts_with("MD2_") || info.name.starts_with("SKIN_") ||
                              info.name.starts_with("IMAGE_") || info.name.starts_with("CLIPS_") ||
                              info.name.starts_with("PAK_") || info.name.starts_with("PALETTE_") ||
                              info.name.starts_with("PLAYER_") || info.name.starts_with("IMPORT_");
    EXPECT_TRUE(known_prefix) << info.name;
  }
  EXPECT_EQ(md2::code_info(Code::MD2_SECTION_OUT_OF_BOUNDS).name, "MD2_SECTION_OUT_OF_BOUNDS");
}

TEST(Diagnostics, DocsPageIsUpToDate) {
  const std::string on_disk = read_text(std::filesystem::path(MD2_SOURCE_DIR) / "docs" / "diagnostics.md");
  EXPECT_EQ(on_disk, md2::diagnostics_markdown()) << "docs/diagnostics.md is stale: run `make docs`";
}

TEST(Diagnostics, EngineRuleTablesInTheFormatPageAreUpToDate) {
  const std::string page = read_text(std::filesystem::path(MD2_SOURCE_DIR) / "docs" / "md2-format.md");
  const std::string begin = "<!-- engine-rules:begin -->\n", end = "<!-- engine-rules:end -->";
  const std::size_t a = page.find(begin), b = page.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(page.substr(a + begin.size(), b - a - begin.size()), md2::engine_rules_markdown())
      << "docs/md2-format.md's engine rules are stale: run `make docs`";
  for (const md2::EngineTableInfo& t : md2::engine_tables())
    for (const md2::EngineRuleInfo& r : t.rules) EXPECT_FALSE(r.source.empty()) << t.engine << " " << r.rule;
}
