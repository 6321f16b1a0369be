// The glTF writer on several threads gives the same bytes and stats as on one, in every
// encoding, with frames equal to the base (targets dropped and closed up) spread over the
// runs (a VAT's float targets too); skins handed over late (GltfMesh::skins_later) give the
// same file; the helper pool runs every item once, and a side job once beside them, and passes
// their exceptions on; a lone quantised convert, whose skin is resolved beside the encoding,
// writes what -j 1 writes and still fails on a bad skin; a meshopt view encoded range by range
// is the whole view's bytes.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <atomic>
#include <chrono>
#include <map>
#include <random>
#include <stdexcept>
#include <thread>

#include <meshoptimizer.h>

#include "gltf/common/parallel.hpp"        // internal: the helper pool itself
#include "gltf/writer/meshopt_stream.hpp"  // internal: a view encoded range by range
#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

// The writer starts helpers for at least this many vertex-frames (gltf.cpp's
// kHelperVertexFrames); the model below has more, so its runs are shared.
constexpr std::size_t kHelperVertexFrames = 32768;

// Frame 0 is the sample's, then its frames over and over, each moved up a little, but every
// seventh one a copy of frame 0 (no target: the writer drops it); enough for the helpers.
bool copy_of_base(uint32_t f) { return f % 7 == 3; }

md2::Model many_frames() {
  md2::Model m = md2::make_sample().model;
  const std::vector<md2::Frame> src = m.frames;
  m.frames.clear();
  for (uint32_t f = 0; m.frames.size() * m.num_xyz < 2 * kHelperVertexFrames; ++f) {
    md2::Frame fr = f == 0 || copy_of_base(f) ? src[0] : src[f % src.size()];
    if (f != 0 && !copy_of_base(f))
      for (md2::Vertex& v : fr.verts) v.v[2] = static_cast<uint8_t>(std::min(255, v.v[2] + 1 + int(f % 5)));
    fr.name = "walk" + std::to_string(f);
    m.frames.push_back(fr);
  }
  m.glcmds = md2::make_glcmds(m);
  return m;
}

std::vector<md2::GltfSkin> sample_skin() { return {{"skin", md2::encode_png(md2::to_rgba(md2::make_sample().skin))}}; }

void expect_same_stats(const md2::GltfStats& a, const md2::GltfStats& b) {
  EXPECT_EQ(a.targets, b.targets);
  EXPECT_EQ(a.zero_targets_dropped, b.zero_targets_dropped);
  EXPECT_EQ(a.normals_repaired, b.normals_repaired);
  EXPECT_EQ(a.max_error, b.max_error);
  EXPECT_EQ(a.max_error_ratio, b.max_error_ratio);
  EXPECT_EQ(a.over_budget, b.over_budget);
  EXPECT_EQ(a.normal_components_clamped, b.normal_components_clamped);
  EXPECT_EQ(a.uncompressed_bytes, b.uncompressed_bytes);
}

}  // namespace

TEST(GltfThreads, EveryEncodingIsTheSameBytesOnAnyNumberOfThreads) {
  const md2::Model m = many_frames();
  ASSERT_GE(m.num_xyz * m.frames.size(), kHelperVertexFrames);
  const std::vector<md2::Clip> clips = md2::clips_by_stem(m);
  const std::vector<md2::GltfSkin> skins = sample_skin();
  struct Form {
    const char* name;
    bool quantize;
    md2::GltfCompression compression;
    bool target_normals;
  };
  for (const Form& f : {Form{"float", false, md2::GltfCompression::none, true},
                        Form{"float, positions only", false, md2::GltfCompression::none, false},
                        Form{"quantized", true, md2::GltfCompression::none, true},
                        Form{"quantized, positions only", true, md2::GltfCompression::none, false},
                        Form{"meshopt", false, md2::GltfCompression::meshopt, true},
                        Form{"meshopt, positions only", false, md2::GltfCompression::meshopt, false}}) {
    SCOPED_TRACE(f.name);
    md2::GltfOptions o;
    o.quantize = f.quantize;
    o.compression = f.compression;
    o.target_normals = f.target_normals;
    const md2::GltfOutput one = md2::write_gltf(m, clips, skins, o);
    uint32_t dropped = 0;  // the copies of frame 0
    for (uint32_t i = 1; i < m.frames.size(); ++i) dropped += copy_of_base(i) ? 1 : 0;
    ASSERT_GE(dropped, 10u);
    // Quantised normal deltas of a copy of the base are its base normal's rounding (octahedral
    // with meshopt), seldom all zero: only positions-only and float copies are dropped whole.
    if (!f.target_normals || (!f.quantize && f.compression == md2::GltfCompression::none)) {
      EXPECT_EQ(one.stats.zero_targets_dropped, dropped);
      EXPECT_EQ(one.stats.targets, m.frames.size() - 1 - dropped);
    }
    // Every frame still reads back: a dropped one as the base, the others as base + target.
    const Gltf g = Gltf::from_glb(one.glb());
    EXPECT_EQ(g.j["meshes"][0]["primitives"][0]["targets"].size(), one.stats.targets);
    for (unsigned threads : {2u, 3u, 8u}) {
      SCOPED_TRACE(threads);
      o.threads = threads;
      const md2::GltfOutput many = md2::write_gltf(m, clips, skins, o);
      EXPECT_TRUE(many.glb() == one.glb());
      expect_same_stats(one.stats, many.stats);
    }
  }
}

