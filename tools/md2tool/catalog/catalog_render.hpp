// catalog: a model's previews (still, animated GIF of every clip, the variants sheet of a
// player with several skins) and its .glb (with --viewer, only as m/<id>.glb.js), through
// render-thumbnail's and convert's own functions; skipped when the manifest says they were made
// from the same bytes.
#pragma once

#include "base/context.hpp"
#include "catalog_model.hpp"
#include "inputs/inputs.hpp"

namespace md2tool {

// The hash of what the outputs are made from: the options, the MD2's bytes, the skins as
// decoded (PNG), the weapon's bytes and skins.
std::string outputs_key(const CatalogRun& run, const Input& input, const Prepared& p);

// Sets e.thumb, e.anim, e.variants, e.glb (or with --viewer e.glb_js), e.key and e.files; an exit
// code.
int make_outputs(CatalogRun& run, const Input& input, Prepared& p, CatalogEntry& e, Context& job);

}  // namespace md2tool
