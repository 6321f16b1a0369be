// md2tool library, core part: the MD2 model, limits and diagnostics, decode (and the engine
// verdicts), encode, expand, clips, bake, normals, OBJ text, PAK, PCX and palettes, the VAT
// layout, the OBJ sequence reader and build_model, the sample; with md2/content.hpp (included at
// the end), the rules of Quake 2 content: players, skin lookup, game folders. Standard library and GLM alone
// (libmd2-core); the build checks that no core file includes anything else.
//
// The library is pure: it takes bytes and returns values, and writers return bytes. It opens
// no file, prints nothing and reads no environment; tools/ owns all of that.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <type_traits>
#include <utility>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace md2 {

inline constexpr std::string_view kLibraryVersion = "0.1.0";

// ---------------------------------------------------------------------------------------------
// An allocator whose resize() leaves the new elements default-initialised, which for bytes and
// other trivial types means unwritten: for large buffers that are filled right after (a glTF's
// binary chunk), where zeroing first is a pass over megabytes that is thrown away.
template <typename T>
struct UninitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = UninitAllocator<U>;
  };
  UninitAllocator() = default;
  template <typename U>
  UninitAllocator(const UninitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
// Bytes that resize() does not zero (see UninitAllocator).
using Bytes = std::vector<std::byte, UninitAllocator<std::byte>>;

// ---------------------------------------------------------------------------------------------
// File layout constants (Quake 2 qfiles.h).
inline constexpr int32_t kIdent = 0x32504449;  // "IDP2" read as a little-endian int32
inline constexpr int32_t kVersion = 8;
inline constexpr std::size_t kHeaderSize = 68;  // 17 little-endian int32
inline constexpr std::size_t kSkinNameSize = 64;
inline constexpr std::size_t kStSize = 4;            // int16 s, t
inline constexpr std::size_t kTriangleSize = 12;     // uint16 xyz[3], st[3]
inline constexpr std::size_t kFrameHeaderSize = 40;  // scale[3], translate[3], name[16]
inline constexpr std::size_t kFrameNameSize = 16;
inline constexpr std::size_t kVertexSize = 4;  // x, y, z, normal index
inline constexpr int kNumNormals = 162;

// Hard limits of this decoder, beyond which a file is refused whatever the engine. They are
// set by the format itself (uint16 indices) or far above any engine so that no count from a
// file can make us allocate without bound. Engine limits are reported separately (engines()).
struct Limits {
  int32_t max_skins = 256;
  int32_t max_xyz = 65536;  // triangle xyz indices are uint16
  int32_t max_st = 65536;   // triangle st indices are uint16
  int32_t max_tris = 1 << 20;
  int32_t max_frames = 1 << 16;
  int32_t max_glcmds = 1 << 24;
  int32_t max_skin_size = 16384;  // width and height
};

// ---------------------------------------------------------------------------------------------
// Diagnostics are data: a stable code, a severity, exactly one byte offset, and arguments.
enum class Severity : uint8_t { note, warning, error };
std::string_view to_string(Severity);

enum class Code : uint16_t {
  // Structure: the file is refused.
  MD2_TRUNCATED_HEADER,
  MD2_BAD_IDENT,
  MD2_BAD_VERSION,
  MD2_NEGATIVE_COUNT,
  MD2_COUNT_OVER_LIMIT,
  MD2_EMPTY_SECTION,
  MD2_BAD_SKIN_SIZE,
  MD2_BAD_FRAMESIZE,
  MD2_SECTION_INSIDE_HEADER,
  MD2_SECTION_OUT_OF_BOUNDS,
  MD2_OFS_END_OUT_OF_BOUNDS,
  MD2_NO_USABLE_TRIANGLES,
  MD2_FRAME_NOT_FINITE,
  // Content: a warning with a defined repair.
  MD2_TRIANGLE_INDEX_OUT_OF_RANGE,
  MD2_NORMAL_INDEX_OUT_OF_RANGE,
  MD2_SKIN_NAME_UNTERMINATED,
  MD2_SKIN_NAME_NOT_PRINTABLE,
  MD2_SKIN_NAME_EMPTY,
  MD2_FRAME_NAME_NOT_PRINTABLE,
  MD2_GLCMD_OVERRUN,
  MD2_GLCMD_INDEX_OUT_OF_RANGE,
  MD2_GLCMD_UNTERMINATED,
  MD2_FRAMESIZE_PADDED,
  MD2_TRAILING_BYTES,
  // Oddities that engines accept: notes.
  MD2_NO_GLCMDS,
  MD2_DEGENERATE_TRIANGLE,
  MD2_EMPTY_FRAME_NAME,
  MD2_DUPLICATE_FRAME_NAME,
  MD2_ST_OUTSIDE_SKIN,
  MD2_ENGINE_LOADS,  // md2tool refuses the file, an engine registers it
  // Skins (convert): the offset is the skin name's in the MD2, or 0 in an image file.
  SKIN_NOT_FOUND,
  SKIN_PATH_REFUSED,
  SKIN_GUESSED,
  SKIN_NONE,
  IMAGE_PCX_BAD_HEADER,
  IMAGE_PCX_TRUNCATED,
  IMAGE_PCX_NO_PALETTE,
  IMAGE_UNSUPPORTED,
  IMAGE_PCX_PALETTE_UNMARKED,
  IMAGE_PCX_FALLBACK_PALETTE,
  PALETTE_BAD,
  SKIN_DUPLICATE,
  PLAYER_WEAPON_FRAMES,
  // Clips files (--clips FILE): the offset is the byte offset of the line.
  CLIPS_SYNTAX,
  CLIPS_RANGE,
  // Quake 2 PAK archives: the offset is in the PAK (an entry's is its directory record's).
  PAK_TRUNCATED_HEADER,
  PAK_BAD_IDENT,
  PAK_DIRECTORY_OUT_OF_RANGE,
  PAK_ENTRY_NAME_REFUSED,
  PAK_ENTRY_OUT_OF_RANGE,
  PAK_ENTRY_DUPLICATE,
  PAK_ENTRY_NOT_FOUND,
  // Import (glTF / OBJ -> MD2): the offset is the byte offset in the input file of what is
  // wrong when it is known (an accessor's data, an OBJ line), else 0.
  IMPORT_PARSE,
  IMPORT_URI_REFUSED,
  IMPORT_RESOURCE_MISSING,
  IMPORT_ACCESSOR_BAD,
  IMPORT_ACCESSOR_OUT_OF_BOUNDS,
  IMPORT_NODE_CYCLE,
  IMPORT_UNSUPPORTED,
  IMPORT_NO_GEOMETRY,
  IMPORT_OVER_LIMIT,
  IMPORT_OBJ_SYNTAX,
  IMPORT_OBJ_MISMATCH,
  IMPORT_MATERIALS_MERGED,
  IMPORT_ENGINE_REFUSES,
  IMPORT_ENGINE_WARNS,
  IMPORT_SKIN_PLAIN,
  IMPORT_FIT_SKIN,
  IMPORT_FIT_MESH,
  IMPORT_FIT_FRAMES,
  IMPORT_RIG_MISMATCH,
  IMPORT_ANIMATIONS_MERGED,
  IMPORT_ATLAS,
  IMPORT_ATLAS_SKIPPED,
};

struct CodeInfo {
  Code code;
  std::string_view name;     // the stable code, e.g. "MD2_SECTION_OUT_OF_BOUNDS"
  Severity severity;         // default severity (--strict promotes warnings)
  std::string_view message;  // template; {0}, {1}, ... are replaced by the arguments
  std::string_view repair;   // what the decoder does about it
};

// Every code, in enum order. docs/diagnostics.md is generated from this table.
std::span<const CodeInfo> diagnostic_table();
const CodeInfo& code_info(Code code);
std::string diagnostics_markdown();  // the text of docs/diagnostics.md

struct Diagnostic {
  Code code{};
  Severity severity = Severity::error;
  uint64_t offset = 0;  // byte offset in the file
  std::vector<std::string> args;
  bool operator==(const Diagnostic&) const = default;
};
std::string message(const Diagnostic& d);  // the table's template with the arguments filled in
// A diagnostic of `code` at `offset` with the table's severity for it.
Diagnostic diagnostic(Code code, uint64_t offset = 0, std::vector<std::string> args = {});

// ---------------------------------------------------------------------------------------------
// The decoded model. Plain values linked by uint32 indices.
struct Header {
  int32_t ident = 0, version = 0, skinwidth = 0, skinheight = 0, framesize = 0;
  int32_t num_skins = 0, num_xyz = 0, num_st = 0, num_tris = 0, num_glcmds = 0, num_frames = 0;
  int32_t ofs_skins = 0, ofs_st = 0, ofs_tris = 0, ofs_frames = 0, ofs_glcmds = 0, ofs_end = 0;
  bool operator==(const Header&) const = default;
};
// Byte offset of each header field, for diagnostics that point at the header.
namespace field {
inline constexpr uint64_t ident = 0, version = 4, skinwidth = 8, skinheight = 12, framesize = 16, num_skins = 20,
                          num_xyz = 24, num_st = 28, num_tris = 32, num_glcmds = 36, num_frames = 40, ofs_skins = 44,
                          ofs_st = 48, ofs_tris = 52, ofs_frames = 56, ofs_glcmds = 60, ofs_end = 64;
}

struct St {
  int16_t s = 0, t = 0;  // texel coordinates, signed
  bool operator==(const St&) const = default;
};
struct Triangle {
  std::array<uint16_t, 3> xyz{}, st{};
  bool operator==(const Triangle&) const = default;
};
struct Vertex {
  std::array<uint8_t, 3> v{};  // packed position
  uint8_t normal = 0;          // index into the 162-entry normal table
  bool operator==(const Vertex&) const = default;
};
struct Frame {
  glm::vec3 scale{1.0f}, translate{0.0f};
  std::string name;  // at most 15 characters in a file (16 with no terminator)
  std::vector<Vertex> verts;
  bool operator==(const Frame&) const = default;
};
struct GlVertex {
  float s = 0, t = 0;  // normalised texture coordinates
  uint32_t xyz = 0;
  bool operator==(const GlVertex&) const = default;
};
struct GlCmd {
  bool fan = false;  // false: triangle strip
  std::vector<GlVertex> verts;
  bool operator==(const GlCmd&) const = default;
};

struct Model {
  int32_t skinwidth = 0, skinheight = 0;
  uint32_t num_xyz = 0;  // vertices per frame
  std::vector<std::string> skins;
  std::vector<St> st;
  std::vector<Triangle> tris;
  std::vector<Frame> frames;
  std::vector<GlCmd> glcmds;
  bool operator==(const Model&) const = default;
};

// Position = byte * scale + translate, in Quake units (Z up). Inline: decoding calls it per
// vertex per frame.
inline glm::vec3 position(const Frame& frame, uint32_t vertex) {
  const Vertex& v = frame.verts[vertex];
  return glm::vec3(v.v[0], v.v[1], v.v[2]) * frame.scale + frame.translate;
}
// The unit normal for a table index; the zero vector for an index >= 162 (see the policy).
glm::vec3 normal(uint8_t index);
std::span<const glm::vec3> normal_table();
// The table index whose normal is closest to n (largest dot product).
uint8_t nearest_normal(glm::vec3 n);

struct Bounds {
  glm::vec3 min{0.0f}, max{0.0f};
  bool operator==(const Bounds&) const = default;
};
Bounds frame_bounds(const Frame& frame);
Bounds model_bounds(const Model& model);  // union over all frames

// ---------------------------------------------------------------------------------------------
// Engines: what each engine's own MD2 loader does with the file, from reading that loader at a
// pinned commit (docs/md2-format.md lists the rules and where each comes from).
enum class EngineOutcome : uint8_t {
  loads,          // registered and drawn as the file says
  loads_changed,  // registered and drawn, with something changed (counts cut, triangles
                  // dropped, frames read garbled)
  draws_nothing,  // registered with no error, nothing drawn
  refuses,        // an error the engine prints; the model is not used
  undefined,      // the engine reads or writes outside the file or its own memory
};
std::string_view to_string(EngineOutcome);  // "loads", "loads_changed", ...

// One rule of one engine that applies to the file.
struct EngineFinding {
  std::string_view rule;    // stable id, e.g. "skin_too_tall"
  EngineOutcome outcome{};  // what this rule alone makes the engine do
  std::string reason;       // the engine's message, or what it changes or reads
  std::string_view source;  // the engine's file and function, e.g. "ref_gl/gl_model.c Mod_LoadAliasModel"
};

struct EngineVerdict {
  std::string_view engine;              // "quake2", "yamagi", "q2pro"
  std::string_view renderer;            // empty when every renderer of the engine agrees, else e.g. "gl"
  EngineOutcome outcome{};              // the first rule that ends loading, else loads_changed or loads
  bool loads = false;                   // registered: loads, loads_changed or draws_nothing
  std::string reason;                   // the deciding finding's reason (changes joined); empty when clean
  std::string_view source;              // where the deciding rule is (the loader when clean)
  std::vector<EngineFinding> findings;  // every rule that applied, in the loader's order
  // Drawn as a model: what every file md2tool writes must be for every engine.
  bool draws() const { return outcome == EngineOutcome::loads || outcome == EngineOutcome::loads_changed; }
};

// How the game draws the file, which the bytes alone do not say.
struct EngineScene {
  // The entity gives the skin, as a player's body gets its folder's skin from the client's
  // info: a file with no skins of its own is still drawn (id's and Yamagi's software
  // renderers draw nothing for one otherwise).
  bool entity_skin = false;
};

// Every engine on the raw bytes, whether or not md2tool's decoder accepts them (decode() fills
// DecodeResult::engines with it; a file too short for a header is judged too).
std::vector<EngineVerdict> judge_engines(std::span<const std::byte> bytes, const EngineScene& scene = {});

// The rule tables, for the docs: one per engine renderer, in the order its loader checks.
struct EngineRuleInfo {
  std::string_view rule, source, condition, outcome, message;
};
struct EngineTableInfo {
  std::string_view engine, renderer, version, loader;
  std::vector<EngineRuleInfo> rules;
};
std::vector<EngineTableInfo> engine_tables();
std::string engine_rules_markdown();  // the generated part of docs/md2-format.md

// What an MD2 must stay within for every renderer of an engine to draw it: the constants its
// loader and renderers check, the same ones its rule table uses. glTF -> MD2 fits to them.
struct EngineLimits {
  uint32_t max_xyz = UINT32_MAX;      // id's ref_soft: 2002 (finalverts); MAX_VERTS 2048 elsewhere
  uint32_t max_tris = UINT32_MAX;     // q2pro: TESS_MAX_INDICES / 3
  uint32_t max_corners = UINT32_MAX;  // q2pro: distinct (xyz, s, t) corners, TESS_MAX_VERTICES
  uint32_t max_frames = UINT32_MAX;   // q2pro: MD2_MAX_FRAMES
  int32_t max_skin_width = INT32_MAX, max_skin_height = INT32_MAX;  // MAX_LBM_HEIGHT; MAX_TEXTURE_SIZE
  uint64_t max_file = UINT64_MAX;                                   // id: the 2 MiB alias hunk holds ofs_end bytes
};
// The engines md2tool knows: "quake2", "yamagi", "q2pro".
std::span<const std::string_view> engine_names();
// The tightest of each limit over `engines` (names from engine_names(); an unknown one is skipped).
EngineLimits engine_limits(std::span<const std::string> engines);

// ---------------------------------------------------------------------------------------------
// Decode.
struct DecodeOptions {
  bool strict = false;  // warnings become errors (and the model is refused)
  Limits limits{};
  // Judge the bytes by each engine's loader (DecodeResult::engines, and the MD2_ENGINE_LOADS
  // notes when md2tool refuses what an engine loads). Off, decode reads only what md2tool
  // needs: a refused header costs nothing past it (a sweep over every prefix of a file).
  bool judge_engines = true;
  EngineScene scene{};  // what the engines are judged drawing it as
};

struct DecodeResult {
  bool header_read = false;  // false when the file is shorter than a header
  Header header{};
  std::optional<Model> model;  // set when no error was found
  std::vector<Diagnostic> diagnostics;
  std::vector<EngineVerdict> engines;
  uint32_t dropped_triangles = 0;  // repaired away (see MD2_TRIANGLE_INDEX_OUT_OF_RANGE)
  uint64_t file_size = 0;
  bool ok() const { return model.has_value(); }
  std::size_t count(Severity s) const;
};

DecodeResult decode(std::span<const std::byte> bytes, const DecodeOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Encode: model -> bytes. decode(encode(m)).model == m for every model that decodes cleanly.
std::vector<std::byte> encode(const Model& model);
// Triangle-strip/fan commands for the GL renderers, built from the triangles.
std::vector<GlCmd> make_glcmds(const Model& model);
// Quantise one frame of float positions (Quake units) and normals to the packed format: the
// frame's own bounds give scale and translate, so the error is at most scale / 2 per axis.
Frame quantize_frame(std::string name, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);

// ---------------------------------------------------------------------------------------------
// Expand: MD2 indexes positions (xyz) and texture coordinates (st) separately per triangle
// corner; glTF needs one index. One output vertex per distinct (xyz, st) pair, in order of
// first use.
struct ExpandedMesh {
  std::vector<uint32_t> xyz;        // per output vertex: its MD2 vertex
  std::vector<uint16_t> st;         // per output vertex: its st index
  std::vector<uint32_t> indices;    // three per triangle, in the MD2's winding
  uint32_t degenerate_dropped = 0;  // triangles that repeat an xyz index (they draw nothing)
};
ExpandedMesh expand(const Model& model);

// ---------------------------------------------------------------------------------------------
// Clips: frames grouped into animations.
struct Clip {
  std::string name;
  uint32_t first = 0, last = 0;  // inclusive frame range
  float fps = 10.0f;             // Quake 2 runs animations at 10 Hz (100 ms frames)
  bool loop = true;              // a looping clip closes back onto its first frame
  bool operator==(const Clip&) const = default;
};

enum class ClipMode { automatic, stem, q2player, none };

// The frame name without its trailing digits: "stand01" -> "stand".
std::string_view frame_stem(std::string_view name);
// Consecutive frames with the same stem form a clip; a repeated stem gets a "_2" suffix.
std::vector<Clip> clips_by_stem(const Model& model);
// The Quake 2 player animations (198 frames).
std::vector<Clip> q2player_clips();
inline constexpr uint32_t kQ2PlayerFrames = 198;
// automatic: the player preset for a 198-frame model, stem grouping otherwise.
std::vector<Clip> make_clips(const Model& model, ClipMode mode);
// Clips whose name starts with "death" (or "crdeath") play once; the rest loop.
bool clip_loops_by_default(std::string_view name);

// Clips from a text file: one clip a line, `name first last [fps] [loop|once]`; '#' starts a
// comment. Ranges are checked against num_frames.
struct ClipsFileResult {
  std::vector<Clip> clips;
  std::vector<Diagnostic> diagnostics;  // errors: the file is refused when any is present
};
ClipsFileResult parse_clips_file(std::string_view text, uint32_t num_frames);

// ---------------------------------------------------------------------------------------------
// Quake 2 PAK archives: "PACK", then the directory's offset and length (int32 LE); the
// directory holds 64-byte records (56-byte NUL-terminated name, int32 offset, int32 length).
// Pure, like the rest: the caller reads the header and the directory bytes and hands them in.
inline constexpr std::size_t kPakHeaderSize = 12, kPakRecordSize = 64, kPakNameSize = 56;
struct PakDirectory {
  uint64_t offset = 0, length = 0;
};
struct PakHeaderResult {
  std::optional<PakDirectory> directory;  // set when the header is usable
  std::optional<Diagnostic> error;        // PAK_TRUNCATED_HEADER, PAK_BAD_IDENT, PAK_DIRECTORY_OUT_OF_RANGE
};
// Checks the 12-byte header (`head` may be longer) and the directory's place in the file.
PakHeaderResult parse_pak_header(std::span<const std::byte> head, uint64_t file_size);

struct PakEntry {
  std::string name;  // as stored
  uint64_t offset = 0, length = 0;
  uint64_t record = 0;  // the directory record's offset in the PAK (for diagnostics)
};
struct PakIndex {
  // Usable entries in directory order. A refused entry (unsafe name, outside the file, a
  // repeated name) is left out with a warning, so nothing can read or write through it.
  std::vector<PakEntry> entries;
  std::vector<Diagnostic> diagnostics;
  // The entry named `name`, ASCII case-insensitively as Quake 2 looks files up; null if none.
  const PakEntry* find(std::string_view name) const;

  std::vector<std::pair<std::string, std::size_t>> by_name;  // lower-cased name -> entry, sorted
};
PakIndex parse_pak_directory(std::span<const std::byte> directory, const PakDirectory& where, uint64_t file_size);

// Why `name` is unsafe as a relative path inside a chosen folder, or "" when it is safe:
// empty, absolute ('/' or '\\' first, or a drive letter), a control character, or a '..'
// component ('/' and '\\' both separate). Used for PAK entries and MD2 skin names alike.
std::string_view unsafe_path_reason(std::string_view name);

// ---------------------------------------------------------------------------------------------
// A frame as float positions and normals in Quake units, one per MD2 vertex: a decoded keyframe
// or a baked in-between. A zero normal means unknown (an index >= 162).
struct FloatFrame {
  std::string name;
  std::vector<glm::vec3> positions, normals;
};
FloatFrame decode_frame(const Frame& frame);

// ---------------------------------------------------------------------------------------------
// Bake: in-between frames at a chosen rate, interpolated like the engine (positions lerped,
// normals lerped and renormalised).
// Output frames per keyframe interval = anim_time / frame_time, rounded to the nearest whole
// number, at least 1: 500 ms / 33 ms = 15.15 -> 15; 100 ms at 30 fps (33.3 ms) -> 3.
uint32_t steps_per_interval(double anim_time_ms, double frame_time_ms);

struct BakeSample {
  uint32_t a = 0, b = 0;  // keyframes (MD2 frame indices)
  float t = 0;            // 0: frame a; towards 1: frame b
};
struct BakedClip {
  std::string name;
  uint32_t keyframes = 0, steps = 1;  // steps: output frames per interval
  bool loop = true;
  std::vector<BakeSample> samples;  // the clip's output frames in order
};
// A looping clip's last interval runs back to its first frame (n keyframes -> n * steps frames);
// a once clip ends on its last keyframe ((n - 1) * steps + 1 frames).
BakedClip bake_clip(const Clip& clip, uint32_t steps);
FloatFrame bake_frame(const Model& model, const BakeSample& s);

// ---------------------------------------------------------------------------------------------
// OBJ: one frame as text. OBJ indexes positions and texcoords separately, so the MD2's own
// xyz/st indexing is written (`f v/vt/vn`); t is flipped for OBJ's bottom-left origin; axes and
// scale as the glTF writer (Y up, 1/32 m), faces counter-clockwise.
struct ObjOptions {
  float scale = 1.0f / 32.0f;
  std::string mtl_file;  // mtllib, empty: none
  std::string material = "skin";
};
std::string write_obj(const Model& model, const FloatFrame& frame, const ObjOptions& options);
// One material; texture empty: no map_Kd.
std::string write_mtl(const std::string& material, const std::string& texture);

// ---------------------------------------------------------------------------------------------
// Images: 8-bit paletted images, the form of Quake 2 skins.
struct IndexedImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> pixels;  // width * height palette indices
  std::array<std::array<uint8_t, 3>, 256> palette{};
  bool operator==(const IndexedImage&) const = default;
};
std::vector<std::byte> encode_pcx(const IndexedImage& image);

struct RgbaImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> pixels;  // width * height * 4, rows top to bottom
  bool operator==(const RgbaImage&) const = default;
};
RgbaImage to_rgba(const IndexedImage& image);

