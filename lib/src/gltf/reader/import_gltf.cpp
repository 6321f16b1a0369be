// import_gltf: a .glb or .gltf read into an ImportedMesh. Before tinygltf sees the file, the
// GLB container is checked, every buffer and image URI is checked (a path must be relative and
// stay below the input's folder; a data URI is bounded) and md2tool's own EXT_meshopt_compression
// fallback buffers (no data, by design) are given an empty stand-in, since tinygltf would
// otherwise read them from the BIN chunk. tinygltf reads external files only through the
// caller's ResourceReader; images are never decoded here (the caller decodes the skin).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "gltf/common/glb.hpp"
#include "import_gltf_internal.hpp"

namespace md2::gltfin {
namespace {

using nlohmann::json;

constexpr uint64_t kMaxDataUri = uint64_t{512} << 20;

struct Glb {
  std::string json;
  std::span<const std::byte> bin;
  uint64_t bin_offset = 0;
};

uint32_t u32(std::span<const std::byte> b, std::size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

bool split_glb(std::span<const std::byte> b, Glb& g, Failure& fail) {
  auto refuse = [&](uint64_t at, const std::string& why) {
    return fail = {Code::IMPORT_PARSE, at, {"GLB: " + why}}, false;
  };
  if (b.size() < 20) return refuse(0, "shorter than its header");
  if (u32(b, 4) != glb::kVersion) return refuse(4, "version " + std::to_string(u32(b, 4)) + ", not 2");
  if (u32(b, 8) > b.size() || u32(b, 8) < 20)
    return refuse(
        8, "length " + std::to_string(u32(b, 8)) + " is not 20.." + std::to_string(b.size()) + " (the file's size)");
  const std::size_t end = u32(b, 8), json_len = u32(b, 12);
  if (u32(b, 16) != glb::kChunkJson || json_len > end - 20)
    return refuse(12, "the first chunk is not JSON inside the file");
  g.json.assign(reinterpret_cast<const char*>(b.data() + 20), json_len);
  const std::size_t at = 20 + json_len;
  if (at + 8 <= end && u32(b, at + 4) == glb::kChunkBin) {
    const std::size_t len = u32(b, at);
    if (len > end - at - 8) return refuse(at, "the BIN chunk runs past the file");
    g.bin = b.subspan(at + 8, len);
    g.bin_offset = at + 8;
  }
  return true;
}

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percent_decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// Why a URI may not be read, or "" when it may.
std::string uri_refusal(std::string_view uri) {
  if (uri.starts_with("data:")) return uri.size() > kMaxDataUri ? "a data URI over 512 MB" : "";
  const std::size_t colon = uri.find(':'), slash = uri.find('/');
  if (colon != std::string_view::npos && (slash == std::string_view::npos || colon < slash))
    return "not a relative path (a URI scheme)";
  const std::string path = percent_decode(uri);
  if (path.find('\0') != std::string::npos) return "a NUL byte";
  return std::string(unsafe_path_reason(path));
}

// Checks the URIs; gives md2tool's meshopt fallback buffers (no uri, not buffer 0 of a GLB) a
// one-byte stand-in. True when the JSON was changed.
// A KHR_draco_mesh_compression primitive's indices accessor has no buffer view, which tinygltf
// 2.7 refuses: it is pointed at the primitive's Draco view, and never read through it (the
// decoded indices stand in for it: import_gltf_draco.cpp).
void point_draco_indices(json& j, bool& changed) {
  if (!j.contains("meshes") || !j["meshes"].is_array() || !j.contains("accessors") || !j["accessors"].is_array())
    return;
  for (json& mesh : j["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (json& p : mesh["primitives"]) {
      if (!p.is_object() || !p.contains("indices") || !p["indices"].is_number_unsigned() || !p.contains("extensions") ||
          !p["extensions"].is_object() || !p["extensions"].contains("KHR_draco_mesh_compression"))
        continue;
      const json& d = p["extensions"]["KHR_draco_mesh_compression"];
      const auto i = p["indices"].get<uint64_t>();
      if (!d.is_object() || !d.contains("bufferView") || !d["bufferView"].is_number_unsigned() ||
          i >= j["accessors"].size() || !j["accessors"][i].is_object() || j["accessors"][i].contains("bufferView"))
        continue;
      j["accessors"][i]["bufferView"] = d["bufferView"];
      changed = true;
    }
  }
}

bool prepare(json& j, bool glb, Failure& fail, bool& changed) {
  point_draco_indices(j, changed);
  for (const char* kind : {"buffers", "images"}) {
    if (!j.contains(kind) || !j[kind].is_array()) continue;
    for (std::size_t i = 0; i < j[kind].size(); ++i) {
      json& e = j[kind][i];
      if (!e.is_object()) continue;
      const std::string what = std::string(kind == std::string("buffers") ? "buffer " : "image ") + std::to_string(i);
      if (e.contains("uri") && e["uri"].is_string()) {
        const std::string uri = e["uri"].get<std::string>(), why = uri_refusal(uri);
        if (!why.empty()) return fail = {Code::IMPORT_URI_REFUSED, 0, {what, uri.substr(0, 200), why}}, false;
      } else if (kind == std::string("buffers") && (!glb || i > 0) && e.contains("extensions") &&
                 e["extensions"].contains("EXT_meshopt_compression")) {
        e["uri"] = "data:application/octet-stream;base64,AA==";
        e["byteLength"] = 1;
        changed = true;
      }
    }
  }
  return true;
}

// tinygltf hands an image's buffer view to the image loader without checking it against its
// buffer: checked here, on the JSON (a loaded buffer holds exactly its byteLength).
bool check_image_views(const json& j, Failure& fail) {
  if (!j.contains("images") || !j["images"].is_array()) return true;
  auto number = [](const json& o, const char* key) -> uint64_t {
    return o.is_object() && o.contains(key) && o[key].is_number_unsigned() ? o[key].get<uint64_t>() : 0;
  };
  for (std::size_t i = 0; i < j["images"].size(); ++i) {
    const json& img = j["images"][i];
    if (!img.is_object() || !img.contains("bufferView")) continue;
    const json& views = j.value("bufferViews", json::array());
    const json& buffers = j.value("buffers", json::array());
    const uint64_t v = number(img, "bufferView");
    const bool view_ok = img["bufferView"].is_number_unsigned() && views.is_array() && v < views.size();
    const uint64_t b = view_ok ? number(views[v], "buffer") : 0;
    const bool ok = view_ok && buffers.is_array() && b < buffers.size() &&
                    number(views[v], "byteOffset") <= number(buffers[b], "byteLength") &&
                    number(views[v], "byteLength") <= number(buffers[b], "byteLength") - number(views[v], "byteOffset");
    if (!ok)
      return fail = {Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS,
                     0,
                     {"image " + std::to_string(i), "buffer", "its buffer view lies outside its buffer"}},
             false;
  }
  return true;
}

// tinygltf parses extras and extensions recursively: refuse a nesting it would overflow the
// stack on, before anything parses it.
bool nesting_ok(std::string_view text, std::size_t limit) {
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > limit) return false;
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return true;
}

std::vector<std::byte> make_glb(const std::string& text, std::span<const std::byte> bin) {
  std::string js = text;
  const std::size_t padded = (bin.size() + 3) / 4 * 4;
  std::vector<std::byte> out = glb::head(js, bin.empty() ? std::nullopt : std::optional<std::size_t>(padded));
  const auto* text_bytes = reinterpret_cast<const std::byte*>(js.data());
  out.insert(out.end(), text_bytes, text_bytes + js.size());
  if (!bin.empty()) {
    const std::vector<std::byte> chunk = glb::bin_head(padded);
    out.insert(out.end(), chunk.begin(), chunk.end());
  }
  out.insert(out.end(), bin.begin(), bin.end());
  out.resize(out.size() + (bin.empty() ? 0 : padded - bin.size()));
  return out;
}

struct Reading {
  ResourceReader read = nullptr;
  void* user = nullptr;
  std::string failed_uri, failed_why;  // the last file the reader could not give
};

bool fs_exists(const std::string&, void*) { return true; }
std::string fs_expand(const std::string& p, void*) { return p; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* r = static_cast<Reading*>(user);
  std::vector<std::byte> bytes;
  std::string error = "no file can be read here";
  if (!r->read || !r->read(r->user, path, bytes, error)) {
    r->failed_uri = path, r->failed_why = error;
    return *err = error, false;
  }
  out->resize(bytes.size());
  if (!bytes.empty()) std::memcpy(out->data(), bytes.data(), bytes.size());
  return true;
}
bool fs_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

// Keeps an embedded image's bytes as they are (the caller decodes the skin).
bool keep_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                int size, void*) {
  image->image.assign(bytes, bytes + std::max(size, 0));
  image->as_is = true;
  return true;
}

bool parse(std::span<const std::byte> bytes, Reading& reading, tinygltf::Model& m, uint64_t& bin_offset,
           Failure& fail) {
  const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  Glb g;
  if (glb && !split_glb(bytes, g, fail)) return false;
  if (!glb) g.json.assign(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (!nesting_ok(g.json, 64))
    return fail = {Code::IMPORT_PARSE, glb ? 20u : 0u, {"the JSON nests deeper than 64 levels"}}, false;
  json j = json::parse(g.json, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return fail = {Code::IMPORT_PARSE, glb ? 20u : 0u, {"the JSON does not parse"}}, false;
  bool changed = false;
  if (!prepare(j, glb, fail, changed) || !check_image_views(j, fail)) return false;
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&fs_exists, &fs_expand, &fs_read, &fs_write, &reading});
  loader.SetImageLoader(&keep_image, nullptr);
  std::string err, warn;
  bool ok = false;
  const std::string text = changed ? j.dump() : g.json;
  if (glb) {
    const std::vector<std::byte> whole =
        changed ? make_glb(text, g.bin) : std::vector<std::byte>(bytes.begin(), bytes.end());
    ok = loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(whole.data()),
                                     static_cast<unsigned>(whole.size()), "");
  } else {
    ok = loader.LoadASCIIFromString(&m, &err, &warn, text.data(), static_cast<unsigned>(text.size()), "");
  }
  bin_offset = g.bin_offset;
  if (!ok && !reading.failed_uri.empty())
    fail = {Code::IMPORT_RESOURCE_MISSING, 0, {"buffer", reading.failed_uri, reading.failed_why}};
  else if (!ok)
    fail = {Code::IMPORT_PARSE, 0, {err.empty() ? std::string("tinygltf refused it") : err.substr(0, err.find('\n'))}};
  return ok;
}

