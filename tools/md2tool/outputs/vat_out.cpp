// The VAT set of one mesh: textures from md2::make_vat, encoded with libpng (8-bit PNG) or the
// OpenImageIO module (EXR half, 16-bit PNG), the static mesh as a .glb with TEXCOORD_1, and the
// real-time data JSON with the keys SideFX Labs' VAT 3 writes (docs/vat.md), repeated in the
// .glb node's extras. The normals are an 8-bit PNG in every format.
#include "vat_out.hpp"

#include <nlohmann/json.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/imageio.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

struct Names {
  std::string pos, nrm, glb, json;
};

Names names(const VatArgs& a, const std::string& prefix) {
  const std::string ext = a.format == "exr" ? ".exr" : ".png";
  return {prefix + "_pos" + ext, prefix + "_nrm.png", prefix + ".glb", prefix + "_vat.json"};
}

nlohmann::ordered_json clip_table(std::span<const md2::Clip> clips, const md2::VatLayout& l) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const md2::Clip& c : clips) {
    const uint32_t frames = c.last - c.first + 1;
    out.push_back({{"name", c.name},
                   {"first_frame", c.first},
                   {"first_row", c.first * l.rows_per_frame},
                   {"frames", frames},
                   {"fps", c.fps},
                   {"loop", c.loop},
                   {"duration", static_cast<double>(c.loop ? frames : frames - 1) / c.fps}});
  }
  return out;
}

// Labs' keys first (what its importers and the Unity/Unreal/Godot material scripts read), then
// ours under "md2tool".
nlohmann::ordered_json data_json(const VatArgs& a, const VatPart& p, const md2::Vat& vat, const Names& n) {
  const md2::VatLayout& l = vat.layout;
  const float fps = p.clips.empty() ? 30.0f : p.clips.front().fps;
  nlohmann::ordered_json j;
  j["Name"] = p.name;
  j["Frame Count"] = l.frames;
  j["Houdini FPS"] = fps;
  const char* axes[] = {"X", "Y", "Z"};
  for (int k = 0; k < 3; ++k) j[std::string("Bound Min ") + axes[k]] = vat.min[k];
  for (int k = 0; k < 3; ++k) j[std::string("Bound Max ") + axes[k]] = vat.max[k];
  nlohmann::ordered_json m;
  m["schema"] = "md2tool.vat/1";
  m["mode"] = a.mode;
  m["format"] = a.format;
  m["remapped"] = a.format != "exr";
  m["vertices"] = l.vertices;
  m["frames"] = l.frames;
  m["rows_per_frame"] = l.rows_per_frame;
  m["width"] = l.width;
  m["height"] = l.height;
  m["fps"] = fps;
  m["position_min"] = {vat.min.x, vat.min.y, vat.min.z};
  m["position_max"] = {vat.max.x, vat.max.y, vat.max.z};
  m["normal_packing"] = "n * 0.5 + 0.5";
  m["units"] = {{"axes", "glTF: +Y up, +Z forward"}, {"metres_per_quake_unit", a.scale}};
  m["files"] = {{"position", n.pos}, {"normal", n.nrm}, {"mesh", n.glb}};
  m["clips"] = clip_table(p.clips, l);
  j["md2tool"] = m;
  return j;
}

md2::RgbaImage png8(const md2::Vat& vat, std::span<const float> texels, glm::vec3 min, glm::vec3 max) {
  md2::RgbaImage img;
  img.width = vat.layout.width;
  img.height = vat.layout.height;
  const std::vector<uint16_t> q = md2::vat_quantize(texels, min, max, 255);
  img.pixels.resize(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) img.pixels[i] = static_cast<uint8_t>(q[i]);
  return img;
}

