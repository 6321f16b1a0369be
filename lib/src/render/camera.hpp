// The thumbnail camera (camera.cpp): pure math with no GL, so its framing can be tested by
// projecting points. Not part of the public API.
#pragma once

#include <array>
#include <span>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "md2/render.hpp"

namespace md2::detail {

struct CameraFit {
  glm::mat4 view{1.0f}, proj{1.0f};
  glm::vec3 light{0.0f, 1.0f, 0.0f};  // unit, towards the light, in glTF axes
};

// Looks at `points` (glTF axes, as gltf_direction gives them) from the options' yaw and pitch
// (up +Y) so that their projected silhouette times options.margin just fills the view on its
// binding axis and is centred on the other: orthographic, or perspective with a 30 degree field
// of view on the image's shorter axis. Finite for any |coordinate| up to 1e30 (decode's limit),
// no points included: a silhouette smaller than 1e-3 units (or 1e-4 of the points' extent, so
// that the eye stays off a line seen end on) is treated as that size.
CameraFit fit_camera(std::span<const glm::vec3> points, const RenderOptions& options);

// The eight corners of a box, in the box's own axes.
std::array<glm::vec3, 8> box_corners(const Bounds& box);

}  // namespace md2::detail