bool check_extensions(const tinygltf::Model& m, Failure& fail) {
  for (const std::string& e : m.extensionsRequired)
    if (e != "KHR_mesh_quantization" && e != "EXT_meshopt_compression" && e != "KHR_materials_variants" &&
        e != "KHR_draco_mesh_compression")
      return fail = {Code::IMPORT_UNSUPPORTED, 0, {"the required extension " + e, "this reader does not implement it"}},
             false;
  return true;
}

// A base colour texture's bytes: embedded (a buffer view, a data URI) or a file beside.
bool image_bytes(const tinygltf::Model& m, const Accessors& acc, int index, const Reading& r,
                 std::vector<std::byte>& bytes, std::string& name, Failure& fail) {
  const tinygltf::Image& img = m.images[static_cast<std::size_t>(index)];
  name = img.uri.empty() || img.uri.starts_with("data:")
             ? (img.name.empty() ? "image" + std::to_string(index) : img.name)
             : img.uri;
  if (img.bufferView >= 0) {
    const auto v = acc.view(img.bufferView, fail);
    if (!v) return false;
    bytes.resize(v->size());
    if (!v->empty()) std::memcpy(bytes.data(), v->data(), v->size());
    return true;
  }
  if (!img.image.empty() || img.uri.starts_with("data:")) {
    bytes.resize(img.image.size());
    if (!img.image.empty()) std::memcpy(bytes.data(), img.image.data(), img.image.size());
    return true;
  }
  std::string error = "no file can be read here";
  const std::string path = percent_decode(img.uri);
  if (!r.read || !r.read(r.user, path, bytes, error))
    return fail = {Code::IMPORT_RESOURCE_MISSING, 0, {"image " + std::to_string(index), img.uri, error}}, false;
  return true;
}