// 256 RGB colours: a PCX's own palette, a colormap.pcx's, or a raw .pal/.lmp.
using Palette = std::array<std::array<uint8_t, 3>, 256>;
// The standard Quake 2 palette (id's baseq2/pics/colormap.pcx), built in as data: the last
// resort for a PCX with no palette of its own (pcx_palette.cpp names its public source).
const Palette& quake2_palette();
struct PaletteResult {
  std::optional<Palette> palette;
  std::optional<Diagnostic> error;  // PALETTE_BAD
};
// A palette file: exactly 768 raw bytes (.pal, .lmp), or a PCX whose last 768 bytes are its
// palette (pics/colormap.pcx), read as the engine reads it.
PaletteResult parse_palette(std::span<const std::byte> bytes);

struct ImageResult {
  std::optional<RgbaImage> image;
  std::optional<Diagnostic> error;     // set when image is not
  std::vector<Diagnostic> notes;       // e.g. IMAGE_PCX_PALETTE_UNMARKED
  bool used_fallback_palette = false;  // a PCX with no palette of its own, decoded with `fallback`
};
inline constexpr uint32_t kMaxImageSize = 16384;  // width and height
// Quake 2 PCX: 8 bits, one plane, RLE. The palette is read as Quake 2's own loader reads it:
// when at least 768 bytes follow the image data, the file's last 768 bytes, whether or not the
// 0x0C marker precedes them (a note when it does not). With fewer, the image has no palette:
// it is decoded with `fallback` when given (used_fallback_palette), else IMAGE_PCX_NO_PALETTE.
ImageResult decode_pcx(std::span<const std::byte> bytes, const Palette* fallback = nullptr);
// The same, kept as its indices and palette (decode_pcx is this, then to_rgba): for a PCX that
// goes on to a palette PNG (encode_palette_png), with no RGBA in between.
struct IndexedResult {
  std::optional<IndexedImage> image;
  std::optional<Diagnostic> error;  // set when image is not
  std::vector<Diagnostic> notes;
  bool used_fallback_palette = false;
};
IndexedResult decode_pcx_indexed(std::span<const std::byte> bytes, const Palette* fallback = nullptr);
// A PCX's width and height from its header, checked as decode_pcx checks it, before any pixel
// is read; nothing for a header decode_pcx refuses.
std::optional<std::array<uint32_t, 2>> pcx_size(std::span<const std::byte> bytes);
// Whether bytes are a PCX as decode_image tells one (its first byte, the manufacturer 0x0A).
inline bool is_pcx(std::span<const std::byte> bytes) { return !bytes.empty() && bytes[0] == std::byte{0x0A}; }

