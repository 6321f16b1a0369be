// The one table of diagnostic codes. docs/diagnostics.md is generated from it
// (`make docs`), and a test fails when the checked-in page is stale.
#include <cstddef>
#include <string>

#include "md2/core.hpp"

namespace md2 {
namespace {

using enum Severity;

constexpr CodeInfo kTable[] = {
    {Code::MD2_TRUNCATED_HEADER, "MD2_TRUNCATED_HEADER", error,
     "file is {0} bytes, shorter than the 68-byte MD2 header", "refused"},
    {Code::MD2_BAD_IDENT, "MD2_BAD_IDENT", error, "ident is {0}, not \"IDP2\"", "refused"},
    {Code::MD2_BAD_VERSION, "MD2_BAD_VERSION", error, "version is {0}, not 8", "refused"},
    {Code::MD2_NEGATIVE_COUNT, "MD2_NEGATIVE_COUNT", error, "{0} is negative ({1})", "refused"},
    {Code::MD2_COUNT_OVER_LIMIT, "MD2_COUNT_OVER_LIMIT", error, "{0} is {1}, over this decoder's limit of {2}",
     "refused"},
    {Code::MD2_EMPTY_SECTION, "MD2_EMPTY_SECTION", error, "{0} is 0: a model needs at least one",
     "refused (every engine refuses it too)"},
    {Code::MD2_BAD_SKIN_SIZE, "MD2_BAD_SKIN_SIZE", error, "skin size {0}x{1} is outside 1..{2}",
     "refused (texture coordinates divide by it)"},
    {Code::MD2_BAD_FRAMESIZE, "MD2_BAD_FRAMESIZE", error, "framesize {0} is less than 40 + 4 * num_xyz = {1}",
     "refused"},
    {Code::MD2_SECTION_INSIDE_HEADER, "MD2_SECTION_INSIDE_HEADER", error,
     "{0} section starts at {1}, before the end of the 68-byte header", "refused"},
    {Code::MD2_SECTION_OUT_OF_BOUNDS, "MD2_SECTION_OUT_OF_BOUNDS", error,
     "{0} section [{1}, {2}) ends past the end of the file ({3} bytes)", "refused"},
    {Code::MD2_OFS_END_OUT_OF_BOUNDS, "MD2_OFS_END_OUT_OF_BOUNDS", error,
     "ofs_end {0} is outside the file ({1} bytes); it may be truncated", "refused"},
    {Code::MD2_NO_USABLE_TRIANGLES, "MD2_NO_USABLE_TRIANGLES", error,
     "all {0} triangles were dropped for out-of-range indices", "refused"},
    {Code::MD2_FRAME_NOT_FINITE, "MD2_FRAME_NOT_FINITE", error,
     "frame {0} has a scale or translate that is not finite or puts a position beyond 1e30", "refused"},
    {Code::MD2_TRIANGLE_INDEX_OUT_OF_RANGE, "MD2_TRIANGLE_INDEX_OUT_OF_RANGE", warning,
     "{0} triangles index past num_xyz ({1}) or num_st ({2}); first is triangle {3}",
     "each such triangle is dropped and counted (as q2pro does)"},
    {Code::MD2_NORMAL_INDEX_OUT_OF_RANGE, "MD2_NORMAL_INDEX_OUT_OF_RANGE", warning,
     "{0} vertices have a normal index >= 162; first is frame {1} vertex {2}", "that vertex gets a zero normal"},
    {Code::MD2_SKIN_NAME_UNTERMINATED, "MD2_SKIN_NAME_UNTERMINATED", warning,
     "skin {0} has no terminating NUL in its 64 bytes", "the skin name is ignored"},
    {Code::MD2_SKIN_NAME_NOT_PRINTABLE, "MD2_SKIN_NAME_NOT_PRINTABLE", warning,
     "skin {0} has a non-printable byte 0x{1} in its name", "the skin name is ignored"},
    {Code::MD2_SKIN_NAME_EMPTY, "MD2_SKIN_NAME_EMPTY", warning, "skin {0} has an empty name",
     "the skin name is ignored"},
    {Code::MD2_FRAME_NAME_NOT_PRINTABLE, "MD2_FRAME_NAME_NOT_PRINTABLE", warning,
     "frame {0} has a non-printable byte 0x{1} in its name",
     "the name is cut at that byte (and the frame is named frameNNN if nothing is left)"},
    {Code::MD2_GLCMD_OVERRUN, "MD2_GLCMD_OVERRUN", warning,
     "glcmd with {0} vertices at int {1} runs past num_glcmds ({2})", "all glcmds are discarded; triangles are used"},
    {Code::MD2_GLCMD_INDEX_OUT_OF_RANGE, "MD2_GLCMD_INDEX_OUT_OF_RANGE", warning,
     "glcmd vertex index {0} is past num_xyz ({1})", "all glcmds are discarded; triangles are used"},
    {Code::MD2_GLCMD_UNTERMINATED, "MD2_GLCMD_UNTERMINATED", warning, "glcmd stream of {0} ints has no terminating 0",
     "all glcmds are discarded; triangles are used"},
    {Code::MD2_FRAMESIZE_PADDED, "MD2_FRAMESIZE_PADDED", warning, "framesize {0} is more than 40 + 4 * num_xyz = {1}",
     "framesize is used as the stride; the padding is skipped"},
    {Code::MD2_TRAILING_BYTES, "MD2_TRAILING_BYTES", warning, "{0} bytes after ofs_end {1}", "accepted and ignored"},
    {Code::MD2_NO_GLCMDS, "MD2_NO_GLCMDS", note, "no glcmds: the original Quake 2 renderer draws nothing",
     "triangles are used"},
    {Code::MD2_DEGENERATE_TRIANGLE, "MD2_DEGENERATE_TRIANGLE", note,
     "{0} triangles repeat a vertex; first is triangle {1}", "kept (they draw nothing)"},
    {Code::MD2_EMPTY_FRAME_NAME, "MD2_EMPTY_FRAME_NAME", note, "{0} frames have an empty name; first is frame {1}",
     "named frameNNN for clips"},
    {Code::MD2_DUPLICATE_FRAME_NAME, "MD2_DUPLICATE_FRAME_NAME", note,
     "{0} frames repeat an earlier frame's name; first is frame {1} ({2})", "kept"},
    {Code::MD2_ST_OUTSIDE_SKIN, "MD2_ST_OUTSIDE_SKIN", note,
     "{0} texture coordinates lie outside the {1}x{2} skin; first is st {3} ({4}, {5})", "kept (the texture repeats)"},
    {Code::MD2_ENGINE_LOADS, "MD2_ENGINE_LOADS", note, "md2tool refuses this file, but {0} {1}: {2} ({3})",
     "none (the file is still refused; the offset is that of md2tool's first error)"},
    {Code::SKIN_NOT_FOUND, "SKIN_NOT_FOUND", warning,
     "skin {0} ({1}) was not found in the model's folder or the game folder", "that skin is left out"},
    {Code::SKIN_PATH_REFUSED, "SKIN_PATH_REFUSED", warning,
     "skin {0} ({1}) leaves the allowed folders (absolute, '..', or a link outside)",
     "never read; that skin is left out"},
    {Code::SKIN_GUESSED, "SKIN_GUESSED", note, "no named skin was found; using {0} beside the model",
     "used as the first skin"},
    {Code::SKIN_NONE, "SKIN_NONE", warning, "no skin image was found for this model",
     "the material has no texture (never a dummy URI)"},
    {Code::IMAGE_PCX_BAD_HEADER, "IMAGE_PCX_BAD_HEADER", warning, "not an 8-bit single-plane RLE PCX ({0})",
     "the image is not used"},
    {Code::IMAGE_PCX_TRUNCATED, "IMAGE_PCX_TRUNCATED", warning, "PCX pixel data ends early at row {0}",
     "the image is not used"},
    {Code::IMAGE_PCX_NO_PALETTE, "IMAGE_PCX_NO_PALETTE", warning, "PCX has no 256-colour palette at its end",
     "the image is not used"},
    {Code::IMAGE_UNSUPPORTED, "IMAGE_UNSUPPORTED", warning, "image could not be decoded: {0}", "the image is not used"},
    {Code::IMAGE_PCX_PALETTE_UNMARKED, "IMAGE_PCX_PALETTE_UNMARKED", note,
     "the 768-byte palette at the end of the PCX has no 0x0C marker before it",
     "used, as Quake 2's loader uses the last 768 bytes without checking the marker"},
    {Code::IMAGE_PCX_FALLBACK_PALETTE, "IMAGE_PCX_FALLBACK_PALETTE", note,
     "PCX has no palette after its image data; decoded with {0}",
     "the engine's colours: --palette, else pics/colormap.pcx of the game folder, else the built-in Quake 2 palette"},
    {Code::PALETTE_BAD, "PALETTE_BAD", error, "not a palette ({0}): expected 768 raw bytes or a PCX with a palette",
     "refused"},
    {Code::SKIN_DUPLICATE, "SKIN_DUPLICATE", note, "skin {0} ({1}) is the same image as an earlier skin",
     "one variant is kept"},
    {Code::PLAYER_WEAPON_FRAMES, "PLAYER_WEAPON_FRAMES", warning, "the weapon has {0} frames and the body {1}",
     "the weapon holds its last frame past its own"},
    {Code::CLIPS_SYNTAX, "CLIPS_SYNTAX", error, "line {0}: expected `name first last [fps] [loop|once]`, got `{1}`",
     "refused"},
    {Code::CLIPS_RANGE, "CLIPS_RANGE", error, "line {0}: clip {1} frames {2}-{3} are outside 0-{4} or reversed",
     "refused"},
    {Code::PAK_TRUNCATED_HEADER, "PAK_TRUNCATED_HEADER", error,
     "file is {0} bytes, shorter than the 12-byte PAK header", "refused"},
    {Code::PAK_BAD_IDENT, "PAK_BAD_IDENT", error, "ident is {0}, not \"PACK\"", "refused"},
    {Code::PAK_DIRECTORY_OUT_OF_RANGE, "PAK_DIRECTORY_OUT_OF_RANGE", error,
     "directory [{0}, +{1}) is not a whole number of 64-byte entries inside the {2}-byte file", "refused"},
    {Code::PAK_ENTRY_NAME_REFUSED, "PAK_ENTRY_NAME_REFUSED", warning, "entry {0} name `{1}` is refused: {2}",
     "the entry is never read or written"},
    {Code::PAK_ENTRY_OUT_OF_RANGE, "PAK_ENTRY_OUT_OF_RANGE", warning,
     "entry {0} ({1}) [{2}, +{3}) lies outside the {4}-byte file", "the entry is never read"},
    {Code::PAK_ENTRY_DUPLICATE, "PAK_ENTRY_DUPLICATE", warning, "entry {0} ({1}) repeats the name of entry {2}",
     "the first is used, as Quake 2 does"},
    {Code::PAK_ENTRY_NOT_FOUND, "PAK_ENTRY_NOT_FOUND", error, "no usable entry named {0}", "nothing is read"},
    {Code::IMPORT_PARSE, "IMPORT_PARSE", error, "not a glTF 2.0 file that can be read: {0}", "refused"},
    {Code::IMPORT_URI_REFUSED, "IMPORT_URI_REFUSED", error, "{0} {1} is refused: {2}",
     "refused: buffers and images must lie inside the input's folder (no absolute path, '..' or link out of it)"},
    {Code::IMPORT_RESOURCE_MISSING, "IMPORT_RESOURCE_MISSING", error, "{0} {1} cannot be read: {2}", "refused"},
    {Code::IMPORT_ACCESSOR_BAD, "IMPORT_ACCESSOR_BAD", error, "accessor {0} ({1}): {2}", "refused"},
    {Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS, "IMPORT_ACCESSOR_OUT_OF_BOUNDS", error,
     "accessor {0} reads past its {1}: {2}", "refused before anything is allocated or read"},
    {Code::IMPORT_NODE_CYCLE, "IMPORT_NODE_CYCLE", error, "node {0} is its own ancestor, or has two parents",
     "refused"},
    {Code::IMPORT_UNSUPPORTED, "IMPORT_UNSUPPORTED", error, "{0} is not supported: {1}", "refused"},
    {Code::IMPORT_NO_GEOMETRY, "IMPORT_NO_GEOMETRY", error, "no triangles to convert{0}", "refused"},
    {Code::IMPORT_OVER_LIMIT, "IMPORT_OVER_LIMIT", error, "{0} {1} is over the limit of {2}",
     "refused (the MD2 format or this reader's bound)"},
    {Code::IMPORT_OBJ_SYNTAX, "IMPORT_OBJ_SYNTAX", error, "{0} line {1}: {2}", "refused"},
    {Code::IMPORT_OBJ_MISMATCH, "IMPORT_OBJ_MISMATCH", error, "{0}: {1} differs from the first frame's",
     "refused: an OBJ sequence must keep its faces and texcoords, only positions and normals move"},
    {Code::IMPORT_MATERIALS_MERGED, "IMPORT_MATERIALS_MERGED", warning,
     "{0} materials with their own textures: an MD2 has one skin layout, the first texture ({1}) is used",
     "the other primitives keep their texcoords on the first texture"},
    {Code::IMPORT_ENGINE_REFUSES, "IMPORT_ENGINE_REFUSES", error,
     "the engines it is written for would not draw the result: {0}", "nothing is written"},
    {Code::IMPORT_ENGINE_WARNS, "IMPORT_ENGINE_WARNS", warning, "{0} would not draw it: {1}",
     "written; --strict refuses it"},
    {Code::IMPORT_SKIN_PLAIN, "IMPORT_SKIN_PLAIN", warning,
     "the input has no usable base colour texture: a plain grey {0}x{1} skin is written",
     "written (the software renderers draw nothing for a model with no skin)"},
    {Code::IMPORT_FIT_SKIN, "IMPORT_FIT_SKIN", warning,
     "the skin is scaled from {0}x{1} to {2}x{3}, its aspect kept, to fit {4}",
     "written fitted; --strict refuses it, --no-fit keeps the size (and the engines' refusal)"},
    {Code::IMPORT_FIT_MESH, "IMPORT_FIT_MESH", warning,
     "the mesh is simplified from {0} triangles and {1} vertices to {2} and {3} to fit {4}; the surface moved at "
     "most {5} units ({6}% of the model's size) in any frame ({7})",
     "written fitted (UV seams kept; open borders too unless that cannot fit, then the sloppy simplifier as the "
     "last step); --strict refuses it, --no-fit keeps the mesh, --max-triangles and --max-vertices fit tighter"},
    {Code::IMPORT_FIT_FRAMES, "IMPORT_FIT_FRAMES", error, "{0} frames are over {1}",
     "refused (no frame is dropped): sample fewer with --fps, or choose the ranges with a clips file"},
    {Code::IMPORT_RIG_MISMATCH, "IMPORT_RIG_MISMATCH", error, "{0}: {1} differs from {2}'s",
     "refused: the files joined into one MD2 must hold one mesh (the same vertices, triangles and texcoords); "
     "only their animations may differ"},
    {Code::IMPORT_ANIMATIONS_MERGED, "IMPORT_ANIMATIONS_MERGED", note, "{0} animations play together as clip {1}: {2}",
     "--merge-animations: their channels are sampled at the same times, from the first key of any to the last"},
    {Code::IMPORT_ATLAS, "IMPORT_ATLAS", note, "{0} packed into one {1} skin, {2} ({3} flat colours{4})",
     "each material's texture region times its base colour factor, flat colours as swatches and vertex colours "
     "baked in, sized by its share of the surface with gutters; its texcoords remapped"},
    {Code::IMPORT_ATLAS_SKIPPED, "IMPORT_ATLAS_SKIPPED", warning, "the materials are not packed into one skin: {0}",
     "the first textured material's texture is the skin, as for one texture (the others sample it)"},
};

static_assert(std::size(kTable) == static_cast<std::size_t>(Code::IMPORT_ATLAS_SKIPPED) + 1,
              "every Code has one row, in enum order");

constexpr bool table_in_enum_order() {
  for (std::size_t i = 0; i < std::size(kTable); ++i)
    if (static_cast<std::size_t>(kTable[i].code) != i) return false;
  return true;
}
static_assert(table_in_enum_order());

}  // namespace

std::string_view to_string(Severity s) {
  switch (s) {
    case Severity::note:
      return "note";
    case Severity::warning:
      return "warning";
    case Severity::error:
      return "error";
  }
  return "error";
}

std::span<const CodeInfo> diagnostic_table() { return kTable; }

const CodeInfo& code_info(Code code) { return kTable[static_cast<std::size_t>(code)]; }

Diagnostic diagnostic(Code code, uint64_t offset, std::vector<std::string> args) {
  return {code, code_info(code).severity, offset, std::move(args)};
}

std::string message(const Diagnostic& d) {
  const std::string_view t = code_info(d.code).message;
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '{' && i + 2 < t.size() && t[i + 2] == '}' && t[i + 1] >= '0' && t[i + 1] <= '9') {
      const std::size_t k = static_cast<std::size_t>(t[i + 1] - '0');
      out += k < d.args.size() ? d.args[k] : std::string("?");
      i += 2;
    } else {
      out += t[i];
    }
  }
  return out;
}

std::string diagnostics_markdown() {
  std::string s =
      "# Diagnostics\n\n"
      "<!-- Generated from lib/src/core/common/diagnostics.cpp by `make docs`; do not edit by hand. -->\n\n"
      "Every finding of `md2tool` is one of these codes, with a severity, one byte offset in the\n"
      "file it is about (the MD2, a skin image or a clips file) and arguments. The CLI prints it\n"
      "as `file:@OFFSET: severity[CODE]: message`.\n"
      "`error` refuses the file; `warning` applies the repair shown and goes on (`--strict`\n"
      "makes warnings errors); `note` is an oddity that engines accept.\n\n"
      "| code | severity | message | what md2tool does |\n"
      "| --- | --- | --- | --- |\n";
  const auto cell = [&](std::string_view text) {
    for (char ch : text) {
      if (ch == '|') s += '\\';  // a pipe would end the table cell
      s += ch;
    }
  };
  for (const CodeInfo& c : kTable) {
    s += "| `";
    s += c.name;
    s += "` | ";
    s += to_string(c.severity);
    s += " | ";
    cell(c.message);
    s += " | ";
    cell(c.repair);
    s += " |\n";
  }
  return s;
}

}  // namespace md2
