// Small builders for tests: MD2 bytes made in code, and byte patching.
#pragma once

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "md2/md2.hpp"

namespace md2test {

using Bytes = std::vector<std::byte>;

inline Bytes sample_bytes() { return md2::encode(md2::make_sample().model); }

inline void put_i32(Bytes& b, std::size_t at, int32_t v) { std::memcpy(b.data() + at, &v, 4); }
inline void put_f32(Bytes& b, std::size_t at, float v) { std::memcpy(b.data() + at, &v, 4); }
inline void put_u16(Bytes& b, std::size_t at, uint16_t v) { std::memcpy(b.data() + at, &v, 2); }
inline void put_i16(Bytes& b, std::size_t at, int16_t v) { std::memcpy(b.data() + at, &v, 2); }
inline void put_u8(Bytes& b, std::size_t at, uint8_t v) { b[at] = std::byte{v}; }
inline int32_t get_i32(const Bytes& b, std::size_t at) {
  int32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// A three-vertex, one-triangle, two-frame model: the smallest valid MD2.
inline md2::Model tiny_model() {
  md2::Model m;
  m.skinwidth = 8;
  m.skinheight = 8;
  m.num_xyz = 3;
  m.skins = {"tiny.pcx"};
  m.st = {{0, 0}, {8, 0}, {0, 8}};
  m.tris = {{{0, 2, 1}, {0, 2, 1}}};
  for (int f = 0; f < 2; ++f) {
    md2::Frame fr;
    fr.name = "idle0" + std::to_string(f + 1);
    fr.scale = {0.5f, 0.25f, 2.0f};
    fr.translate = {-1.0f, 3.0f, float(f)};
    fr.verts = {{{0, 0, 0}, 5}, {{255, 0, 10}, 6}, {{0, 128, 255}, 7}};
    m.frames.push_back(fr);
  }
  m.glcmds = md2::make_glcmds(m);
  return m;
}

// The sample and the tiny model as MD2 bytes, built once for every test that reads them.
inline const Bytes kSample = sample_bytes();
inline const Bytes kTiny = md2::encode(tiny_model());

// The real-world models (../shared/corpus); tests that read them skip when it is absent.
inline const std::filesystem::path kCorpus = MD2_CORPUS_DIR;

// Whether an engine stops loading at a finding of this outcome (later rules are not reached).
inline bool ends_loading(md2::EngineOutcome o) {
  return o == md2::EngineOutcome::refuses || o == md2::EngineOutcome::undefined ||
         o == md2::EngineOutcome::draws_nothing;
}

inline const md2::Diagnostic* find(const md2::DecodeResult& r, md2::Code c) {
  for (const md2::Diagnostic& d : r.diagnostics)
    if (d.code == c) return &d;
  return nullptr;
}

inline void write_bytes(const std::filesystem::path& p, std::span<const std::byte> b) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline Bytes read_bytes(const std::filesystem::path& p) {
  const std::string s = read_text(p);
  Bytes b(s.size());
  std::memcpy(b.data(), s.data(), s.size());
  return b;
}

// The sample model and its PCX skin, as md2tool make-sample writes them.
inline void write_sample(const std::filesystem::path& dir) {
  const md2::Sample s = md2::make_sample();
  write_bytes(dir / "sample.md2", md2::encode(s.model));
  write_bytes(dir / "skin.pcx", md2::encode_pcx(s.skin));
}

// A Quake 2 PAK built in code: header, the files' bytes, then the directory. `records` are
// written as given after the files' own (for names and ranges that no real file has); a
// name of 56 characters or more fills the field with no terminator.
struct PakFile {
  std::string name;
  Bytes data;
};
struct PakRecord {
  std::string name;
  int32_t offset, length;
};
inline Bytes make_pak(const std::vector<PakFile>& files, const std::vector<PakRecord>& records = {}) {
  Bytes b(12);
  std::memcpy(b.data(), "PACK", 4);
  std::vector<PakRecord> dir;
  for (const PakFile& f : files) {
    dir.push_back({f.name, static_cast<int32_t>(b.size()), static_cast<int32_t>(f.data.size())});
    b.insert(b.end(), f.data.begin(), f.data.end());
  }
  dir.insert(dir.end(), records.begin(), records.end());
  put_i32(b, 4, static_cast<int32_t>(b.size()));
  put_i32(b, 8, static_cast<int32_t>(dir.size() * 64));
  for (const PakRecord& r : dir) {
    Bytes rec(64);
    std::memcpy(rec.data(), r.name.data(), std::min<std::size_t>(r.name.size(), 56));
    put_i32(rec, 56, r.offset);
    put_i32(rec, 60, r.length);
    b.insert(b.end(), rec.begin(), rec.end());
  }
  return b;
}

// A fresh, empty folder under the test temp dir, named after the running test.
inline std::filesystem::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const auto dir = std::filesystem::path(::testing::TempDir()) / "md2tool-tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Every regular file under `root`, relative to it, sorted: what a command wrote, as a list.
inline std::vector<std::string> file_tree(const std::filesystem::path& root) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.is_regular_file()) files.push_back(e.path().lexically_relative(root).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

// md2tool's command line, in-process.
struct CliResult {
  int code;
  std::string out, err;
};
CliResult run_cli(const std::vector<std::string>& args);

}  // namespace md2test