// A texture's sampler's wrapS and wrapT (REPEAT when it has none, as glTF defines).
std::array<ImportMaterial::Wrap, 2> sampler_wrap(const tinygltf::Model& m, int texture) {
  std::array<ImportMaterial::Wrap, 2> out{ImportMaterial::Wrap::repeat, ImportMaterial::Wrap::repeat};
  if (texture < 0 || static_cast<std::size_t>(texture) >= m.textures.size()) return out;
  const int s = m.textures[static_cast<std::size_t>(texture)].sampler;
  if (s < 0 || static_cast<std::size_t>(s) >= m.samplers.size()) return out;
  const auto one = [](int mode) {
    return mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? ImportMaterial::Wrap::clamp
           : mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? ImportMaterial::Wrap::mirror
                                                           : ImportMaterial::Wrap::repeat;
  };
  const tinygltf::Sampler& sm = m.samplers[static_cast<std::size_t>(s)];
  return {one(sm.wrapS), one(sm.wrapT)};
}

// Every material the primitives use, as its base colour: the factor and the texture's bytes,
// held by the first material that uses the image (the others name it by image_index: one copy
// of each, however many materials share it). A texture that cannot be read leaves its material
// its factor alone (atlas_materials says so), as the first texture alone is needed to convert.
bool read_materials(const tinygltf::Model& m, const Accessors& acc, const Scene& s, const Reading& r, ImportedMesh& out,
                    Failure& fail) {
  std::map<int, bool> seen;
  for (const int index : s.materials) {
    ImportMaterial mat;
    if (index >= 0) {
      const tinygltf::Material& g = m.materials[static_cast<std::size_t>(index)];
      mat.name = g.name.empty() ? "material" + std::to_string(index) : g.name;
      const std::vector<double>& f = g.pbrMetallicRoughness.baseColorFactor;
      for (std::size_t k = 0; k < 4 && f.size() == 4; ++k)
        mat.factor[k] = std::isfinite(f[k]) ? std::clamp(static_cast<float>(f[k]), 0.0f, 1.0f) : 1.0f;
      int set = 0;
      mat.image_index = base_color_image(m, index, set);
      mat.wrap = sampler_wrap(m, g.pbrMetallicRoughness.baseColorTexture.index);
    }
    if (mat.image_index >= 0 && !seen.count(mat.image_index)) {
      seen[mat.image_index] = true;
      Failure missing;
      if (mat.image_index == s.image) {
        mat.image = out.image, mat.image_name = out.image_name;
      } else if (!image_bytes(m, acc, mat.image_index, r, mat.image, mat.image_name, missing)) {
        if (missing.code != Code::IMPORT_RESOURCE_MISSING) return fail = missing, false;
        mat.image.clear();
      }
    }
    out.materials.push_back(std::move(mat));
  }
  out.vertex_material = s.vertex_material;
  out.colours = s.colours;
  if (!out.colours.empty()) out.colours.resize(out.texcoords.size(), glm::vec4(1.0f));
  return true;
}

