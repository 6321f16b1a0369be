// The subcommands. Each has an options struct that owns its defaults (the flags and --help
// read the same values), a register function that declares its flags, and a run function.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "batch.hpp"
#include "inputs.hpp"
#include "md2/md2.hpp"

namespace CLI {
class App;
}

namespace md2tool {

struct PlayerFolder;

// Player folders: --no-weapon leaves the weapon out; --weapon NAME draws w_NAME.md2 instead.
struct WeaponArgs {
  bool no_weapon = false;
  std::string weapon;
};

// What one input's job read and wrote, for the batch summary.
struct JobStats {
  uint64_t bytes_in = 0, bytes_out = 0;
  uint32_t warnings = 0;
  std::vector<std::string> outputs;
  // glTF/OBJ -> MD2: what fitting changed (--json's "fit"); empty when nothing was fitted.
  std::vector<std::pair<std::string, double>> fit;
  // Exit 3 for this input alone (a skin only OpenImageIO reads, its module missing): the batch
  // goes on, where a missing feature every input needs (OpenGL) stops it.
  bool unavailable_here = false;
};

struct Context {
  std::ostream& out;
  std::ostream& err;
  int verbosity = 0;                        // -q: -1, -v: 1
  uint64_t max_output = uint64_t{1} << 30;  // --max-output: the largest file md2tool writes
  JobStats* stats = nullptr;                // set for a batch job
  bool progress = false;                    // stderr is a terminal: a batch may draw a progress bar
  unsigned threads = 1;                     // threads one job may use: a batch of one, the cores
};

// ---- shared helpers (cli.cpp; promote and has_error in resolve.cpp)
// file:@offset: severity[CODE]: message, one line each.
void print_diagnostics(std::ostream& os, const std::string& file, const std::vector<md2::Diagnostic>& diags);
// --strict: warnings become errors.
void promote(std::vector<md2::Diagnostic>& diags, bool strict);
bool has_error(const std::vector<md2::Diagnostic>& diags);
// The same to ctx.err, errors only under -q.
void report_diagnostics(const Context& ctx, const std::string& file, const std::vector<md2::Diagnostic>& diags);
const char* clip_mode_name(md2::ClipMode m);
// The --clips values: auto, stem, q2player, none.
std::vector<std::string> clip_mode_names();
md2::ClipMode parse_clip_mode(const std::string& name);  // name is one of clip_mode_names()

// Reads and decodes one MD2 file.
struct Loaded {
  md2::DecodeResult result;
  std::string read_error;  // set when the file could not be read
  bool ok() const { return read_error.empty() && result.ok(); }
};
Loaded load_md2(const Input& in, bool strict, const Context& ctx);
// Prints a read error or the decode diagnostics (errors only when quiet).
void report_load(const Context& ctx, const std::string& file, const Loaded& loaded);
// -o names one output file: false (and a usage message) when it is given with several inputs.
bool one_output(const std::string& output, std::size_t inputs, const Context& ctx);
// Where an input's outputs go: --out-dir (or ".") / its mirrored path, the folders created;
// "" after printing error[IO_WRITE] when a folder cannot be made.
std::filesystem::path output_base(const std::string& out_dir, const Input& in, const Context& ctx);

// Clips for a model from --clips (a mode or a clips file) at `fps`; false when a clips file
// cannot be read or has errors (printed).
bool is_clip_mode(const std::string& s);
bool resolve_clips(const std::string& clips, float fps, const md2::Model& m, const Context& ctx,
                   std::vector<md2::Clip>& out);
// Skin images as PNG: --skin files, else the lookup beside the model and in --game-dir.
// Warnings are printed; false when --strict turned one into an error.
struct SkinArgs {
  const std::vector<std::string>& files;
  const std::string& game_dir;
  bool strict;
  const std::string* palette = nullptr;  // --palette: for PCX skins that carry none
};
// A model inside a PAK finds its skins inside that PAK (it acts as the game folder); a
// player's body takes every skin of its folder (player.hpp). -v says which game folder.
// Each returns an exit code: kExitOk, kExitBadInput, or kExitUnavailable for a skin only
// OpenImageIO reads when its module cannot be loaded.
struct GameDir;
// The palette a PCX without one of its own is drawn in, and a truecolour skin quantised to:
// --palette, else the game folder's pics/colormap.pcx (its pak*.pak first, as id's file system
// searches), else the built-in Quake 2 palette. A --palette that is not a palette is an error
// (reported; nullopt: the input fails); a broken colormap.pcx a warning (an error with --strict).
std::optional<md2::Palette> engine_palette(const SkinArgs& args, const GameDir& game, const Context& ctx);
// `found`, when given, gets the lookup itself (each skin's file and the lookup's diagnostics),
// for a caller that shows how the skins were found (catalog).
struct SkinLookup;
int resolve_skins(const SkinArgs& args, const Input& model, const md2::DecodeResult& decoded, const Context& ctx,
                  std::vector<md2::GltfSkin>& out, SkinLookup* found = nullptr);
// A player's weapon: the folder's weapon.* image, else the skins its MD2 names.
int resolve_weapon_skins(const SkinArgs& args, const Input& weapon, const md2::DecodeResult& decoded,
                         const PlayerFolder& player, const Context& ctx, std::vector<md2::GltfSkin>& out);

// Writes several files all or nothing: each one atomically; when one fails, those already
// written by this set are removed (an OBJ sequence, a .gltf with its .bin and PNGs).
class OutputSet {
 public:
  explicit OutputSet(const Context& ctx) : ctx_(ctx) {}
  // False after printing error[IO_WRITE] and removing what the set wrote.
  bool put(const std::filesystem::path& path, std::span<const std::span<const std::byte>> pieces);
  bool put(const std::filesystem::path& path, std::span<const std::byte> bytes);
  const std::vector<std::filesystem::path>& written() const { return written_; }