// The glTF position of a vertex of a frame, as write_gltf places it.
glm::vec3 gltf_position(const Frame& frame, uint32_t vertex, float scale);
// Quake is Z-up with +X forward; glTF is Y-up with +Z forward and +X left, so glTF (x, y, z) =
// Quake (y, z, x): a rotation, so the winding is kept. Inline: the writers call it per vertex
// per frame. The one home of the axes.
inline glm::vec3 gltf_direction(glm::vec3 quake) { return {quake.y, quake.z, quake.x}; }
// The inverse: Quake (x, y, z) = glTF (z, x, y).
inline glm::vec3 quake_direction(glm::vec3 gltf) { return {gltf.z, gltf.x, gltf.y}; }

// ---------------------------------------------------------------------------------------------
// Vertex animation textures (VAT), laid out as SideFX Labs' exporter writes them and Unity's,
// Unreal's and Godot's VAT shaders read them (docs/vat.md): one texel per MD2 vertex (its xyz
// index, so the copies a texture seam makes share a column) and one row per frame, the frames of
// every clip one after another. A frame of more vertices than max_width wraps onto
// rows_per_frame rows. Row 0 is the image's top row (glTF's and OpenEXR's first).
enum class VatMode : uint8_t { absolute, offset };  // positions, or offsets from the base mesh

