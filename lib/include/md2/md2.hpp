// md2tool library: the umbrella header, the four parts in one include (existing programs build
// unchanged). Each part has its own header and object library with only its own dependencies:
//   md2/core.hpp    the model, decode, engines, encode, clips, bake, OBJ, PAK, PCX, VAT layout, and
//                   md2/content.hpp: players, skin lookup, game folders (std + GLM)
//   md2/image.hpp   skins of any format, PNG/TGA, palettes, resizing (stb, libpng)
//   md2/gltf.hpp    the glTF writer and reader (tinygltf, nlohmann/json, meshoptimizer, Draco)
//   md2/render.hpp  offscreen OpenGL thumbnails and VAT playback (EGL through libepoxy)
// libmd2 holds all four; libmd2-core the core alone (docs/architecture.md).
#pragma once

#include "md2/core.hpp"
#include "md2/gltf.hpp"
#include "md2/image.hpp"
#include "md2/render.hpp"
