// The real-world models in ../shared/corpus (see its MANIFEST.tsv). Skipped with a message
// when the folder is absent; no file from it is part of this project.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <random>
#include <sstream>

#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"
#include "support/import_check.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

struct Row {
  std::string path;
  int skinwidth, skinheight, frames, verts, st, tris, glcmds, skins;
  std::string first_frame, last_frame, anomalies;
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

std::vector<Row> manifest() {
  std::vector<Row> rows;
  std::ifstream in(kCorpus / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto c = split(line, '\t');
    if (c.size() < 16) continue;
    // sha256 bytes repo commit path skinwidth skinheight frames verts st tris glcmds skins first last ...
    const std::string owner_repo = c[2];
    std::string dir = owner_repo;
    dir.replace(dir.find('/'), 1, "__");
    rows.push_back({(kCorpus / dir / c[4]).string(), std::stoi(c[5]), std::stoi(c[6]), std::stoi(c[7]), std::stoi(c[8]),
                    std::stoi(c[9]), std::stoi(c[10]), std::stoi(c[11]), std::stoi(c[12]), c[13], c[14],
                    c.size() > 16 ? c[16] : ""});
  }
  return rows;
}

Bytes read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), {});
  Bytes b(s.size());
  std::memcpy(b.data(), s.data(), s.size());
  return b;
}

bool known_broken(const Row& r) {
  return r.path.ends_with("malformed_zero_numvertices.md2") || r.path.ends_with("ratamahatta.md2");
}

#define SKIP_WITHOUT_CORPUS()                \
  if (!fs::exists(kCorpus / "MANIFEST.tsv")) \
  GTEST_SKIP() << "../shared/corpus is absent: real-world model tests skipped (" << kCorpus << ")"

}  // namespace

TEST(Corpus, ConsistentFilesDecodeWithTheManifestCounts) {
  SKIP_WITHOUT_CORPUS();
  const auto rows = manifest();
  ASSERT_GE(rows.size(), 20u);
  int checked = 0;
  for (const Row& row : rows) {
    if (known_broken(row)) continue;
    SCOPED_TRACE(row.path);
    const md2::DecodeResult r = md2::decode(read(row.path));
    ASSERT_TRUE(r.ok()) << md2::message(r.diagnostics.front());
    const md2::Model& m = *r.model;
    EXPECT_EQ(m.skinwidth, row.skinwidth);
    EXPECT_EQ(m.skinheight, row.skinheight);
    EXPECT_EQ(m.frames.size(), std::size_t(row.frames));
    EXPECT_EQ(m.num_xyz, uint32_t(row.verts));
    EXPECT_EQ(m.st.size(), std::size_t(row.st));
    EXPECT_EQ(m.tris.size() + r.dropped_triangles, std::size_t(row.tris));
    EXPECT_EQ(r.header.num_glcmds, row.glcmds);
    EXPECT_EQ(m.skins.size(), std::size_t(row.skins));
    EXPECT_EQ(m.frames.front().name, row.first_frame);
    EXPECT_EQ(m.frames.back().name, row.last_frame);
    EXPECT_EQ(r.count(md2::Severity::error), 0u);
    // Every position is byte * scale + translate and finite.
    for (const md2::Frame& f : m.frames)
      for (uint32_t v = 0; v < m.num_xyz; ++v) ASSERT_TRUE(std::isfinite(md2::position(f, v).x));
    // Re-encoding what we decoded gives a file that decodes to the same model.
    const md2::DecodeResult again = md2::decode(md2::encode(m));
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again.model->frames, m.frames);
    EXPECT_EQ(again.model->tris, m.tris);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(rows.size()) - 2);
}

TEST(Corpus, BrokenFilesAreRejectedWithACode) {
  SKIP_WITHOUT_CORPUS();
  int seen = 0;
  for (const Row& row : manifest()) {
    if (!known_broken(row)) continue;
    ++seen;
    const md2::DecodeResult r = md2::decode(read(row.path));
    EXPECT_FALSE(r.ok()) << row.path;
    ASSERT_FALSE(r.diagnostics.empty());
    EXPECT_EQ(r.diagnostics.front().severity, md2::Severity::error);
    if (row.path.ends_with("malformed_zero_numvertices.md2")) {
      EXPECT_EQ(r.diagnostics.front().code, md2::Code::MD2_EMPTY_SECTION);
      EXPECT_EQ(r.diagnostics.front().offset, md2::field::num_xyz);
    } else {
      EXPECT_NE(find(r, md2::Code::MD2_COUNT_OVER_LIMIT), nullptr);
      EXPECT_NE(find(r, md2::Code::MD2_NEGATIVE_COUNT), nullptr);
    }
  }
  EXPECT_EQ(seen, 2);
}

