#include "cli_codes.hpp"

#include <array>
#include <ostream>
#include <sstream>

namespace md2tool {

namespace {

// In the order docs/cli.md lists them: the general ones first.
constexpr std::array kCodes{
    CliCodeInfo{CliCode::USAGE, "USAGE", "error", kExitUsage,
                "a flag, its value or the arguments do not make sense together; the message names the flag"},
    CliCodeInfo{CliCode::IO_READ, "IO_READ", "error", kExitBadInput,
                "a file or folder could not be opened, listed or read (the message has the system's reason)"},
    CliCodeInfo{CliCode::IO_WRITE, "IO_WRITE", "error", kExitCannotWrite,
                "an output or its folder could not be written, or it is over `--max-output`; nothing partial is left"},
    CliCodeInfo{
        CliCode::INPUT_LIST, "INPUT_LIST", "error", kExitBadInput,
        "a `--files-from` list is too large, has an over-long entry or a NUL byte without `-0` (at its byte offset)"},
    CliCodeInfo{CliCode::OUTPUT_COLLISION, "OUTPUT_COLLISION", "error", kExitUsage,
                "two inputs of one batch would write the same output: the later one is refused"},
    CliCodeInfo{CliCode::GL_UNAVAILABLE, "GL_UNAVAILABLE", "error", kExitUnavailable,
                "no OpenGL through EGL (no vendor, no context): render-thumbnail cannot draw"},
    CliCodeInfo{CliCode::IMAGEIO_UNAVAILABLE, "IMAGEIO_UNAVAILABLE", "error", kExitUnavailable,
                "the image format needs OpenImageIO and its module md2tool-oiio.so cannot be loaded"},
    CliCodeInfo{CliCode::IMAGEIO_NO_ANIMATED_WEBP, "IMAGEIO_NO_ANIMATED_WEBP", "error", kExitUnavailable,
                "`--animate` to .webp, but this build's OpenImageIO writes WebP stills only"},
    CliCodeInfo{CliCode::BAKE_TOO_MANY_FRAMES, "BAKE_TOO_MANY_FRAMES", "error", kExitBadInput,
                "a baked MD2 would have more frames than the engines allow (512, or 1024 with `--q2pro`)"},
    CliCodeInfo{CliCode::ANIMATE_TOO_MANY_FRAMES, "ANIMATE_TOO_MANY_FRAMES", "error", kExitBadInput,
                "`--animate` would draw more frames than an animated image holds"},
    CliCodeInfo{CliCode::VAT_TOO_LARGE, "VAT_TOO_LARGE", "error", kExitBadInput,
                "a vertex animation texture would be taller than its largest side"},
    CliCodeInfo{
        CliCode::GLTF_DRACO_SKIPPED, "GLTF_DRACO_SKIPPED", "warning", kExitOk,
        "`--compress draco` on an animated model: Draco cannot hold morph targets, so the mesh is written plain"},
    CliCodeInfo{CliCode::GAME_PAK_SKIPPED, "GAME_PAK_SKIPPED", "warning", kExitOk,
                "a game folder's PAK archive could not be read; its files are not used for skins or the palette"},
    CliCodeInfo{CliCode::SKIN_UNREADABLE, "SKIN_UNREADABLE", "warning", kExitOk,
                "a skin image could not be read (the system's reason): the model is converted without it; an error "
                "(exit 2) with `--strict`"},
    CliCodeInfo{CliCode::PLAYER_MODEL_SKIPPED, "PLAYER_MODEL_SKIPPED", "note", kExitOk,
                "a player folder holds a model that is not the player's (a stray copy such as `tris (1).md2`): it is "
                "converted only when named"},
    CliCodeInfo{CliCode::PLAYER_IMAGE_SKIPPED, "PLAYER_IMAGE_SKIPPED", "note", kExitOk,
                "an image in a player folder is not one of its skins: another format of a skin the source ports "
                "would not show, or a picture whose aspect ratio is not the skin's (a screenshot)"},
    CliCodeInfo{CliCode::CATALOG_VIEWER_MISSING, "CATALOG_VIEWER_MISSING", "error", kExitUsage,
                "`catalog --viewer DIR`: DIR is not a copy of the three npm package (a file the 3D view needs, such as "
                "`build/three.module.js` or `examples/jsm/loaders/GLTFLoader.js`, is missing); nothing is written"},
};

}  // namespace

std::span<const CliCodeInfo> cli_codes() { return kCodes; }

const CliCodeInfo& cli_code_info(CliCode code) {
  for (const CliCodeInfo& c : kCodes)
    if (c.code == code) return c;
  return kCodes[0];  // unreachable: every enumerator has a row (a test checks)
}

std::ostream& report_code(std::ostream& os, std::string_view file, CliCode code, std::optional<uint64_t> offset,
                          bool promoted) {
  const CliCodeInfo& c = cli_code_info(code);
  os << file;
  if (offset) os << ":@" << *offset;
  return os << ": " << (promoted ? std::string_view("error") : c.severity) << '[' << c.name << "]: ";
}

bool is_error_line(std::string_view line) { return line.find(": error[") != std::string_view::npos; }

std::string cli_codes_markdown() {
  std::ostringstream md;
  md << "| code | severity | exit | meaning |\n| --- | --- | --- | --- |\n";
  for (const CliCodeInfo& c : kCodes)
    md << "| `" << c.name << "` | " << c.severity << " | " << c.exit << " | " << c.meaning << " |\n";
  return md.str();
}

}  // namespace md2tool