struct VatOptions {
  float scale = 1.0f / 32.0f;  // metres per Quake unit, glTF axes: as the glTF writer
  VatMode mode = VatMode::absolute;
  uint32_t max_width = 8192;
};

struct VatLayout {
  uint32_t vertices = 0, frames = 0, width = 0, rows_per_frame = 0, height = 0;
  // The texel centre of a vertex in frame 0, as TEXCOORD_1 holds it; frame f is
  // f * rows_per_frame / height further down.
  glm::vec2 texcoord(uint32_t vertex) const;
  std::size_t texel(uint32_t frame, uint32_t vertex) const;  // index of its texel, row-major
};
// vertices, frames and max_width count as at least 1; a height past uint32 saturates.
VatLayout vat_layout(uint32_t vertices, uint32_t frames, uint32_t max_width);
// The largest texture side make_vat fills: what desktop GPUs sample (WebGL 2 guarantees 2048).
constexpr uint32_t kVatMaxSide = 16384;

struct Vat {
  VatLayout layout;
  VatMode mode = VatMode::absolute;
  // RGBA float texels, width * height * 4, row 0 first. positions: glTF axes and metres (or the
  // offset from `base`), A = 1. normals: unit normals packed as n * 0.5 + 0.5, A = 1; a normal
  // the bake left zero (opposite normals cancelling) is the mean of its faces'. Texels past the
  // last vertex of a wrapped frame are 0.
  std::vector<float> positions, normals;
  glm::vec3 min{0.0f}, max{0.0f};  // per-axis bounds of the stored positions (or offsets)
  FloatFrame base;                 // the static mesh: the first frame, Quake units
};
// frames: every baked frame in row order (at least one), each with model.num_xyz positions.
// A layout taller or wider than kVatMaxSide gives a Vat with that layout and no texels: check
// vat_layout first.
Vat make_vat(const Model& model, std::span<const FloatFrame> frames, const VatOptions& options);

