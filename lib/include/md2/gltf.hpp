// md2tool library, glTF part: the glTF 2.0 writer (tinygltf, meshoptimizer, Draco behind it)
// and the glTF reader back to an ImportedMesh. Builds on the core.
#pragma once

#include <functional>

#include "md2/core.hpp"

namespace md2 {

// ---------------------------------------------------------------------------------------------
// glTF 2.0 writer (tinygltf lives behind this one stage). Quake is Z-up with +X forward; glTF
// is Y-up with +Z forward and +X left, so glTF (x, y, z) = scale * Quake (y, z, x): a rotation,
// so the winding is kept, and Quake's clockwise front faces become counter-clockwise.
enum class UvMode { skin, engine };  // st / size, or (st + 0.5) / size as the GL renderers draw
enum class Interpolation { linear, step };
enum class WeightsLayout { sparse, dense };

// Compact output. quantize: KHR_mesh_quantization — positions and position deltas int16 (one
// uniform dequantisation scale and the offset in the node transform), normals and normal
// deltas int8 normalised, texcoords uint16 normalised (float when a coordinate lies outside
// [0, 1]). meshopt (implies quantize): EXT_meshopt_compression on every buffer view but the
// images, vertex order optimised first, the base normals octahedral-filtered; required, with an
// empty fallback buffer. draco: KHR_draco_mesh_compression of the base primitive, for output
// without morph targets only (the extension cannot hold them); with targets it is not applied
// and GltfStats::draco_skipped says so.
enum class GltfCompression : uint8_t { none, meshopt, draco };

struct GltfOptions {
  float scale = 1.0f / 32.0f;  // metres per Quake unit: a 56-unit player is 1.75 m
  bool quantize = false;
  GltfCompression compression = GltfCompression::none;
  // false: morph targets carry positions only and the animation is lit with the base frame's
  // normals (about 40% smaller compressed; the MD2's own normals are a 162-entry table).
  bool target_normals = true;
  uint32_t base_frame = 0;
  UvMode uv = UvMode::skin;
  Interpolation interpolation = Interpolation::linear;
  WeightsLayout weights = WeightsLayout::sparse;
  bool binary = true;                   // .glb; false: .gltf JSON with bin_uri and image_uris
  std::string name = "model";           // node and mesh name
  std::string bin_uri;                  // .gltf only: the buffer's file name
  std::vector<std::string> image_uris;  // .gltf only: one per skin
  std::string generator = "md2tool";
  // Threads the writer may use, this one among them (1: this thread alone). Quantised or
  // compressed morph targets of some size (tens of thousands of vertex-frames) are encoded
  // in runs of frames side by side, and their compressed views too; helpers are started one
  // for each 32768 vertex-frames, 15 at most. The output is the same bytes whatever the number.
  unsigned threads = 1;
};

struct GltfSkin {
  std::string name;            // the variant name
  std::vector<std::byte> png;  // encoded image
};

// Several meshes (write_gltf_meshes): counts and sizes are sums, max_error and
// max_error_ratio maxima, and a flag is set when any mesh sets it.
struct GltfStats {
  uint32_t vertices_in = 0, vertices_out = 0, triangles = 0, targets = 0, clips = 0, skins = 0;
  uint32_t zero_targets_dropped = 0, degenerate_dropped = 0, normals_repaired = 0;
  uint64_t weights_bytes = 0;  // animation output data as written
  // Quantised output: the largest per-axis distance between a decoded position (base plus
  // delta, dequantised) and the MD2's own, in Quake units, over every frame and vertex; the
  // same as a fraction of that frame's budget (scale / 2 per axis; write_gltf only, 0 for
  // float frames); and how many vertex-frame axes exceed the budget.
  double max_error = 0, max_error_ratio = 0;
  uint64_t over_budget = 0;
  // Normal-delta components outside int8's [-1, 1] (a normal turning more than ~90 degrees),
  // clamped; the renderer's renormalisation keeps the direction approximate.
  uint64_t normal_components_clamped = 0;
  bool float_texcoords = false;     // quantised output kept float texcoords (some outside [0, 1])
  uint64_t uncompressed_bytes = 0;  // meshopt/draco: the buffer data before compression
  bool draco_skipped = false;       // draco asked for, but the output has morph targets
};

struct GltfOutput {
  // binary: the .glb is glb_pieces(): glb_head, json (padded with spaces to 4 bytes),
  // glb_bin_head, then bin, kept apart so that neither the JSON nor the buffer is copied (one
  // writev writes them); glb() joins them. Not binary: json is the .gltf text and bin the .bin
  // file, and the two heads are empty.
  std::vector<std::byte> glb_head;  // GLB header, JSON chunk header
  std::string json;
  std::vector<std::byte> glb_bin_head;  // BIN chunk header
  Bytes bin;                            // resize() leaves it unwritten: the writer fills all it grows by
  GltfStats stats;
  std::array<std::span<const std::byte>, 4> glb_pieces() const;
  std::vector<std::byte> glb() const;  // the whole .glb in one piece
};

GltfOutput write_gltf(const Model& model, std::span<const Clip> clips, std::span<const GltfSkin> skins,
                      const GltfOptions& options);

// One mesh of a scene: an MD2 (st, triangles, skin size) with its frames and its skins.
struct GltfMesh {
  const Model* model = nullptr;
  // Empty: the model's own keyframes (decoded, with the MD2's error budget); else float frames
  // such as baked in-betweens.
  std::span<const FloatFrame> frames;
  std::span<const GltfSkin> skins;  // materials; the first is the default
  std::string name;                 // node and mesh name
  // Optional: one per MD2 vertex (xyz index), written as float TEXCOORD_1 (a VAT's texel
  // centres); a mesh with them is written as float (never quantised nor Draco-compressed: a
  // VAT's positions are the node's own, with no dequantisation transform). Ignored unless it
  // holds exactly num_xyz.
  std::span<const glm::vec2> texcoord1;
  // Optional: a JSON object, the mesh node's extras (three.js userData, Blender's custom
  // properties). Must parse; an invalid text is dropped.
  std::string extras;
  // Optional, for skins still to be prepared: called once and used instead of `skins`. Where
  // the writer has helper threads (GltfOptions::threads > 1 and quantised or compressed output
  // of some size), on one of them as soon as the writing starts, beside the encoding of every
  // mesh's streams; else on the writer's thread when the materials are written. `skin_bytes`: about how many PNG bytes
  // it will give (the buffer is reserved once; more is correct, only slower).
  std::function<std::span<const GltfSkin>()> skins_later = {};
  std::size_t skin_bytes = 0;
};
// Several meshes, each on its own node, driven by the same animations, as the engine draws a
// player and its weapon: clips index the first mesh's frames, and every other mesh shows its
// own frame k (its last when it has fewer) whenever the first shows frame k. The first mesh's
// skins are the KHR_materials_variants variants (when more than one); another mesh maps a skin
// to the variant of the same name, and otherwise keeps its first skin in every variant.
// GltfOptions::name names the scene; image_uris (.gltf) run over every mesh's skins in order.
GltfOutput write_gltf_meshes(std::span<const GltfMesh> meshes, std::span<const Clip> clips, const GltfOptions& options);
// The same over float frames (baked in-betweens): the model gives st, triangles and skin size;
// clips index into frames. Each frame holds num_xyz positions and as many normals (the caller's
// contract, as decode_frame and bake make them).
GltfOutput write_gltf_frames(const Model& model, std::span<const FloatFrame> frames, std::span<const Clip> clips,
                             std::span<const GltfSkin> skins, const GltfOptions& options);

// The files a .gltf names (a buffer's or an image's URI, percent-decoded, already checked by
// unsafe_path_reason): true with `bytes` filled, or false with `error` saying why. The caller
// (tools/) opens them, inside the input's folder. Data URIs and GLB chunks never reach it.
using ResourceReader = bool (*)(void* user, std::string_view uri, std::vector<std::byte>& bytes, std::string& error);

// glTF 2.0 (.glb or .gltf text). Every primitive of the default scene (triangles) is merged in
// world space; each animation (morph weights: LINEAR, STEP, CUBICSPLINE, sparse; node TRS for
// skins, linear blend skinning on the CPU) becomes a clip sampled at options.fps (or its keys);
// a looping animation's closing key (equal to its first) is not sampled twice; no animation:
// one frame. Hostile input is refused with a code: URIs outside the folder, counts, strides and
// offsets past their buffers, node cycles.
ImportResult import_gltf(std::span<const std::byte> bytes, ResourceReader read, void* user,
                         const ImportOptions& options);

// Fitting an imported mesh to engines' limits (import_fit.cpp, meshoptimizer's simplifier).
struct MeshCounts {
  uint32_t tris = 0, xyz = 0, corners = 0;  // as build_model lays them out: welded positions, (xyz, uv)
};
MeshCounts mesh_counts(const ImportedMesh& mesh);
// The steps fitting takes, in order, each only when the one before cannot reach the limits.
enum class FitStepKind : uint8_t {
  borders_locked,  // meshoptimizer's simplifier, every part's open border kept
  borders_free,    // the same with the borders free to collapse (parts that do not share positions)
  sloppy,          // meshoptimizer's sloppy simplifier: a vertex grid, reaches any count
};
std::string_view to_string(FitStepKind k);  // "borders locked", "borders free", "sloppy"
struct FitStep {
  FitStepKind kind{};
  bool fitted = false;
  float max_error = 0.0f;  // Quake units over the animation, when it fitted
  MeshCounts counts;       // what it fitted to; when it did not, how far it got (its smallest result)
};
struct MeshFit {
  bool changed = false;
  MeshCounts before, after;
  std::vector<FitStep> steps;  // each step tried, the last the one used when it fitted
  float max_error = 0.0f;      // Quake units: the farthest any removed vertex moved off the fitted surface, any frame
  float model_size = 0.0f;     // the diagonal of the bounds over every frame, Quake units
};
// Simplifies `mesh` with one index buffer for every frame until mesh_counts fits `limits`
// (max_tris, max_xyz, max_corners). Corners that share a position and texcoord are welded
// first (parts of one character meet at shared positions, which then join them), UV seams are
// kept (meshoptimizer keeps vertices that share a position on a seam), and the FitStepKind steps
// are tried in turn until one reaches the limits. Each is tried against the rest frame and the
// frames farthest from it, and the one whose worst error over the whole animation is least is
// kept. Vertices no triangle uses are dropped. Unchanged when it fits;
// `fits` false when no simplification reaches the limits.
MeshFit fit_mesh(ImportedMesh& mesh, const EngineLimits& limits, bool& fits);

}  // namespace md2
