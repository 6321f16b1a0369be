// libFuzzer target over the whole in-memory pipeline: decode -> validate -> clips -> expand ->
// bake -> glTF / OBJ / MD2 writers, with an MD2-aware mutator that keeps offsets consistent.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>

#include "md2/md2.hpp"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

std::span<const std::byte> as_bytes(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const std::byte*>(data), size};
}

// Everything a valid model goes through in md2tool, in memory.
void pipeline(const md2::Model& m) {
  const auto clips = md2::make_clips(m, md2::ClipMode::automatic);
  (void)md2::expand(m);
  // A few baked frames of each clip, not all: the fuzzer wants many executions a second.
  std::vector<md2::FloatFrame> frames;
  for (const md2::Clip& c : clips) {
    const md2::BakedClip b = md2::bake_clip(c, 2);
    for (std::size_t i = 0; i < b.samples.size() && i < 3; ++i) frames.push_back(md2::bake_frame(m, b.samples[i]));
  }
  if (m.frames.size() <= 64) (void)md2::write_gltf(m, clips, {}, {});
  if (!frames.empty()) {
    (void)md2::write_obj(m, frames.front(), {});
    md2::GltfOptions o;
    o.binary = false;
    o.bin_uri = "x.bin";
    (void)md2::write_gltf_frames(m, frames, {}, {}, o);
    md2::Model baked = m;
    baked.frames.clear();
    for (const md2::FloatFrame& f : frames) baked.frames.push_back(md2::quantize_frame(f.name, f.positions, f.normals));
    // Re-encoding what was decoded must decode again without an error.
    const auto again = md2::decode(md2::encode(baked));
    if (!again.ok()) __builtin_trap();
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
    if (r.ok() && !strict) pipeline(*r.model);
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
