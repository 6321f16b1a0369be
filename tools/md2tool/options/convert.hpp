// md2tool convert's options, with their defaults (the flags and --help read them): MD2 to glTF or
// OBJ, and glTF or OBJ to MD2.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shared.hpp"

namespace md2tool {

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
  // The reverse direction: glTF (.glb, .gltf) or OBJ sequence inputs -> MD2 (import/import.cpp).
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

}  // namespace md2tool
