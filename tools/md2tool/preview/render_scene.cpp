#include "render_scene.hpp"

#include <algorithm>
#include <cmath>

#include "resolve/weapon.hpp"

namespace md2tool {
namespace {

// A keyframe exactly as decoded, or an in-between lerped like the engine.
md2::FloatFrame pose_frame(const md2::Model& m, const md2::BakeSample& s) {
  return s.t == 0.0f ? md2::decode_frame(m.frames[s.a]) : md2::bake_frame(m, s);
}

}  // namespace

md2::BakeSample clip_sample(const md2::Clip& clip, double time) {
  const uint32_t n = clip.last - clip.first + 1;
  double pos = time * clip.fps;
  if (std::abs(pos - std::round(pos)) < 1e-6) pos = std::round(pos);  // k / rate on a keyframe is that keyframe
  const double whole = std::floor(pos);
  float t = static_cast<float>(pos - whole);
  uint32_t k = 0;
  if (clip.loop)
    k = static_cast<uint32_t>(std::fmod(whole, n));
  else if (whole >= n - 1)
    k = n - 1, t = 0;
  else
    k = static_cast<uint32_t>(whole);
  return {clip.first + k, clip.first + (clip.loop ? (k + 1) % n : std::min(k + 1, n - 1)), t};
}

void fit_frames(Scene& s, uint32_t first, uint32_t last) {
  s.fit = md2::frame_points(*s.body, first, last);
  if (!s.weapon) return;
  const std::vector<glm::vec3> w =
      md2::frame_points(*s.weapon, weapon_frame(*s.weapon, first), weapon_frame(*s.weapon, last));
  s.fit.insert(s.fit.end(), w.begin(), w.end());
}

md2::RgbaImage draw(md2::Renderer& r, const Scene& s, const md2::BakeSample& pose, const md2::RgbaImage* skin,
                    const md2::RenderOptions& ro) {
  const md2::FloatFrame body = pose_frame(*s.body, pose);
  std::vector<md2::Renderer::Mesh> meshes = {{s.body, &body, skin}};
  md2::FloatFrame weapon;
  if (s.weapon) {
    weapon = pose_frame(*s.weapon, {weapon_frame(*s.weapon, pose.a), weapon_frame(*s.weapon, pose.b), pose.t});
    meshes.push_back({s.weapon, &weapon, s.weapon_skin ? &*s.weapon_skin : nullptr});
  }
  return r.render(meshes, s.fit, ro);
}

std::array<uint8_t, 4> background_bytes(const md2::RenderOptions& ro) {
  const auto bg = [&](int i) { return static_cast<uint8_t>(std::lround(ro.background[i] * 255.0f)); };
  return {bg(0), bg(1), bg(2), bg(3)};
}

}  // namespace md2tool
