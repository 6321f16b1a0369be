// The command line's own codes: what md2tool itself reports about files, flags and the machine
// (the library's codes, about bytes, are md2::Code in docs/diagnostics.md). One table holds each
// code's name, severity, exit code and meaning; report() prints every such line in the one shape
// `FILE[:@OFFSET]: severity[CODE]: message`, and docs/cli.md's list is generated from the table.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace md2tool {

// Documented exit codes (docs/cli.md).
enum Exit : int {
  kExitOk = 0,
  kExitUsage = 1,        // bad flags or arguments
  kExitBadInput = 2,     // an input could not be read or is not a valid MD2 (or failed --strict)
  kExitUnavailable = 3,  // a feature this build or machine lacks (e.g. no OpenGL)
  kExitCannotWrite = 4,  // an output could not be written
};

enum class CliCode {
  USAGE,
  IO_READ,
  IO_WRITE,
  INPUT_LIST,
  OUTPUT_COLLISION,
  GL_UNAVAILABLE,
  IMAGEIO_UNAVAILABLE,
  IMAGEIO_NO_ANIMATED_WEBP,
  BAKE_TOO_MANY_FRAMES,
  ANIMATE_TOO_MANY_FRAMES,
  VAT_TOO_LARGE,
  GLTF_DRACO_SKIPPED,
  GAME_PAK_SKIPPED,
  SKIN_UNREADABLE,
  PLAYER_MODEL_SKIPPED,
  PLAYER_IMAGE_SKIPPED,
  CATALOG_VIEWER_MISSING,
};

struct CliCodeInfo {
  CliCode code;
  std::string_view name;
  std::string_view severity;  // "error", "warning" or "note"
  int exit;                   // the exit code an error gives (kExitOk for a warning or a note)
  std::string_view meaning;   // one sentence, for docs/cli.md
};

std::span<const CliCodeInfo> cli_codes();
const CliCodeInfo& cli_code_info(CliCode code);

// Starts one line on `os`: "FILE: severity[CODE]: " (with ":@OFFSET" after FILE when the
// fault has a byte offset); the caller streams the message and the '\n'. FILE is "md2tool" for
// what belongs to no file (a flag).
// `promoted`: a warning that --strict made an error, printed as one.
std::ostream& report_code(std::ostream& os, std::string_view file, CliCode code, std::optional<uint64_t> offset = {},
                          bool promoted = false);

// Whether a printed line is an error (the tool's or the library's: ": error[CODE]: ").
bool is_error_line(std::string_view line);

// docs/cli.md's table of the codes (between its cli-codes markers).
std::string cli_codes_markdown();

}  // namespace md2tool
