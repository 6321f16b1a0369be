// render-thumbnail's preparation of one input (the model, its clips, skins and weapon, ready to
// draw) and its one shared GL context, for the commands that draw as it does (catalog).
#pragma once

#include <cstdlib>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "inputs/load.hpp"
#include "options/render.hpp"
#include "render_scene.hpp"
#include "resolve/skins.hpp"
#include "resolve/weapon.hpp"

namespace md2tool {

// One GL context for the batch, made on the first input that gets that far; the worker
// threads share it (md2::Renderer serialises draws).
struct SharedRenderer {
  std::mutex mu;
  std::unique_ptr<md2::Renderer> renderer;
  bool failed = false;  // said once

  md2::Renderer* get(const Context& job) {
    std::lock_guard lock(mu);
    if (failed) return nullptr;
    if (!renderer) {
      std::string why;
      // Mesa's llvmpipe draws in the calling thread: md2tool's pictures are small and many
      // (a 160 px GIF frame in 3.4 ms against 5.7 ms with its 2 helper threads, whose
      // hand-offs cost more than they draw), and a batch's jobs already fill the cores. Set,
      // LP_NUM_THREADS is the user's. A GPU driver ignores it.
      setenv("LP_NUM_THREADS", "0", 0);
      renderer = md2::Renderer::create(why);
      if (!renderer) {
        failed = true;
        report_code(job.err, "md2tool", CliCode::GL_UNAVAILABLE) << "cannot render: " << why << '\n';
        return nullptr;  // nothing was written, and no later input can be
      }
      if (job.verbosity > 0) job.err << "md2tool: rendering with " << renderer->description() << '\n';
    }
    return renderer.get();
  }
};

// Everything an input's previews need before drawing: the model, its clips, skins and weapon.
struct Prepared {
  Loaded loaded;
  std::vector<md2::Clip> clips;
  const md2::Clip* clip = nullptr;
  std::optional<Weapon> weapon;
  Scene scene;
  std::size_t pick = 0;
  std::vector<md2::GltfSkin> skins;  // the body's skins as PNG, in variant order (scene.skins decoded)
  SkinLookup lookup;                 // how they were found: each file, and the lookup's diagnostics
};

// Loads, checks and resolves one input as render-thumbnail does (messages to job.err); an exit code.
int prepare(const RenderCmdOptions& o, const md2::RenderOptions& ro, const Input& input, Context& job, Prepared& p);

// A sheet of the frames first..last, or with --variants of every skin at one pose.
md2::RgbaImage draw_sheet(md2::Renderer& r, const RenderCmdOptions& o, const Scene& s, uint32_t first, uint32_t last,
                          const md2::BakeSample& pose, const md2::RgbaImage* skin, const md2::RenderOptions& ro);

}  // namespace md2tool