// Texels remapped into [0, 1] per channel, (x - min) / (max - min) (0 where an axis has no
// extent; alpha is 1), and rounded to `levels` steps: 255 for 8-bit, 65535 for 16-bit images.
std::vector<uint16_t> vat_quantize(std::span<const float> texels, glm::vec3 min, glm::vec3 max, uint32_t levels);

// ---------------------------------------------------------------------------------------------
// Import: glTF 2.0 and OBJ sequences back to MD2 (docs/import.md). A reader gives an
// ImportedMesh, the neutral form of an animated triangle mesh in Quake axes and units;
// build_model welds, quantises and lays it out as an MD2.
// A material of an imported mesh, as its base colour: a texture (the file's bytes) times a
// factor, or the factor alone.
struct ImportMaterial {
  std::string name;
  std::array<float, 4> factor{1.0f, 1.0f, 1.0f, 1.0f};  // baseColorFactor, linear RGBA
  std::vector<std::byte> image;                         // the base colour texture's file bytes; empty: none
  std::string image_name;                               // its URI or name
  int image_index = -1;                                 // the source's image: materials sharing it share the texture
  // How the texture's sampler wraps texcoords past 0..1, on s and on t (glTF's wrapS, wrapT).
  enum class Wrap : uint8_t { repeat, clamp, mirror };
  std::array<Wrap, 2> wrap{Wrap::repeat, Wrap::repeat};
};

