// render-thumbnail --animate: a clip (or every clip in turn) as an animated GIF, sampled at the
// clip's rate or --rate with the bake rule's in-betweens, the camera fixed for the whole
// animation. Frames are rendered through the one shared GL context. A GIF's are then encoded
// with one palette for all of them (md2::encode_gif, no OpenImageIO); WebP (and a GIF of over
// 512 MB of frames) is encoded by OpenImageIO on a second thread as the frames come.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "md2/md2.hpp"
#include "options/render.hpp"
#include "render_output.hpp"
#include "render_scene.hpp"

namespace md2tool {

struct AnimFrame {
  md2::BakeSample pose;
  double start = 0;  // seconds from the animation's start
};

inline constexpr double kMaxAnimationRate = 50;            // frames a second (GIF: 2/100 s a frame)
inline constexpr std::size_t kMaxAnimationFrames = 10000;  // 200 s at 50 fps

struct AnimPlan {
  std::string error;  // set (and frames incomplete) when the animation would pass kMaxAnimationFrames
  std::vector<AnimFrame> frames;
  double length = 0;  // seconds: where the last frame ends
  bool loop = true;   // plays forever (a single clip that does not loop plays once)
};

// One clip after another, each at `rate` frames a second (0: the clip's own fps; at most 50). A looping
// clip shows n / fps seconds (its last frame lerps back to its first); one that does not loop
// ends on its last pose, held for one frame.
AnimPlan plan_animation(std::span<const md2::Clip> clips, double rate);

// Each frame's delay in hundredths of a second, rounded so that frames 0..k-1 last
// floor(100 start_k) hundredths and the whole lasts floor(100 length): 30 fps gives 3, 3, 4.
std::vector<uint16_t> frame_delays(const AnimPlan& plan);

int write_animation(md2::Renderer& r, const RenderCmdOptions& o, const PreviewFormat& f, const md2::RenderOptions& ro,
                    const Scene& scene, const md2::RgbaImage* skin, const AnimPlan& plan, const Input& input,
                    Context& job);

}  // namespace md2tool
