#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "files.hpp"
#include "obj_out.hpp"

#include <ostream>

namespace md2tool {
namespace fs = std::filesystem;

int write_obj_sequence(const ObjSequence& seq, const md2::Model& m, const std::vector<md2::GltfSkin>& skins,
                       const std::vector<std::string>& names, const std::function<md2::FloatFrame(std::size_t)>& make,
                       const Context& ctx, std::vector<fs::path>* written_out) {
  OutputSet set(ctx);
  const std::string png = skins.empty() ? "" : seq.stem + "_skin.png";
  if (!png.empty() && !set.put(seq.dir / png, skins[0].png)) return kExitCannotWrite;
  const std::string mtl_name = seq.stem + ".mtl";
  const std::string mtl = md2::write_mtl("skin", png);
  if (!set.put(seq.dir / mtl_name, std::as_bytes(std::span(mtl)))) return kExitCannotWrite;
  md2::ObjOptions oo;
  oo.scale = seq.scale;
  oo.mtl_file = mtl_name;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string text = md2::write_obj(m, make(i), oo);  // one frame in memory at a time
    if (!set.put(seq.dir / names[i], std::as_bytes(std::span(text)))) return kExitCannotWrite;
  }
  if (written_out) *written_out = set.written();
  return kExitOk;
}

}  // namespace md2tool
