#include "obj_out.hpp"

#include <ostream>

#include "cli.hpp"
#include "io.hpp"

namespace md2tool {
namespace fs = std::filesystem;

int write_obj_sequence(const ObjSequence& seq, const md2::Model& m, const std::vector<md2::GltfSkin>& skins,
                       const std::vector<std::string>& names, const std::function<md2::FloatFrame(std::size_t)>& make,
                       const Context& ctx, std::vector<fs::path>* written_out) {
  std::vector<fs::path> written;
  const auto fail = [&](const fs::path& p, const std::string& e) {
    ctx.err << p.string() << ": error[IO_WRITE]: " << e << '\n';
    std::error_code ignored;
    for (const fs::path& w : written) fs::remove(w, ignored);
    return kExitCannotWrite;
  };
  const auto put = [&](const fs::path& p, std::span<const std::byte> bytes) {
    std::string e = write_file_atomic(p, bytes, ctx.max_output);
    if (e.empty()) written.push_back(p);
    return e;
  };
  const std::string png = skins.empty() ? "" : seq.stem + "_skin.png";
  if (!png.empty())
    if (std::string e = put(seq.dir / png, skins[0].png); !e.empty()) return fail(seq.dir / png, e);
  const std::string mtl_name = seq.stem + ".mtl";
  const std::string mtl = md2::write_mtl("skin", png);
  if (std::string e = put(seq.dir / mtl_name, std::as_bytes(std::span(mtl))); !e.empty()) return fail(seq.dir / mtl_name, e);
  md2::ObjOptions oo;
  oo.scale = seq.scale;
  oo.mtl_file = mtl_name;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string text = md2::write_obj(m, make(i), oo);  // one frame in memory at a time
    if (std::string e = put(seq.dir / names[i], std::as_bytes(std::span(text))); !e.empty()) return fail(seq.dir / names[i], e);
  }
  if (written_out) *written_out = written;
  return kExitOk;
}

}  // namespace md2tool
