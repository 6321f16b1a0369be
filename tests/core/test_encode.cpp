#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "support/helpers.hpp"

using namespace md2test;

TEST(Encode, RoundTripIsExact) {
  for (const md2::Model& m : {md2::make_sample().model, tiny_model()}) {
    const Bytes b = md2::encode(m);
    const md2::DecodeResult r = md2::decode(b);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(*r.model, m);
    EXPECT_EQ(md2::encode(*r.model), b);  // and back to the same bytes
    EXPECT_EQ(r.header.framesize, static_cast<int32_t>(40 + 4 * m.num_xyz));
    EXPECT_EQ(r.header.ofs_end, static_cast<int32_t>(b.size()));
  }
}

TEST(Encode, SixteenCharacterFrameNameRoundTrips) {
  md2::Model m = tiny_model();
  m.frames[0].name = "abcdefghijklmnop";  // fills the field, no terminator
  const md2::DecodeResult r = md2::decode(md2::encode(m));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.model->frames[0].name, "abcdefghijklmnop");
}

namespace {
// A triangle as its three (xyz, st) corners, rotated so the smallest comes first: rotation
// keeps the winding, so equal keys mean the same triangle facing the same way.
using Key = std::array<std::pair<uint16_t, uint16_t>, 3>;
Key key(std::array<std::pair<uint16_t, uint16_t>, 3> c) {
  std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
  return c;
}
}  // namespace

TEST(Encode, GlcmdsCoverEveryTriangleOnceWithItsWinding) {
  for (const md2::Model& m : {md2::make_sample().model, tiny_model()}) {
    // The st index of a glcmd vertex is recovered from its (s, t) via the texel-centre rule.
    std::map<std::pair<int, int>, uint16_t> st_index;
    for (uint16_t i = 0; i < m.st.size(); ++i) st_index[{m.st[i].s, m.st[i].t}] = i;
    std::map<Key, int> expected, got;
    for (const md2::Triangle& t : m.tris)
      ++expected[key({{{t.xyz[0], t.st[0]}, {t.xyz[1], t.st[1]}, {t.xyz[2], t.st[2]}}})];
    for (const md2::GlCmd& c : md2::make_glcmds(m)) {
      std::vector<std::pair<uint16_t, uint16_t>> v;
      for (const md2::GlVertex& g : c.verts) {
        const int s = static_cast<int>(std::lround(g.s * float(m.skinwidth) - 0.5f));
        const int t = static_cast<int>(std::lround(g.t * float(m.skinheight) - 0.5f));
        ASSERT_TRUE(st_index.count({s, t})) << s << "," << t;
        v.push_back({static_cast<uint16_t>(g.xyz), st_index[{s, t}]});
      }
      ASSERT_GE(v.size(), 3u);
      for (std::size_t p = 0; p + 2 < v.size(); ++p) {
        if (c.fan)
          ++got[key({v[0], v[p + 1], v[p + 2]})];
        else if (p % 2 == 0)
          ++got[key({v[p], v[p + 1], v[p + 2]})];
        else
          ++got[key({v[p + 1], v[p], v[p + 2]})];
      }
    }
    EXPECT_EQ(got, expected);
  }
}

TEST(Encode, GlcmdsJoinTrianglesIntoStrips) {
  const md2::Model m = md2::make_sample().model;
  // Each box face is two triangles with shared texture corners: one strip per face at most.
  EXPECT_LE(md2::make_glcmds(m).size(), m.tris.size() / 2);
}

TEST(Encode, QuantiseErrorIsWithinHalfAStep) {
  std::vector<glm::vec3> pos = {{-10.0f, 0.0f, 3.3f}, {7.25f, 2.0f, -1.0f}, {0.1f, 0.2f, 0.3f}, {1, 1, 1}};
  std::vector<glm::vec3> nrm = {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0.6f, 0.8f, 0}};
  const md2::Frame f = md2::quantize_frame("q", pos, nrm);
  for (uint32_t i = 0; i < pos.size(); ++i) {
    const glm::vec3 d = glm::abs(md2::position(f, i) - pos[i]);
    for (int k = 0; k < 3; ++k) EXPECT_LE(d[k], f.scale[k] / 2 * 1.0001f) << i << "," << k;
    EXPECT_GT(glm::dot(md2::normal(f.verts[i].normal), nrm[i]), 0.95f);
  }
  EXPECT_EQ(md2::position(f, 0).x, -10.0f);  // the minimum is exact: it is the translate
}

TEST(Encode, PcxHasHeaderRleAndPalette) {
  md2::IndexedImage img;
  img.width = 3;  // odd: scanlines pad to 4
  img.height = 2;
  img.pixels = {7, 7, 200, 1, 2, 3};
  img.palette[200] = {9, 8, 7};
  const Bytes b = md2::encode_pcx(img);
  ASSERT_GT(b.size(), 128u + 769u);
  EXPECT_EQ(b[0], std::byte{0x0A});
  EXPECT_EQ(b[3], std::byte{8});
  EXPECT_EQ(b[66], std::byte{4});  // bytes per line
  // Row 0: a run of two 7s, 200 escaped (>= 0xC0), the pad byte.
  const std::vector<std::byte> row0 = {std::byte{0xC2}, std::byte{7}, std::byte{0xC1}, std::byte{200}, std::byte{0}};
  EXPECT_TRUE(std::equal(row0.begin(), row0.end(), b.begin() + 128));
  EXPECT_EQ(b[b.size() - 769], std::byte{0x0C});
  EXPECT_EQ(b[b.size() - 768 + 3 * 200], std::byte{9});
}
