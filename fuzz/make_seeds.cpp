// Writes the fuzzers' seed corpora, made by the project's own encoder:
//   md2-fuzz-seeds OUT_DIR   ->  OUT_DIR/md2/*, OUT_DIR/image/*, OUT_DIR/clips/*, OUT_DIR/oiio/*
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "md2/md2.hpp"

namespace fs = std::filesystem;

static void put(const fs::path& p, std::span<const std::byte> b) {
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

void write_oiio_seeds(const fs::path& dir);  // make_oiio_seeds.cpp

// The reverse direction's seeds: md2tool's own glTF outputs of the sample and of a tiny model
// (float, quantised, meshopt, Draco, text with a data URI, step weights on another base frame,
// a PNG skin) and an OBJ sequence.
static void write_gltf_seeds(const fs::path& dir, const md2::Model& tiny) {
  const md2::Sample s = md2::make_sample();
  const std::vector<md2::GltfSkin> skin = {{"skin", md2::encode_png(md2::to_rgba(s.skin))}};
  const auto clips = md2::make_clips(s.model, md2::ClipMode::automatic);
  md2::GltfOptions q, m, t, st;
  q.quantize = true;
  m.compression = md2::GltfCompression::meshopt;
  t.binary = false;
  t.bin_uri = "tiny.bin";
  st.interpolation = md2::Interpolation::step;
  st.base_frame = 2;
  put(dir / "sample.glb", md2::write_gltf(s.model, clips, {}, {}).glb());
  put(dir / "sample_q.glb", md2::write_gltf(s.model, clips, {}, q).glb());
  put(dir / "sample_meshopt.glb", md2::write_gltf(s.model, clips, {}, m).glb());
  put(dir / "sample_step.glb", md2::write_gltf(s.model, clips, {}, st).glb());
  // KHR_draco_mesh_compression (a static mesh: Draco holds no morph targets); fuzz_gltf fits
  // every seed to half its triangles, so these are the simplifier's seeds too.
  md2::Model still = s.model;
  still.frames.resize(1);
  md2::GltfOptions d;
  d.compression = md2::GltfCompression::draco;
  put(dir / "sample_draco.glb", md2::write_gltf(still, {}, skin, d).glb());
  put(dir / "tiny_skin.glb", md2::write_gltf(tiny, md2::make_clips(tiny, md2::ClipMode::automatic), skin, {}).glb());
  const std::string text = md2::write_gltf(tiny, md2::make_clips(tiny, md2::ClipMode::automatic), {}, t).json;
  put(dir / "tiny.gltf", std::as_bytes(std::span(text)));
  std::string obj;
  for (std::size_t f = 0; f < tiny.frames.size(); ++f)
    obj += (f ? "\n#frame\n" : "") + md2::write_obj(tiny, md2::decode_frame(tiny.frames[f]), {});
  put(dir / "tiny.obj", std::as_bytes(std::span(obj)));
}

int main(int argc, char** argv) {
  if (argc != 2) return 1;
  const fs::path out = argv[1];
  write_oiio_seeds(out / "oiio");
  for (const char* d : {"md2", "image", "clips", "pak", "gltf"}) fs::create_directories(out / d);
  const md2::Sample s = md2::make_sample();
  put(out / "md2" / "sample.md2", md2::encode(s.model));
  md2::Model tiny;
  tiny.skinwidth = tiny.skinheight = 8;
  tiny.num_xyz = 3;
  tiny.st = {{0, 0}, {8, 0}, {0, 8}};
  tiny.tris = {{{0, 2, 1}, {0, 2, 1}}};
  tiny.skins = {"s.pcx"};
  for (int f = 0; f < 3; ++f) {
    md2::Frame fr;
    fr.name = "idle" + std::to_string(f);
    fr.verts = {{{0, 0, 0}, 5}, {{255, 0, 9}, 6}, {{0, 128, 255}, 7}};
    tiny.frames.push_back(fr);
  }
  tiny.glcmds = md2::make_glcmds(tiny);
  put(out / "md2" / "tiny.md2", md2::encode(tiny));
  // Frames at the edge of the coordinate bound, negative scales included (a CI fuzz find:
  // re-quantising such a frame once produced one the decoder refused).
  md2::Model edge = tiny;
  for (md2::Frame& f : edge.frames) {
    f.scale = {-8e29f / 255.0f, 0.25f, -4e29f / 255.0f};
    f.translate = {1e29f, 3.0f, 4e29f};
  }
  put(out / "md2" / "edge.md2", md2::encode(edge));
  put(out / "image" / "skin.pcx", md2::encode_pcx(s.skin));
  // The two other ways a Quake 2 PCX ends: a palette with no 0x0C before it, and no palette.
  {
    std::vector<std::byte> pcx = md2::encode_pcx(s.skin);
    pcx.erase(pcx.end() - 769);
    put(out / "image" / "skin_unmarked.pcx", pcx);
    pcx.resize(pcx.size() - 768);
    put(out / "image" / "skin_nopalette.pcx", pcx);
  }
  {
    std::vector<std::byte> pal;  // a raw .pal, for parse_palette
    for (const auto& c : md2::quake2_palette())
      for (uint8_t v : c) pal.push_back(static_cast<std::byte>(v));
    put(out / "image" / "quake2.pal", pal);
  }
  // A small archive: two models and a skin, then a traversal name and a record past the end.
  {
    std::vector<std::byte> pak(12);
    std::vector<std::pair<std::string, std::vector<std::byte>>> files = {
        {"models/sample/tris.md2", md2::encode(s.model)},
        {"models/sample/skin.pcx", md2::encode_pcx(s.skin)},
        {"models/tiny/tris.md2", md2::encode(tiny)},
        {"../escape.md2", md2::encode(tiny)}};
    std::vector<std::byte> dir;
    const auto le32 = [](std::vector<std::byte>& v, uint32_t x) {
      for (int i = 0; i < 4; ++i) v.push_back(static_cast<std::byte>(x >> (8 * i)));
    };
    const auto record = [&](const std::string& name, uint32_t at, uint32_t len) {
      for (std::size_t i = 0; i < 56; ++i) dir.push_back(static_cast<std::byte>(i < name.size() ? name[i] : '\0'));
      le32(dir, at);
      le32(dir, len);
    };
    for (const auto& [name, data] : files) {
      record(name, static_cast<uint32_t>(pak.size()), static_cast<uint32_t>(data.size()));
      pak.insert(pak.end(), data.begin(), data.end());
    }
    record("models/far/tris.md2", 1u << 24, 64);
    std::vector<std::byte> head;
    for (char c : std::string("PACK")) head.push_back(static_cast<std::byte>(c));
    le32(head, static_cast<uint32_t>(pak.size()));
    le32(head, static_cast<uint32_t>(dir.size()));
    std::copy(head.begin(), head.end(), pak.begin());
    pak.insert(pak.end(), dir.begin(), dir.end());
    put(out / "pak" / "game.pak", pak);
  }
  put(out / "image" / "skin.png", md2::encode_png(md2::to_rgba(s.skin)));
  write_gltf_seeds(out / "gltf", tiny);
  const std::string clips = "\x13# name first last [fps] [loop|once]\nstand 0 3\nrun 4 9 15 loop\ndeath 14 18 once\n";
  put(out / "clips" / "clips.txt", std::as_bytes(std::span(clips)));
  return 0;
}
