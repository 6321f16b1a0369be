// libFuzzer target over the whole in-memory pipeline: decode -> validate -> clips -> expand ->
// bake -> glTF / OBJ / MD2 writers, with an MD2-aware mutator that keeps offsets consistent.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "md2/md2.hpp"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

std::span<const std::byte> as_bytes(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const std::byte*>(data), size};
}

// Each valid input is decoded, split into clips, expanded and baked, then goes to one of the
// writers (they take turns), with a bounded model: a frame costs the same code as the one
// before it, and the fuzzer wants thousands of executions a second (docs/security.md).
constexpr std::size_t kWriterFrames = 4, kBakedFrames = 4;
enum class Writer { gltf_keyframes, gltf_baked, obj, md2 };

// What an input is written with is picked from its own bytes (FNV-1a), so a crash reproduces
// from the file alone and the mutator reaches every writer and option set.
__attribute__((no_sanitize("coverage"))) uint32_t input_hash(const uint8_t* data, std::size_t size) {
  uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;
  return h;
}

md2::GltfOptions gltf_options(uint32_t h, std::size_t frames) {
  md2::GltfOptions o;
  switch (h % 6) {
    case 1:
      o.quantize = true;
      break;
    case 2:
      o.compression = md2::GltfCompression::meshopt;
      break;
    case 3:
      o.binary = false;
      o.bin_uri = "x.bin";
      break;
    case 4:
      o.quantize = true;
      o.target_normals = false;
      o.weights = md2::WeightsLayout::dense;
      o.interpolation = md2::Interpolation::step;
      o.base_frame = static_cast<uint32_t>(h % (frames + 1));
      break;
    case 5:
      if (frames == 1) o.compression = md2::GltfCompression::draco;
      break;
    default:
      break;
  }
  return o;
}

std::vector<md2::FloatFrame> baked_frames(const md2::Model& m, std::span<const md2::Clip> clips) {
  std::vector<md2::FloatFrame> frames;
  for (const md2::Clip& c : clips) {
    const md2::BakedClip b = md2::bake_clip(c, 2);
    for (std::size_t i = 0; i < b.samples.size() && i < 3 && frames.size() < kBakedFrames; ++i)
      frames.push_back(md2::bake_frame(m, b.samples[i]));
  }
  return frames;
}

// Re-encoding what was baked must decode again without an error.
void reencode(const md2::Model& m, std::span<const md2::FloatFrame> frames) {
  md2::Model baked = m;
  baked.frames.clear();
  for (const md2::FloatFrame& f : frames) baked.frames.push_back(md2::quantize_frame(f.name, f.positions, f.normals));
  const auto again = md2::decode(md2::encode(baked));
  if (!again.ok()) __builtin_trap();
}

// Everything a valid model goes through in md2tool, in memory.
void pipeline(const md2::Model& full, uint32_t h) {
  (void)md2::make_clips(full, md2::ClipMode::automatic);  // every frame name, cheaply
  md2::Model m = full;
  if (m.frames.size() > kWriterFrames) m.frames.resize(kWriterFrames);
  const auto clips = md2::make_clips(m, md2::ClipMode::automatic);
  (void)md2::expand(m);
  const std::vector<md2::FloatFrame> frames = baked_frames(m, clips);
  const md2::GltfOptions o = gltf_options(h / 4, m.frames.size());
  switch (static_cast<Writer>(h % 4)) {
    case Writer::gltf_keyframes:
      (void)md2::write_gltf(m, clips, {}, o);
      break;
    case Writer::gltf_baked:
      if (!frames.empty()) (void)md2::write_gltf_frames(m, frames, {}, {}, o);
      break;
    case Writer::obj:
      if (!frames.empty()) (void)md2::write_obj(m, frames.front(), {});
      break;
    case Writer::md2:
      if (!frames.empty()) reencode(m, frames);
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (bool strict : {false, true}) {
    const md2::DecodeResult r = md2::decode(as_bytes(data, size), {.strict = strict});
    for (const md2::Diagnostic& d : r.diagnostics) {
      if (d.offset > size) __builtin_trap();  // every location lies in the file
      (void)md2::message(d);
    }
    if (r.ok() && !strict) pipeline(*r.model, input_hash(data, size));
  }
  return 0;
}

// Decode; if the input is a valid MD2, change one thing in the model and re-encode it, so the
// counts and offsets stay consistent and the mutation reaches the sections; now and then also
// damage the encoded bytes, so the header checks keep being exercised.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  std::minstd_rand rng(seed);
  md2::DecodeResult r = md2::decode(as_bytes(data, size));
  if (!r.ok() || rng() % 8 == 0) return LLVMFuzzerMutate(data, size, max_size);
  md2::Model m = std::move(*r.model);
  const auto pick = [&](std::size_t n) { return n ? rng() % n : 0; };
  switch (rng() % 10) {
    case 0:
      if (!m.tris.empty()) m.tris[pick(m.tris.size())].xyz[pick(3)] = static_cast<uint16_t>(rng());
      break;
    case 1:
      if (!m.tris.empty()) m.tris[pick(m.tris.size())].st[pick(3)] = static_cast<uint16_t>(rng() % (m.st.size() + 2));
      break;
    case 2:
      if (!m.st.empty()) m.st[pick(m.st.size())] = {static_cast<int16_t>(rng()), static_cast<int16_t>(rng())};
      break;
    case 3: {
      md2::Frame& f = m.frames[pick(m.frames.size())];
      if (!f.verts.empty()) f.verts[pick(f.verts.size())].normal = static_cast<uint8_t>(rng());
      break;
    }
    case 4: {
      md2::Frame& f = m.frames[pick(m.frames.size())];
      uint32_t bits = static_cast<uint32_t>(rng());
      float v;
      std::memcpy(&v, &bits, 4);
      f.scale[static_cast<int>(pick(3))] = v;  // NaN, infinities and huge values included
      break;
    }
    case 5:
      m.frames.push_back(m.frames[pick(m.frames.size())]);
      m.frames.back().name = rng() % 2 ? "" : m.frames.front().name;
      break;
    case 6:
      if (m.tris.size() > 1) m.tris.erase(m.tris.begin() + static_cast<std::ptrdiff_t>(pick(m.tris.size())));
      break;
    case 7:
      if (m.skins.empty()) m.skins.push_back("a.pcx");
      m.skins[pick(m.skins.size())] += static_cast<char>(rng());
      break;
    case 8:
      if (!m.glcmds.empty()) {
        md2::GlCmd& c = m.glcmds[pick(m.glcmds.size())];
        if (!c.verts.empty()) c.verts[pick(c.verts.size())].xyz = static_cast<uint32_t>(rng() % (m.num_xyz + 3));
      }
      break;
    default:
      m.skinwidth = static_cast<int32_t>(rng() % 700) - 10;
      break;
  }
  std::vector<std::byte> out = md2::encode(m);
  if (rng() % 4 == 0 && !out.empty()) out[pick(out.size())] ^= static_cast<std::byte>(1u << pick(8));
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}