// A texture's bytes: `packed` texels are already in [0, 1] (normals: always an 8-bit PNG, which
// keeps them within 1/127 where an MD2 normal is one of 162 directions ~16 degrees apart; half
// float would double the bytes for nothing), others are remapped into the VAT's bounds for PNG.
std::string encode_texture(const VatArgs& a, const md2::Vat& vat, std::span<const float> texels, bool packed,
                           std::vector<std::byte>& out) {
  const glm::vec3 min = packed ? glm::vec3(0.0f) : vat.min, max = packed ? glm::vec3(1.0f) : vat.max;
  if (a.format == "png8" || packed) {
    out = md2::encode_png(png8(vat, texels, min, max), md2::PngLayout::rgba);
    return {};
  }
  std::string why;
  const ImageIo* io = ImageIo::get(why);
  if (!io) return "IMAGEIO_UNAVAILABLE:" + why;
  const md2::VatLayout& l = vat.layout;
  if (a.format == "exr") return io->encode_data(l.width, l.height, texels, {}, "exr", out);
  return io->encode_data(l.width, l.height, {}, md2::vat_quantize(texels, min, max, 65535), "png", out);
}

// The static mesh: the first frame, textured, with each vertex's texel centre as TEXCOORD_1.
std::vector<std::byte> base_glb(const VatArgs& a, const VatPart& p, const md2::Vat& vat, const std::string& extras) {
  std::vector<glm::vec2> uv1(vat.layout.vertices);
  for (uint32_t v = 0; v < vat.layout.vertices; ++v) uv1[v] = vat.layout.texcoord(v);
  md2::GltfOptions go;
  go.scale = a.scale;
  go.name = p.name;
  go.generator = std::string("md2tool ") + MD2TOOL_VERSION;
  const md2::GltfMesh mesh{&p.model, std::span(&vat.base, 1), p.skins, p.name, uv1, extras};
  return md2::write_gltf_meshes(std::span(&mesh, 1), {}, go).glb();
}

}  // namespace

bool vat_fits(const md2::VatLayout& l, const fs::path& file, const Context& ctx) {
  if (l.height <= md2::kVatMaxSide) return true;
  report_code(ctx.err, file.string(), CliCode::VAT_TOO_LARGE)
      << l.frames << " frames of " << l.rows_per_frame << " rows are " << l.height << " rows, over " << md2::kVatMaxSide
      << "; bake fewer clips (--clip), at a lower rate, or raise --vat-max-width\n";
  return false;
}

int make_vat_files(const VatArgs& a, const VatPart& p, const fs::path& dir, const std::string& prefix,
                   const Context& ctx, std::vector<VatFile>& out) {
  const md2::VatMode mode = a.mode == "offset" ? md2::VatMode::offset : md2::VatMode::absolute;
  const md2::Vat vat = md2::make_vat(p.model, p.frames, {a.scale, mode, a.max_width});
  const Names n = names(a, prefix);
  if (!vat_fits(vat.layout, dir / n.pos, ctx)) return kExitUsage;
  VatFile pos{dir / n.pos, {}}, nrm{dir / n.nrm, {}};
  for (auto [texels, packed, file] : {std::tuple{std::span<const float>(vat.positions), false, &pos},
                                      std::tuple{std::span<const float>(vat.normals), true, &nrm}}) {
    const std::string why = encode_texture(a, vat, texels, packed, file->bytes);
    if (why.rfind("IMAGEIO_UNAVAILABLE:", 0) == 0) {
      report_code(ctx.err, file->path.string(), CliCode::IMAGEIO_UNAVAILABLE)
          << "writing --vat-format " << a.format << " needs " << why.substr(20)
          << " (--vat-format png8 needs no module)\n";
      return kExitUnavailable;
    }
    if (!why.empty()) {
      report_code(ctx.err, file->path.string(), CliCode::IO_WRITE) << "cannot encode it: " << why << '\n';
      return kExitCannotWrite;
    }
  }
  const nlohmann::ordered_json data = data_json(a, p, vat, n);
  const std::string json = nlohmann::ordered_json::array({data}).dump(2) + "\n";
  out.push_back(std::move(pos));
  out.push_back(std::move(nrm));
  out.push_back({dir / n.glb, base_glb(a, p, vat, data.dump())});
  const auto* j = reinterpret_cast<const std::byte*>(json.data());
  out.push_back({dir / n.json, {j, j + json.size()}});
  return kExitOk;
}

}  // namespace md2tool
