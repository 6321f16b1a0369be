#include "render_anim.hpp"

#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <ostream>
#include <thread>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/imageio.hpp"
#include "inputs/inputs.hpp"
#include "options/render.hpp"

namespace md2tool {
namespace {

int64_t hundredths(double seconds) { return static_cast<int64_t>(std::floor(seconds * 100.0 + 1e-6)); }

void plan_clip(const md2::Clip& c, double rate, AnimPlan& plan) {
  // GIF players slow delays under 2/100 s down to 1/10 s: a faster clip is sampled at 50 fps.
  const double fps = std::min(rate > 0 ? rate : static_cast<double>(c.fps), kMaxAnimationRate);
  const uint32_t n = c.last - c.first + 1;
  const double length = (c.loop ? n : n - 1) / static_cast<double>(c.fps);
  // Frames at k / fps while inside the clip; a clip that stops also shows its last pose.
  const double count = std::max(1.0, std::ceil(length * fps - 1e-6) + (c.loop ? 0 : 1));
  if (count + static_cast<double>(plan.frames.size()) > static_cast<double>(kMaxAnimationFrames)) {
    plan.error =
        "clip " + c.name + " would make the animation longer than " + std::to_string(kMaxAnimationFrames) + " frames";
    return;
  }
  const auto frames = static_cast<uint32_t>(count);
  for (uint32_t k = 0; k < frames; ++k) {
    const double t = std::min(k / fps, length);
    plan.frames.push_back({clip_sample(c, t), plan.length + t});
  }
  plan.length += c.loop ? length : length + 1 / fps;
}

// Frames go from the rendering thread to the encoding one through this queue, a few at most.
struct FrameQueue {
  std::mutex mu;
  std::condition_variable cv;
  std::deque<md2::RgbaImage> frames;
  bool done = false;

  void push(md2::RgbaImage img) {
    std::unique_lock lock(mu);
    cv.wait(lock, [&] { return frames.size() < 4; });
    frames.push_back(std::move(img));
    cv.notify_all();
  }
  bool pop(md2::RgbaImage& img) {
    std::unique_lock lock(mu);
    cv.wait(lock, [&] { return !frames.empty() || done; });
    if (frames.empty()) return false;
    img = std::move(frames.front());
    frames.pop_front();
    cv.notify_all();
    return true;
  }
  void finish() {
    std::lock_guard lock(mu);
    done = true;
    cv.notify_all();
  }
};

std::string encode_frames(ImageIo::Animation& anim, FrameQueue& q, const std::vector<uint16_t>& delays) {
  std::string why;
  md2::RgbaImage img;
  for (std::size_t k = 0; q.pop(img); ++k)
    if (why.empty()) why = anim.add(img, delays[k]);  // after a failure, drain the queue
  return why;
}

}  // namespace

AnimPlan plan_animation(std::span<const md2::Clip> clips, double rate) {
  AnimPlan plan;
  for (const md2::Clip& c : clips)
    if (plan.error.empty()) plan_clip(c, rate, plan);
  plan.loop = clips.size() != 1 || clips[0].loop;
  return plan;
}

std::vector<uint16_t> frame_delays(const AnimPlan& plan) {
  std::vector<uint16_t> d(plan.frames.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double end = k + 1 < d.size() ? plan.frames[k + 1].start : plan.length;
    d[k] = static_cast<uint16_t>(std::clamp<int64_t>(hundredths(end) - hundredths(plan.frames[k].start), 1, 65535));
  }
  return d;
}

namespace {

// Frames held for md2::encode_gif's one palette: beyond this the animation is streamed through
// OpenImageIO's writer (a palette a frame, four frames in memory) instead.
constexpr std::size_t kGifFrameBudget = std::size_t{512} << 20;

bool one_palette_gif(const PreviewFormat& f, const md2::RenderOptions& ro, const AnimPlan& plan) {
  return f.ext == "gif" && plan.frames.size() * ro.width * ro.height * 4 <= kGifFrameBudget;
}

// Every frame drawn, then encoded with one palette.
std::string gif_bytes(md2::Renderer& r, const Scene& scene, const md2::RgbaImage* skin, const md2::RenderOptions& ro,
                      const AnimPlan& plan, std::vector<std::byte>& bytes) {
  std::vector<md2::RgbaImage> frames;
  frames.reserve(plan.frames.size());
  for (const AnimFrame& fr : plan.frames) frames.push_back(draw(r, scene, fr.pose, skin, ro));
  std::string why;
  bytes = md2::encode_gif(frames, frame_delays(plan), plan.loop, why);
  return why;
}

// Through OpenImageIO: frames encoded on a second thread as they are drawn.
std::string imageio_bytes(const ImageIo& io, md2::Renderer& r, const PreviewFormat& f, const md2::RenderOptions& ro,
                          const Scene& scene, const md2::RgbaImage* skin, const AnimPlan& plan,
                          std::vector<std::byte>& bytes) {
  std::string why;
  auto anim = io.begin(f.ext, ro.width, ro.height, plan.loop, why);
  if (!anim) return why;
  const std::vector<uint16_t> delays = frame_delays(plan);
  FrameQueue q;
  std::string encode_error;
  std::thread encoder([&] { encode_error = encode_frames(*anim, q, delays); });
  try {
    for (const AnimFrame& fr : plan.frames) q.push(draw(r, scene, fr.pose, skin, ro));
  } catch (...) {  // the encoder is joined whatever the rendering throws
    q.finish();
    encoder.join();
    throw;
  }
  q.finish();
  encoder.join();
  if (encode_error.empty()) encode_error = anim->finish(bytes);
  return encode_error;
}

}  // namespace

int write_animation(md2::Renderer& r, const RenderCmdOptions& o, const PreviewFormat& f, const md2::RenderOptions& ro,
                    const Scene& scene, const md2::RgbaImage* skin, const AnimPlan& plan, const Input& input,
                    Context& job) {
  std::string why;
  const bool own_gif = one_palette_gif(f, ro, plan);
  const ImageIo* io = own_gif ? nullptr : ImageIo::get(why);
  if (!own_gif && !io) {
    report_code(job.err, input.name, CliCode::IMAGEIO_UNAVAILABLE) << "--animate needs " << why << '\n';
    return kExitUnavailable;
  }
  const std::filesystem::path out = preview_path(o, input, f, "", job);
  if (out.empty()) return kExitCannotWrite;
  std::vector<std::byte> bytes;
  why = io ? imageio_bytes(*io, r, f, ro, scene, skin, plan, bytes) : gif_bytes(r, scene, skin, ro, plan, bytes);
  if (!why.empty()) {
    report_code(job.err, out.string(), CliCode::IO_WRITE) << why << '\n';
    return kExitCannotWrite;
  }
  return put_preview(out, input, bytes,
                     std::to_string(plan.frames.size()) + " frames, " + std::to_string(plan.length) + " s", job);
}

}  // namespace md2tool