TEST(Corpus, TrailingByteLoadsWithAWarning) {
  SKIP_WITHOUT_CORPUS();
  for (const Row& row : manifest()) {
    if (!row.path.ends_with("harry/weapon.md2")) continue;
    const md2::DecodeResult r = md2::decode(read(row.path));
    ASSERT_TRUE(r.ok());
    const md2::Diagnostic* d = find(r, md2::Code::MD2_TRAILING_BYTES);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->offset, 94556u);
    EXPECT_EQ(d->args[0], "1");
    EXPECT_FALSE(md2::decode(read(row.path), {.strict = true}).ok());
    return;
  }
  FAIL() << "harry/weapon.md2 not in the manifest";
}

TEST(Corpus, PlayerModelsGetThePreset) {
  SKIP_WITHOUT_CORPUS();
  for (const Row& row : manifest()) {
    if (row.frames != 198 || known_broken(row)) continue;
    const md2::DecodeResult r = md2::decode(read(row.path));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(md2::make_clips(*r.model, md2::ClipMode::automatic), md2::q2player_clips()) << row.path;
  }
}

// The whole corpus as one batch: every valid model converted, the two broken ones listed as
// failed, a non-zero exit, and the same bytes with one worker thread or two.
TEST(Corpus, BatchConvertsEveryValidModelWhateverTheThreadCount) {
  SKIP_WITHOUT_CORPUS();
  const auto rows = manifest();
  const auto dir = temp_dir();
  std::vector<CliResult> runs;
  for (const char* jobs : {"1", "2"})
    runs.push_back(run_cli({"-q", "convert", "-r", kCorpus.string(), "-j", jobs, "--out-dir", (dir / jobs).string()}));
  std::vector<std::string> outputs;
  for (const auto& e : fs::recursive_directory_iterator(dir / "1"))
    if (e.is_regular_file()) outputs.push_back(e.path().lexically_relative(dir / "1").generic_string());
  std::sort(outputs.begin(), outputs.end());
  EXPECT_EQ(outputs.size(), rows.size() - 2);
  for (const Row& row : rows) {
    if (known_broken(row)) continue;
    const fs::path rel = fs::path(row.path).lexically_relative(kCorpus).replace_extension(".glb");
    EXPECT_TRUE(std::binary_search(outputs.begin(), outputs.end(), rel.generic_string())) << rel;
  }
  for (const std::string& f : outputs) EXPECT_EQ(read_bytes(dir / "1" / f), read_bytes(dir / "2" / f)) << f;
  for (const CliResult& r : runs) {
    EXPECT_EQ(r.code, 2);
    const auto list = r.err.find("2 of " + std::to_string(rows.size()) + " files failed:");
    ASSERT_NE(list, std::string::npos) << r.err;
    EXPECT_NE(r.err.find("malformed_zero_numvertices.md2:@24: error[MD2_EMPTY_SECTION]", list), std::string::npos);
    EXPECT_NE(r.err.find("ratamahatta.md2:@24: error[MD2_COUNT_OVER_LIMIT]", list), std::string::npos);
  }
}

// Every prefix of every corpus model fails cleanly: an error with an offset inside the file,
// never a crash (the sanitizer build runs this too). A prefix that reaches ofs_end may decode.
// md2tool's decoder alone: the engines' judgement reads every section inside the prefix, which
// over a million prefixes is quadratic (minutes under ASan); EngineSweeps and the sample's
// sweep (Decode.TruncationSweepFailsCleanlyAtEveryPrefix) judge truncations with the engines.
TEST(Corpus, TruncationSweepOverEveryModel) {
  SKIP_WITHOUT_CORPUS();
  std::size_t prefixes = 0;
  for (const Row& row : manifest()) {
    SCOPED_TRACE(row.path);
    const Bytes full = read(row.path);
    const md2::DecodeResult whole = md2::decode(full, {.judge_engines = false});
    const std::size_t end =
        whole.header_read && whole.header.ofs_end > 0 ? static_cast<std::size_t>(whole.header.ofs_end) : full.size();
    for (std::size_t n = 0; n < full.size(); ++n) {
      const md2::DecodeResult r = md2::decode(std::span<const std::byte>(full.data(), n), {.judge_engines = false});
      if (n < end || !whole.ok()) {
        ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes decoded";
        ASSERT_GT(r.count(md2::Severity::error), 0u) << n;
      }
      for (const md2::Diagnostic& d : r.diagnostics) ASSERT_LE(d.offset, n) << n;
      ++prefixes;
    }
  }
  EXPECT_GT(prefixes, 1000000u);
}

