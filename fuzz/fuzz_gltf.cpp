// libFuzzer target: the reverse direction's readers and the MD2 builder. An input that starts
// like glTF ("glTF" or '{') goes to import_gltf (any file it names is served as a 64-byte
// buffer, so external buffers are reached too); any other is an OBJ sequence, its frames
// separated by "\n#frame\n". What reads cleanly is fitted to half its triangles (the
// simplifier and the error over every frame: what convert's fitting runs) and must then build
// into a model that encodes and decodes again. The last byte also picks --merge-animations
// (none, stem, all); what reads cleanly is joined with itself as a second file of one rig
// (merge_imports), which must succeed with twice the frames. Its materials are packed into one
// atlas, whose texcoords must all lie in it.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "md2/md2.hpp"

namespace {

bool serve(void*, std::string_view uri, std::vector<std::byte>& bytes, std::string&) {
  bytes.assign(64, std::byte{0});
  for (std::size_t i = 0; i < bytes.size() && i < uri.size(); ++i) bytes[i] = static_cast<std::byte>(uri[i]);
  return true;
}

md2::ImportResult read_obj(std::string_view text, const md2::ImportOptions& o) {
  std::vector<std::string_view> frames, names;
  for (std::size_t at = 0; frames.size() < 8;) {
    const std::size_t sep = text.find("\n#frame\n", at);
    frames.push_back(text.substr(at, sep == std::string_view::npos ? std::string_view::npos : sep - at));
    names.push_back("frame.obj");
    if (sep == std::string_view::npos) break;
    at = sep + 8;
  }
  return md2::import_obj_sequence(frames, names, o);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  md2::ImportOptions o;
  o.max_frames = 24;  // bounds the work per input: every frame is the whole mesh evaluated
  o.max_vertices = 1u << 14;
  o.sample = size > 0 && (data[size - 1] & 1) ? md2::SampleMode::keys : md2::SampleMode::fps;
  o.merge_animations = static_cast<md2::AnimationMerge>(size > 0 ? (data[size - 1] >> 1) % 3 : 0);
  const bool gltf = size >= 4 && (std::memcmp(data, "glTF", 4) == 0 || data[0] == '{');
  const md2::ImportResult r = gltf ? md2::import_gltf(bytes, &serve, nullptr, o)
                                   : read_obj(std::string_view(reinterpret_cast<const char*>(data), size), o);
  if (r.mesh.has_value() == !r.diagnostics.empty() && !r.mesh) __builtin_trap();
  for (const md2::Diagnostic& d : r.diagnostics)
    if (d.offset > size) __builtin_trap();
  if (!r.mesh) return 0;
  if (r.mesh->frames.empty() || r.mesh->frames.size() > o.max_frames) __builtin_trap();
  std::vector<md2::ImportPart> twice = {{*r.mesh, "a", "a"}, {*r.mesh, "b", "b"}};
  const md2::ImportResult joined = md2::merge_imports(std::move(twice));
  if (joined.mesh && joined.mesh->frames.size() != 2 * r.mesh->frames.size()) __builtin_trap();
  if (!joined.mesh && (joined.diagnostics.empty() || joined.diagnostics[0].code != md2::Code::IMPORT_OVER_LIMIT))
    __builtin_trap();
  md2::ImportedMesh packed = *r.mesh;  // every material into one atlas: in bounds, every vertex mapped
  md2::AtlasOptions ao;
  ao.max_side = 256, ao.max_region = 256, ao.max_texels = 1u << 18;
  if (!md2::atlas_materials(packed, ao).empty()) {
    if (!packed.materials.empty() || packed.image.empty()) __builtin_trap();
    for (const glm::vec2& uv : packed.texcoords)
      if (!(uv.x >= 0.0f && uv.x <= 1.0f && uv.y >= 0.0f && uv.y <= 1.0f)) __builtin_trap();
    for (const uint32_t i : packed.indices)
      if (i >= packed.texcoords.size()) __builtin_trap();
    for (const md2::FloatFrame& f : packed.frames)
      if (f.positions.size() != packed.texcoords.size()) __builtin_trap();
  }
  md2::ImportedMesh mesh = *r.mesh;
  md2::EngineLimits half;
  half.max_tris = std::max<uint32_t>(1, static_cast<uint32_t>(mesh.indices.size() / 6));
  bool fits = false;
  const md2::MeshFit fit = mesh.texcoords.size() <= 4096 ? md2::fit_mesh(mesh, half, fits) : md2::MeshFit{};
  if (fits && (fit.after.tris > half.max_tris || !(fit.max_error >= 0.0f))) __builtin_trap();
  for (const uint32_t i : mesh.indices)
    if (i >= mesh.texcoords.size()) __builtin_trap();
  const md2::BuildResult b = md2::build_model(fits ? mesh : *r.mesh, {64, 64, "models/fuzz/skin.pcx"});
  if (!b.model) return 0;
  const md2::DecodeResult again = md2::decode(md2::encode(*b.model));
  if (!again.ok() || again.model->frames.size() != b.model->frames.size()) __builtin_trap();
  (void)md2::engine_verdicts(*b.model);
  return 0;
}