// One clip's frames: its samples, bounded by the frame and vertex-frame limits.
bool sample_clip(const tinygltf::Model& m, const Scene& s, const Pose& rest, const Animation& anim,
                 const ImportOptions& o, ImportedMesh& out, Failure& fail) {
  bool loops = false;
  const std::vector<float> times = sample_times(anim, o, loops);
  if (out.frames.size() + times.size() > o.max_frames)
    return fail = {Code::IMPORT_OVER_LIMIT,
                   0,
                   {"frames", std::to_string(out.frames.size() + times.size()), std::to_string(o.max_frames)}},
           false;
  const uint64_t vertex_frames = (out.frames.size() + times.size()) * uint64_t{s.texcoords.size()};
  if (vertex_frames > kMaxImportVertexFrames)
    return fail = {Code::IMPORT_OVER_LIMIT,
                   0,
                   {"vertices x frames", std::to_string(vertex_frames), std::to_string(kMaxImportVertexFrames)}},
           false;
  const auto first = static_cast<uint32_t>(out.frames.size());
  for (const float t : times) out.frames.push_back(evaluate(m, s, pose_at(anim, rest, t), o.scale));
  out.clips.push_back({anim.name, first, static_cast<uint32_t>(out.frames.size() - 1), o.fps, loops});
  return true;
}