namespace {

// Six byte-flip mutants of every corpus model (1 to 8 flipped bits, from a seed per model),
// each written to `dir`/m.md2 and handed to `check` when its number is in [first, last).
// Deterministic, so each command's test below sees the same mutants; one test per command (two
// for bake-frames, the slowest) lets the sanitizer run's shards share them.
std::size_t for_each_mutant(const fs::path& dir, const std::function<void(const fs::path&)>& check, int first = 0,
                            int last = 6) {
  std::size_t n = 0;
  for (const Row& row : manifest()) {
    const Bytes full = read(row.path);
    std::mt19937 rng(static_cast<uint32_t>(std::hash<std::string>{}(fs::path(row.path).filename().string())));
    for (int k = 0; k < 6; ++k) {
      Bytes b = full;
      const int flips = 1 + static_cast<int>(rng() % 8);
      for (int i = 0; i < flips && !b.empty(); ++i) b[rng() % b.size()] ^= static_cast<std::byte>(1u << (rng() % 8));
      if (k < first || k >= last) continue;
      const fs::path in = dir / "m.md2";
      write_bytes(in, b);
      SCOPED_TRACE(row.path + " mutant " + std::to_string(k));
      check(in);
      ++n;
    }
  }
  return n;
}

}  // namespace

// Byte-flip mutants of each corpus model through the commands (info, convert with meshopt,
// bake-frames to MD2): each exits 0 or 2 (invalid input), never crashes, and a written glTF
// parses.
TEST(Corpus, ByteFlipMutantsNeverCrashInfo) {
  SKIP_WITHOUT_CORPUS();
  const std::size_t n = for_each_mutant(temp_dir(), [](const fs::path& in) {
    const CliResult info = run_cli({"-q", "info", in.string()});
    EXPECT_TRUE(info.code == 0 || info.code == 2) << info.code;
  });
  EXPECT_GT(n, 100u);
}

TEST(Corpus, ByteFlipMutantsNeverCrashConvert) {
  SKIP_WITHOUT_CORPUS();
  const fs::path dir = temp_dir();
  std::size_t accepted = 0;
  const std::size_t n = for_each_mutant(dir, [&](const fs::path& in) {
    const CliResult conv =
        run_cli({"-q", "convert", in.string(), "-o", (dir / "m.glb").string(), "--compress", "meshopt"});
    EXPECT_TRUE(conv.code == 0 || conv.code == 2) << conv.code << conv.err;
    if (conv.code == 0) {
      EXPECT_NO_THROW((void)Gltf::from_glb(read_bytes(dir / "m.glb")));
      ++accepted;
    }
    fs::remove(dir / "m.glb");
  });
  EXPECT_GT(n, 100u);
  EXPECT_GT(accepted, 0u) << "some mutants should still be valid models";
}

void bake_mutants(int first, int last) {
  const fs::path dir = temp_dir();
  const std::size_t n = for_each_mutant(
      dir,
      [&](const fs::path& in) {
        const CliResult bake = run_cli({"-q", "bake-frames", in.string(), "--format", "md2", "--rate", "20", "--q2pro",
                                        "-o", (dir / "b.md2").string()});
        EXPECT_TRUE(bake.code == 0 || bake.code == 1 || bake.code == 2) << bake.code << bake.err;  // 1: too many frames
      },
      first, last);
  EXPECT_GT(n, 50u);
}

TEST(Corpus, ByteFlipMutantsNeverCrashBakeFirstHalf) {
  SKIP_WITHOUT_CORPUS();
  bake_mutants(0, 3);
}

TEST(Corpus, ByteFlipMutantsNeverCrashBakeSecondHalf) {
  SKIP_WITHOUT_CORPUS();
  bake_mutants(3, 6);
}

// MD2 -> convert -> glTF -> convert -> MD2 on every valid model: the same drawn triangles and
// st, the same clips and frame count, every frame within half of its own step (tests/support/import_check.hpp).
TEST(Corpus, GltfRoundTripKeepsTrianglesClipsAndPositions) {
  SKIP_WITHOUT_CORPUS();
  int checked = 0;
  for (const Row& row : manifest()) {
    if (known_broken(row)) continue;
    SCOPED_TRACE(row.path);
    const md2::DecodeResult r = md2::decode(read(row.path));
    ASSERT_TRUE(r.ok());
    const md2::Model& m = *r.model;
    const std::vector<md2::Clip> clips = md2::make_clips(m, md2::ClipMode::automatic);
    const md2::ImportResult in = md2::import_gltf(md2::write_gltf(m, clips, {}, {}).glb(), nullptr, nullptr, {});
    ASSERT_TRUE(in.mesh) << md2::message(in.diagnostics.at(0));
    const md2::BuildResult b = md2::build_model(*in.mesh, {m.skinwidth, m.skinheight, "skin.pcx"});
    ASSERT_TRUE(b.model) << md2::message(b.diagnostics.at(0));
    // Frames equal to the base carry no morph target: a model whose every frame is the same
    // has no animation in glTF and comes back as its one frame (docs/import.md).
    const md2::FloatFrame first = md2::decode_frame(m.frames[0]);
    const bool still = std::all_of(m.frames.begin(), m.frames.end(), [&](const md2::Frame& f) {
      return md2::decode_frame(f).positions == first.positions;
    });
    md2::Model one = m;
    if (still) one.frames.resize(1);
    md2test::expect_same_model(one, *b.model, 1.0);
    ++checked;
  }
  EXPECT_GE(checked, 20);
}