// With targets dropped among the runs, each frame that kept one is still base + its own
// target (by its name), on one thread and on several.
TEST(GltfThreads, EveryKeptFrameIsBasePlusItsOwnTarget) {
  const md2::Model m = many_frames();
  const md2::ExpandedMesh e = md2::expand(m);
  for (unsigned threads : {1u, 3u}) {
    SCOPED_TRACE(threads);
    md2::GltfOptions o;
    o.threads = threads;
    const Gltf g = Gltf::from_glb(md2::write_gltf(m, md2::clips_by_stem(m), {}, o).glb());
    const nlohmann::json& p = g.j["meshes"][0]["primitives"][0];
    const nlohmann::json& names = g.j["meshes"][0]["extras"]["targetNames"];
    const std::vector<double> base = g.read(p["attributes"]["POSITION"]);
    ASSERT_EQ(base.size(), 3 * e.xyz.size());
    std::map<std::string, std::size_t> target_of;
    for (std::size_t k = 0; k < names.size(); ++k) target_of[names[k].get<std::string>()] = k;
    std::size_t checked = 0;
    for (uint32_t f = 1; f < m.frames.size(); ++f) {
      const auto t = target_of.find(m.frames[f].name);
      ASSERT_EQ(t == target_of.end(), copy_of_base(f)) << m.frames[f].name;
      if (t == target_of.end()) continue;
      const std::vector<double> d = g.read(p["targets"][t->second]["POSITION"]);
      for (std::size_t v = 0; v < e.xyz.size(); ++v) {
        const glm::vec3 q = md2::position(m.frames[f], e.xyz[v]);
        const glm::vec3 want = glm::vec3(q.y, q.z, q.x) / 32.0f;
        const glm::vec3 got(float(base[3 * v] + d[3 * v]), float(base[3 * v + 1] + d[3 * v + 1]),
                            float(base[3 * v + 2] + d[3 * v + 2]));
        ASSERT_LE(glm::length(got - want), 1e-4f) << "frame " << f << " vertex " << v;
      }
      ++checked;
    }
    EXPECT_EQ(checked, names.size());
  }
}

// A VAT's mesh keeps float targets even compressed (written view by view, not in place): its
// frames' runs are shared with the helpers too.
TEST(GltfThreads, AVatsFloatTargetsAreTheSameBytesOnAnyNumberOfThreads) {
  const md2::Model m = many_frames();
  const std::vector<glm::vec2> texel(m.num_xyz, glm::vec2(0.5f, 0.25f));
  for (const md2::GltfCompression c : {md2::GltfCompression::meshopt, md2::GltfCompression::none}) {
    md2::GltfOptions o;
    o.compression = c;
    o.quantize = true;  // ignored for a VAT's mesh, but it asks for helpers
    const std::vector<md2::GltfMesh> mesh = {{&m, {}, {}, o.name, texel, {}}};
    const md2::GltfOutput one = md2::write_gltf_meshes(mesh, md2::clips_by_stem(m), o);
    uint32_t copies = 0;
    for (uint32_t i = 1; i < m.frames.size(); ++i) copies += copy_of_base(i) ? 1 : 0;
    EXPECT_EQ(one.stats.zero_targets_dropped, copies);
    o.threads = 3;
    const md2::GltfOutput three = md2::write_gltf_meshes(mesh, md2::clips_by_stem(m), o);
    EXPECT_TRUE(one.glb() == three.glb());
    expect_same_stats(one.stats, three.stats);
  }
}