struct ImportedMesh {
  std::vector<glm::vec2> texcoords;  // per vertex, (0, 0) the image's top-left as glTF's
  std::vector<uint32_t> indices;     // three per triangle, in the source's (glTF) winding
  // Per frame, one position per vertex (Quake units, Z up) and one normal per vertex, or no
  // normals when the source has none (build_model computes them).
  std::vector<FloatFrame> frames;
  std::vector<Clip> clips;        // frame ranges, the frames named by build_model
  std::vector<std::byte> image;   // the base colour texture's file bytes; empty: none
  std::string image_name;         // its URI or name (messages, the default skin name)
  std::vector<Diagnostic> notes;  // warnings on the way (e.g. IMPORT_MATERIALS_MERGED)
  // Every material the triangles use (glTF; empty for an OBJ sequence), each vertex's (an index
  // into materials; empty with materials) and COLOR_0 per vertex (linear RGBA; empty when no
  // part has it). image above is the first textured material's: atlas_materials
  // (md2/image.hpp) packs them all into one.
  std::vector<ImportMaterial> materials;
  std::vector<uint32_t> vertex_material;
  std::vector<glm::vec4> colours;
};
struct ImportResult {
  std::optional<ImportedMesh> mesh;  // set when no error was found
  std::vector<Diagnostic> diagnostics;
};