 private:
  const Context& ctx_;
  std::vector<std::filesystem::path> written_;
};

// glTF outputs: names the .bin and the PNGs beside a .gltf (nothing for a .glb), and lists the
// files to write, side files first: images that the writer shares are listed once.
void name_gltf_files(const std::filesystem::path& out, std::size_t skins, md2::GltfOptions& g);
struct OutFile {
  std::filesystem::path path;
  std::vector<std::span<const std::byte>> pieces;
};
std::vector<OutFile> gltf_files(const std::filesystem::path& out, const md2::GltfOptions& g,
                                const md2::GltfOutput& written, const std::vector<md2::GltfSkin>& skins);

// ---- md2tool info
struct InfoOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  bool json = false;
  bool strict = false;
  bool frames = false;
  std::string clips = "auto";
};
CLI::App* register_info(CLI::App& app, InfoOptions& o);
int run_info(const InfoOptions& o, Context& ctx);

// ---- md2tool convert
struct ConvertOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  std::string output;   // -o: one input only; .glb or .gltf
  std::string out_dir;  // --out-dir: <stem>.<format> for each input
  std::string format = "glb";
  std::string clips = "auto";  // a clip mode or a clips file
  float fps = 10.0f;
  std::string interpolation = "linear";
  uint32_t base_frame = 0;
  std::string uv = "skin";
  float scale = 1.0f / 32.0f;
  std::string game_dir;
  std::vector<std::string> skins;
  std::string weights = "sparse";
  bool quantize = false;                // KHR_mesh_quantization
  std::string compress = "none";        // none, meshopt (EXT_meshopt_compression), draco (static output)
  std::string target_normals = "keep";  // keep, drop
  bool strict = false;
  int64_t frame = -1;       // --frame: OBJ's frame (default 0); glTF: one static frame, no animation
  bool all_frames = false;  // OBJ: every keyframe, unbaked
  std::string palette;      // --palette FILE
  WeaponArgs weapon;        // player folders: --no-weapon, --weapon NAME
  // The reverse direction: glTF (.glb, .gltf) or OBJ sequence inputs -> MD2 (cmd_import.cpp).
  std::string sample = "fps";  // fps: at --fps; keys: at each animation's keyframes
  std::string mesh;            // --mesh NAME: only that mesh (or node)
  std::string skin_format;     // pcx, png, tga; empty: --skin-path's extension, else pcx
  std::string skin_size;       // WxH; empty: the texture's own size
  std::string skin_path;       // the skin name stored in the MD2
  bool dither = false;         // PCX: Floyd-Steinberg into the palette
  // Fitting (import_fit.cpp): on unless --no-fit; to the engines --engines names.
  bool no_fit = false;
  std::vector<std::string> engines = {"quake2", "yamagi", "q2pro"};
  uint32_t max_triangles = 0, max_vertices = 0;  // tighter targets; 0: the engines' own
  std::string merge_animations = "none";         // glTF input: none, stem, all
};
CLI::App* register_convert(CLI::App& app, ConvertOptions& o);
int run_convert(const ConvertOptions& o, Context& ctx);
// One glTF or OBJ input to an MD2 (and its skin) at `out`; an exit code.
int convert_to_md2(const ConvertOptions& o, const Input& input, const std::filesystem::path& out, Context& ctx);
bool valid_skin_size(const std::string& s);  // empty or WxH within the image limits
// An MD2 (and a player's weapon) with its clips and skins to a .glb or .gltf at `out_path`, as
// convert writes it (catalog calls it too); an exit code.
// `aside`: the model's skins still to be resolved (cmd_convert.cpp), in place of `skins`: the
// writer resolves them on a helper thread beside the encoding, or when it writes the materials.
struct Weapon;
struct SkinsAside;
int convert_gltf(const ConvertOptions& o, const Input& input, const md2::Model& m, std::vector<md2::Clip> clips,
                 const std::vector<md2::GltfSkin>& skins, const std::optional<Weapon>& weapon,
                 const std::filesystem::path& out_path, Context& ctx, SkinsAside* aside = nullptr);