TEST(GltfThreads, SkinsHandedOverLateAreWrittenAsSkinsGivenAtOnce) {
  const md2::Model m = many_frames();
  const std::vector<md2::Clip> clips = md2::clips_by_stem(m);
  const std::vector<md2::GltfSkin> skins = sample_skin();
  md2::GltfOptions o;
  o.threads = 2;
  const std::vector<md2::GltfMesh> at_once = {{&m, {}, skins, o.name, {}, {}}};
  int asked = 0;
  std::vector<md2::GltfMesh> late = {{&m, {}, {}, o.name, {}, {}}};
  late[0].skins_later = [&]() -> std::span<const md2::GltfSkin> {
    ++asked;
    return skins;
  };
  for (std::size_t hint : {std::size_t{0}, skins[0].png.size(), std::size_t{1} << 20}) {
    late[0].skin_bytes = hint;
    asked = 0;
    EXPECT_TRUE(md2::write_gltf_meshes(late, clips, o).glb() == md2::write_gltf_meshes(at_once, clips, o).glb());
    EXPECT_EQ(asked, 1);
  }
  // A late answer of no skins is an untextured model, as no skins given at once.
  late[0].skins_later = [] { return std::span<const md2::GltfSkin>(); };
  const std::vector<md2::GltfMesh> none = {{&m, {}, {}, o.name, {}, {}}};
  EXPECT_TRUE(md2::write_gltf_meshes(late, clips, o).glb() == md2::write_gltf_meshes(none, clips, o).glb());
}

TEST(GltfThreads, HelpersRunEveryItemOnceOnAnyNumberOfThreads) {
  for (unsigned helpers : {0u, 1u, 3u}) {
    SCOPED_TRACE(helpers);
    md2::gltf::Helpers pool(helpers);
    EXPECT_EQ(pool.any(), helpers > 0);
    for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{1000}}) {
      std::vector<std::atomic<int>> ran(count);
      for (int round = 0; round < 20; ++round) pool.for_each(count, [&](std::size_t i) { ++ran[i]; });
      for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(ran[i].load(), 20) << i;
    }
  }
}

// A side job (the skins a convert resolves beside the encoding) runs once, whether a helper
// takes it up or the join runs it, while for_each calls still run every item once; its
// exception reaches the join, and the pool is still good after it.
TEST(GltfThreads, ASideJobRunsOnceBesideForEachAndItsExceptionReachesTheJoin) {
  for (unsigned helpers : {0u, 1u, 3u}) {
    SCOPED_TRACE(helpers);
    md2::gltf::Helpers pool(helpers);
    for (int round = 0; round < 50; ++round) {
      std::atomic<int> side{0};
      std::vector<std::atomic<int>> ran(100);
      pool.start_side([&] {
        std::this_thread::sleep_for(std::chrono::microseconds(round % 5 * 100));  // before or after the items
        ++side;
      });
      pool.for_each(ran.size(), [&](std::size_t i) { ++ran[i]; });
      pool.join_side();
      EXPECT_EQ(side.load(), 1);
      for (const std::atomic<int>& r : ran) EXPECT_EQ(r.load(), 1);
    }
    pool.start_side([] { throw std::runtime_error("side"); });
    EXPECT_THROW(pool.join_side(), std::runtime_error);
    pool.join_side();  // nothing left to join
    std::atomic<int> ran{0};
    pool.for_each(8, [&](std::size_t) { ++ran; });
    EXPECT_EQ(ran.load(), 8);
  }
}

TEST(GltfThreads, AnItemsExceptionReachesTheCallerAfterEveryOtherItem) {
  md2::gltf::Helpers pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.for_each(64,
                             [&](std::size_t i) {
                               ++ran;
                               if (i == 17) throw std::runtime_error("item 17");
                             }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 64);
  ran = 0;
  pool.for_each(8, [&](std::size_t) { ++ran; });  // the pool is still good
  EXPECT_EQ(ran.load(), 8);
}

TEST(GltfThreads, ASingleConvertWritesWhatOneThreadWrites) {
  const auto dir = temp_dir();
  write_bytes(dir / "many.md2", md2::encode(many_frames()));
  write_bytes(dir / "skin.pcx", md2::encode_pcx(md2::make_sample().skin));
  for (const char* compress : {"none", "meshopt"}) {
    SCOPED_TRACE(compress);
    const CliResult one = run_cli({"convert", "-v", "-j", "1", "--compress", compress, (dir / "many.md2").string(),
                                   "-o", (dir / "one.glb").string()});
    const CliResult two = run_cli({"convert", "-v", "-j", "2", "--compress", compress, (dir / "many.md2").string(),
                                   "-o", (dir / "two.glb").string()});
    ASSERT_EQ(one.code, 0) << one.err;
    ASSERT_EQ(two.code, 0) << two.err;
    EXPECT_TRUE(read_bytes(dir / "one.glb") == read_bytes(dir / "two.glb"));
    EXPECT_EQ(Gltf::from_glb(read_bytes(dir / "two.glb")).j["images"].size(), 1u);
    // The same messages in the same order, but for the output's name.
    std::string a = one.err, b = two.err;
    for (std::string* s : {&a, &b})
      for (const char* name : {"one.glb", "two.glb"})
        for (std::size_t at; (at = s->find(name)) != std::string::npos;) s->replace(at, 7, "out.glb");
    EXPECT_EQ(a, b);
  }
}