// Clips from the animations (grouped by --merge-animations, each sampled), or the rest pose as
// one frame.
bool sample_clips(const tinygltf::Model& m, const Accessors& acc, const Scene& s, const ImportOptions& o,
                  ImportedMesh& out, Failure& fail) {
  const Pose rest = rest_pose(m);
  std::vector<Animation> anims;
  for (std::size_t a = 0; a < m.animations.size(); ++a) {
    Animation anim;
    if (!read_animation(m, acc, static_cast<int>(a), anim, fail)) return false;
    if (!anim.channels.empty()) anims.push_back(std::move(anim));
  }
  for (const Animation& anim : group_animations(std::move(anims), o.merge_animations, out.notes))
    if (!sample_clip(m, s, rest, anim, o, out, fail)) return false;
  if (out.frames.empty()) {
    out.frames.push_back(evaluate(m, s, rest, o.scale));
    out.clips.push_back({"frame", 0, 0, o.fps, true});
  }
  return true;
}

bool import(std::span<const std::byte> bytes, Reading& reading, const ImportOptions& o, ImportedMesh& out,
            Failure& fail) {
  tinygltf::Model m;
  uint64_t bin_offset = 0;
  if (!parse(bytes, reading, m, bin_offset, fail) || !check_extensions(m, fail)) return false;
  Accessors acc(m, bin_offset);
  if (!acc.decode_meshopt(fail) || !acc.decode_draco(o.max_vertices, fail)) return false;
  Scene s;
  if (!build_scene(m, acc, o, s, fail)) return false;
  out.texcoords = s.texcoords;
  out.indices = s.indices;
  if (s.image >= 0 && !image_bytes(m, acc, s.image, reading, out.image, out.image_name, fail)) return false;
  if (!read_materials(m, acc, s, reading, out, fail)) return false;
  if (s.materials_with_textures > 1)
    out.notes.push_back(
        to_diagnostic({Code::IMPORT_MATERIALS_MERGED, 0, {std::to_string(s.materials_with_textures), out.image_name}}));
  return sample_clips(m, acc, s, o, out, fail);
}

}  // namespace
}  // namespace md2::gltfin

namespace md2 {

ImportResult import_gltf(std::span<const std::byte> bytes, ResourceReader read, void* user,
                         const ImportOptions& options) {
  ImportResult r;
  gltfin::Reading reading{read, user};
  gltfin::Failure fail;
  ImportedMesh mesh;
  bool ok = false;
  if (!(options.scale > 0.0f) || !(options.fps > 0.0f) || !std::isfinite(options.scale) ||
      !std::isfinite(options.fps)) {
    r.diagnostics.push_back(
        {Code::IMPORT_UNSUPPORTED, Severity::error, 0, {"a scale or rate of 0 or less", "the options"}});
    return r;
  }
  try {
    ok = gltfin::import(bytes, reading, options, mesh, fail);
  } catch (const std::exception& e) {  // tinygltf throws on some malformed files (vector::at)
    fail = {Code::IMPORT_PARSE, 0, {std::string("tinygltf: ") + e.what()}};
  }
  if (ok)
    r.mesh = std::move(mesh);
  else
    r.diagnostics.push_back(gltfin::to_diagnostic(fail));
  return r;
}

}  // namespace md2