// ---- md2tool bake-frames
struct BakeOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  std::string format = "obj";  // obj (a sequence), gltf (a flipbook .glb/.gltf), md2, vat
  std::string output;          // -o for gltf/md2 with one input
  std::string out_dir = ".";
  double rate = 0;                  // output frames per second; 0: from --frame-time
  std::string frame_time;           // e.g. 33ms, 0.033s; default 1/30 s
  std::string anim_time = "100ms";  // time between keyframes (clips files: 1000 / fps)
  std::string clips = "auto";
  std::vector<std::string> only;  // --clip NAME
  bool q2pro = false;
  bool json = false;
  bool strict = false;
  float scale = 1.0f / 32.0f;
  std::string game_dir;
  std::vector<std::string> skins;
  std::string palette;                // --palette FILE
  WeaponArgs weapon;                  // player folders: the weapon is baked beside the body
  std::string vat_mode = "absolute";  // --format vat: absolute, offset
  std::string vat_format = "exr";     // exr, png16, png8
  uint32_t vat_max_width = 8192;
  bool vat_flags_given = false;  // any --vat-* flag (set once parsed; an error without --format vat)
};
CLI::App* register_bake(CLI::App& app, BakeOptions& o);
int run_bake(const BakeOptions& o, Context& ctx);

// ---- md2tool render-thumbnail
struct RenderCmdOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  std::string output;  // -o: one input only; its extension is the format
  std::string format;  // --format EXT for --out-dir outputs (default png, gif with --animate)
  int quality = 90;    // --quality: JPEG and WebP
  std::string out_dir = ".";
  std::string size = "256x256";
  std::string background = "#3b4049";  // or "transparent"
  float yaw = md2::RenderOptions{}.yaw;
  float pitch = md2::RenderOptions{}.pitch;
  bool ortho = false;
  bool no_texture = false;
  uint32_t frame = 0;
  std::string clip;  // --clip NAME: with --time, or --sheet
  double time = 0;   // seconds into the clip
  bool sheet = false;
  uint32_t columns = 0;  // 0: about square
  std::string clips = "auto";
  std::string game_dir;
  std::vector<std::string> skins;
  bool strict = false;
  std::string palette;     // --palette FILE
  std::string variant;     // --variant NAME: the skin drawn
  bool variants = false;   // --sheet --variants: one cell per skin
  bool animate = false;    // --animate: an animated GIF
  double rate = 0;         // --rate: frames a second of the animation (0: the clip's)
  bool all_clips = false;  // --all-clips: every clip in turn
  WeaponArgs weapon;
};
CLI::App* register_render(CLI::App& app, RenderCmdOptions& o);
int run_render(const RenderCmdOptions& o, Context& ctx);

// ---- md2tool catalog (cmd_catalog.cpp, catalog_*.cpp)
struct CatalogOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  std::string output;        // -o SITE: the folder the site is written in
  uint32_t size = 256;       // the still's side in pixels (the index shows it at 64)
  uint32_t anim_size = 160;  // the animated preview's side
  bool no_animation = false;
  std::string compress = "none";  // the .glb: none or meshopt
  std::string clips = "auto";
  std::string game_dir;
  std::string palette;
  bool strict = false;
  bool force = false;  // redraw and reconvert every model, whatever the manifest says
  std::string viewer;  // --viewer DIR: a copy of the three npm package; empty: pages without a 3D view
};
CLI::App* register_catalog(CLI::App& app, CatalogOptions& o);
int run_catalog(const CatalogOptions& o, Context& ctx);

// ---- md2tool make-sample
struct SampleOptions {
  std::string out_dir = "sample";
  bool player = false;  // --player: players/robot/ as a Quake 2 player folder
};
CLI::App* register_sample(CLI::App& app, SampleOptions& o);
int run_sample(const SampleOptions& o, Context& ctx);

}  // namespace md2tool
