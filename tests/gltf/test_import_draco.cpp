// KHR_draco_mesh_compression input: md2tool's own Draco output of the sample comes back as the
// same MD2 as its uncompressed output (within Draco's 14-bit quantisation and the MD2's step),
// and a broken Draco buffer, or one that decodes to integers no integer type holds, is a coded error
// with nothing written.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

md2::Model md2_of(const fs::path& glb, const fs::path& out) {
  const CliResult r = run_cli({"convert", glb.string(), "-o", out.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  const md2::DecodeResult d = md2::decode(read_bytes(out));
  return d.model ? *d.model : md2::Model{};
}

}  // namespace

TEST(ImportDraco, ADracoExportComesBackAsTheUncompressedOne) {
  const fs::path dir = temp_dir();
  ASSERT_EQ(run_cli({"make-sample", "-q", "-o", dir.string()}).code, 0);
  const std::string sample = (dir / "sample.md2").string();
  ASSERT_EQ(run_cli({"convert", "-q", sample, "--frame", "0", "-o", (dir / "plain.glb").string()}).code, 0);
  ASSERT_EQ(
      run_cli({"convert", "-q", sample, "--frame", "0", "--compress", "draco", "-o", (dir / "draco.glb").string()})
          .code,
      0);
  ASSERT_NE(read_text(dir / "draco.glb").find("KHR_draco_mesh_compression"), std::string::npos);
  const md2::Model plain = md2_of(dir / "plain.glb", dir / "plain.md2"),
                   draco = md2_of(dir / "draco.glb", dir / "draco.md2");
  ASSERT_EQ(plain.frames.size(), 1u);
  ASSERT_EQ(draco.frames.size(), 1u);
  EXPECT_EQ(draco.tris.size(), plain.tris.size());
  EXPECT_EQ(draco.num_xyz, plain.num_xyz);
  // Draco may order the points its own way: every vertex has its twin within the steps.
  const md2::Bounds b = md2::frame_bounds(plain.frames[0]);
  const float tolerance =
      2.0f * glm::length(b.max - b.min) / 16383.0f +
      2.0f * std::max({plain.frames[0].scale[0], plain.frames[0].scale[1], plain.frames[0].scale[2]});
  for (uint32_t v = 0; v < draco.num_xyz; ++v) {
    const glm::vec3 p = md2::position(draco.frames[0], v);
    float nearest = INFINITY;
    for (uint32_t u = 0; u < plain.num_xyz; ++u)
      nearest = std::min(nearest, glm::distance(p, md2::position(plain.frames[0], u)));
    EXPECT_LE(nearest, tolerance) << v;
  }
}

TEST(ImportDraco, ABrokenDracoBufferIsACodedError) {
  const fs::path dir = temp_dir();
  ASSERT_EQ(run_cli({"make-sample", "-q", "-o", dir.string()}).code, 0);
  ASSERT_EQ(run_cli({"convert", "-q", (dir / "sample.md2").string(), "--frame", "0", "--compress", "draco", "-o",
                     (dir / "draco.glb").string()})
                .code,
            0);
  Bytes b = read_bytes(dir / "draco.glb");
  const std::string text(reinterpret_cast<const char*>(b.data()), b.size());
  const std::size_t at = text.find("DRACO");
  ASSERT_NE(at, std::string::npos);
  for (std::size_t i = at + 5; i < std::min(b.size(), at + 64); ++i) b[i] = std::byte{0xFF};  // the header on
  write_bytes(dir / "broken.glb", b);
  const CliResult r = run_cli({"convert", (dir / "broken.glb").string(), "-o", (dir / "broken.md2").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error[IMPORT_ACCESSOR_BAD]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("KHR_draco_mesh_compression"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "broken.md2"));
}

// fuzz_gltf's find (fuzz/regressions/gltf): a Draco primitive whose POSITION accessor claims an
// integer component type (5127) and whose stream decodes to 7.7e26, which the reader cast to
// uint32_t (undefined behaviour, UBSan's report). The values of a decoded integer attribute
// (JOINTS_n, or any accessor that says it is one) must be whole numbers its component type
// holds, as an undecoded accessor's are by construction; else a coded error, nothing written.
TEST(ImportDraco, DecodedIntegersPastTheirComponentTypeAreACodedError) {
  const fs::path in = fs::path(MD2_SOURCE_DIR) / "fuzz/regressions/gltf/draco-integer-past-uint32.glb";
  const std::string text = read_text(in);
  ASSERT_NE(text.find("KHR_draco_mesh_compression"), std::string::npos);
  ASSERT_NE(text.find("\"componentType\":5127"), std::string::npos);
  const fs::path out = temp_dir() / "integers.md2";
  const CliResult r = run_cli({"convert", in.string(), "-o", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error[IMPORT_ACCESSOR_BAD]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a whole number its component type holds"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
