// What render-thumbnail draws for one input (the body and, for a player, its weapon, with their
// skins) and the poses it draws them in: shared by stills, sheets and animations.
#pragma once

#include <optional>
#include <vector>

#include "md2/md2.hpp"

namespace md2tool {

struct Scene {
  const md2::Model* body = nullptr;
  const md2::Model* weapon = nullptr;
  std::vector<md2::RgbaImage> skins;    // the body's, the default first
  std::vector<std::string> skin_names;  // their variant names
  std::optional<md2::RgbaImage> weapon_skin;
  std::vector<glm::vec3> fit;  // every vertex the drawn frames hold, body and weapon: the camera fits them
};

// The pose of a clip at `time` seconds, lerped like the engine; a looping clip wraps around.
md2::BakeSample clip_sample(const md2::Clip& clip, double time);

// Sets scene.fit to the vertices of frames first..last (and the weapon's frames beside them).
void fit_frames(Scene& scene, uint32_t first, uint32_t last);

md2::RgbaImage draw(md2::Renderer& r, const Scene& s, const md2::BakeSample& pose, const md2::RgbaImage* skin,
                    const md2::RenderOptions& ro);

std::array<uint8_t, 4> background_bytes(const md2::RenderOptions& ro);

}  // namespace md2tool