// Vertices x frames of one import (~400 MB of float frames; the largest corpus model is 0.4 M):
// more is IMPORT_OVER_LIMIT before the frames are built, for one file and for parts merged.
inline constexpr uint64_t kMaxImportVertexFrames = uint64_t{1} << 24;

enum class SampleMode : uint8_t { fps, keys };
// How glTF animations become clips: each its own; those sharing a name stem played together
// (the name after its last '|', less a trailing Blender copy number ".001": "Armature|walk"
// and "Face|walk", "walk" and "walk.001"); or all of them as one clip.
enum class AnimationMerge : uint8_t { none, stem, all };
struct ImportOptions {
  float scale = 1.0f / 32.0f;           // metres per Quake unit, as convert writes: positions / scale
  float fps = 10.0f;                    // samples per second of each animation (SampleMode::fps)
  SampleMode sample = SampleMode::fps;  // keys: at each keyframe time of the animation's channels
  std::string mesh{};                   // only nodes whose mesh (or node) has this name; empty: every mesh
  uint32_t max_frames = 1u << 16;       // more samples than this in all: IMPORT_OVER_LIMIT
  uint64_t max_vertices = 1u << 20;     // source vertices over all primitives
  AnimationMerge merge_animations = AnimationMerge::none;
};

// An OBJ sequence, one text a frame in order (v, vt, vn, f; faces fanned into triangles): every
// frame must have the same faces and texcoords, only positions and normals may change.
// Y up and 1/scale as convert writes OBJ. image_name is the first `mtllib`'s file name (the
// caller reads it and takes its map_Kd as the skin); image stays empty. One clip holds every
// frame, at options.fps, named after names[0] without its _NNNN and extension.
ImportResult import_obj_sequence(std::span<const std::string_view> frames, std::span<const std::string_view> names,
                                 const ImportOptions& options);