// A player folder without weapon.md2 (gekk's) has no weapon to load on the convert's own
// thread, so its skins are read beside the encoding too: the same bytes, every skin a variant.
TEST(GltfThreads, APlayerWithoutAWeaponWritesWhatOneThreadWrites) {
  const auto dir = temp_dir() / "monster";
  fs::create_directories(dir);
  write_bytes(dir / "tris.md2", md2::encode(many_frames()));
  md2::IndexedImage skin = md2::make_sample().skin;
  write_bytes(dir / "skin.pcx", md2::encode_pcx(skin));
  write_bytes(dir / "skin_i.pcx", md2::encode_pcx(skin));
  skin.pixels[0] ^= 1;  // another image: a variant of its own
  write_bytes(dir / "pain.pcx", md2::encode_pcx(skin));
  const CliResult one = run_cli({"convert", "-j", "1", "--compress", "meshopt", (dir / "tris.md2").string(), "-o",
                                 (dir.parent_path() / "one.glb").string()});
  const CliResult two = run_cli({"convert", "-j", "2", "--compress", "meshopt", (dir / "tris.md2").string(), "-o",
                                 (dir.parent_path() / "two.glb").string()});
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_TRUE(read_bytes(dir.parent_path() / "one.glb") == read_bytes(dir.parent_path() / "two.glb"));
  EXPECT_EQ(Gltf::from_glb(read_bytes(dir.parent_path() / "two.glb")).j["images"].size(), 2u);
}

TEST(GltfThreads, ABadSkinStillFailsASingleConvertAndWritesNothing) {
  const auto dir = temp_dir();
  write_bytes(dir / "many.md2", md2::encode(many_frames()));
  write_bytes(dir / "skin.pcx", Bytes(40, std::byte{0x0A}));  // a PCX header and nothing else
  const CliResult r = run_cli(
      {"convert", "--strict", "--quantize", "-j", "2", (dir / "many.md2").string(), "-o", (dir / "out.glb").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("skin.pcx:@"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);  // no temporary left
}

// The targets' views are encoded range by range (gltf_targets_chunked.cpp): every split of a
// stream gives the bytes of meshopt_encodeVertexBuffer over the whole of it, whatever the
// vertex size, however the ranges fall against the codec's blocks, and for a stream shorter
// than one block.
TEST(GltfThreads, AStreamEncodedRangeByRangeIsTheWholeStreamsBytes) {
  std::mt19937 rng(29);
  for (const std::size_t size : {4u, 8u})
    for (const std::size_t count : {1u, 255u, 256u, 257u, 5000u, 40000u})
      for (const std::size_t per : {1u, 256u, 700u, 4096u, 100000u}) {
        SCOPED_TRACE(testing::Message() << size << "-byte vertices, " << count << " of them, ranges of " << per);
        std::vector<std::byte> v(count * size);  // deltas as targets have them: small, often zero
        std::normal_distribution<double> d(0.0, 20.0);
        for (std::byte& b : v) b = static_cast<std::byte>(static_cast<int>(std::lround(d(rng))) & 0xFF);
        std::vector<std::byte> whole(meshopt_encodeVertexBufferBound(count, size));
        whole.resize(meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(whole.data()), whole.size(), v.data(),
                                                count, size));
        md2::gltf::ChunkedStream s(count, size, per);
        EXPECT_EQ(s.first(0), 0u);
        EXPECT_EQ(s.last(s.ranges() - 1), count);
        std::vector<std::byte> room(s.room());
        for (std::size_t r = s.ranges(); r-- > 0;) {  // last first: any order will do
          EXPECT_EQ(s.first(r) % md2::gltf::block_vertices(size), 0u);
          ASSERT_TRUE(s.encode(r, v.data() + (s.first(r) - s.lead(r)) * size, room.data()));
        }
        const std::size_t n = s.assemble(room.data(), room.data());
        room.resize(n);
        EXPECT_TRUE(room == whole) << n << " bytes against " << whole.size();
      }
}
