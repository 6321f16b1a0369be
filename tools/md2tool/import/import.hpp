// convert's reverse direction: one glTF or OBJ input to an MD2 and its skin.
#pragma once

#include <filesystem>
#include <string>

#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "options/convert.hpp"

namespace md2tool {

// One glTF or OBJ input to an MD2 (and its skin) at `out`; an exit code.
int convert_to_md2(const ConvertOptions& o, const Input& input, const std::filesystem::path& out, Context& ctx);
bool valid_skin_size(const std::string& s);  // empty or WxH within the image limits

}  // namespace md2tool