// Several imports of one mesh (one glTF file per move, as Mixamo and Blender's per-action
// exports give them) as one: every part must have the first's vertices, triangles and
// texcoords (IMPORT_RIG_MISMATCH naming the part and what differs, else); their frames follow
// one another, each part's clips moved by the frames before it. A part with a single clip gets
// its `stem` as the clip's name (idle.glb, walk.glb -> idle, walk); a part with several keeps
// their names. The texture and the notes are the first part's (notes of every part are kept).
struct ImportPart {
  ImportedMesh mesh;
  std::string name;  // in messages (the file)
  std::string stem;  // the name of its clip when it has one
};
ImportResult merge_imports(std::vector<ImportPart> parts);

struct BuildOptions {
  int32_t skin_width = 256, skin_height = 256;  // st = texcoord * size, rounded
  std::string skin_name;                        // empty: no skin name in the MD2
};
struct BuildResult {
  std::optional<Model> model;
  std::vector<Diagnostic> diagnostics;  // IMPORT_OVER_LIMIT past the format's own limits
};
// Welds vertices whose positions are equal in every frame into one MD2 vertex (in order of
// first use) and texcoords into st pairs, takes each frame's normals as the nearest of the 162
// (computed from the faces when the source has none), quantises each frame with its own
// bounds (quantize_frame), names frames <clip><N> (N from 1; a '_' before N when the clip name
// ends in a digit; at most 15 characters), and builds the glcmds.
BuildResult build_model(const ImportedMesh& mesh, const BuildOptions& options);
// The engines' verdicts on a model as encode() writes it.
std::vector<EngineVerdict> engine_verdicts(const Model& model);

Bounds float_frame_bounds(const FloatFrame& frame);
// The decoded positions (Quake units) of every vertex of frames first..last, in frame order:
// what Renderer::render fits for a still (first == last) or a clip. first <= last < frames.size().
std::vector<glm::vec3> frame_points(const Model& model, uint32_t first, uint32_t last);

// ---------------------------------------------------------------------------------------------
// The project's own animated sample: a small robot with stand, run, attack and death clips, a
// skin made by the same code, glcmds, and limits every engine accepts.
struct Sample {
  Model model;
  IndexedImage skin;
  // As a Quake 2 player (make-sample --player): a gun in the right hand, frame for frame with
  // the body, and its skin.
  Model weapon;
  IndexedImage weapon_skin;
};
Sample make_sample();

}  // namespace md2

#include "md2/content.hpp"
