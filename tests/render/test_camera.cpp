// The thumbnail camera fits the projected silhouette: checked on the pure math (the points
// projected with the camera's matrices) and on pixels (a long thin tracer fills the view).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "render/camera.hpp"  // internal: the camera is tested without GL
#include "support/gl.hpp"
#include "support/helpers.hpp"

namespace {

constexpr float kMargin = md2::RenderOptions{}.margin;

std::vector<glm::vec3> to_gltf(std::span<const glm::vec3> quake) {
  std::vector<glm::vec3> out;
  for (const glm::vec3& p : quake) out.push_back(md2::gltf_direction(p));
  return out;
}

// A box model (12 triangles) in Quake units, one frame per entry of `boxes`.
md2::Model box_model(std::span<const md2::Bounds> boxes) {
  md2::Model m;
  m.skinwidth = m.skinheight = 8;
  m.num_xyz = 8;
  m.st = {{0, 8}, {8, 8}, {8, 0}, {0, 0}};
  constexpr int quads[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  for (const auto& q : quads) {  // Quake 2's clockwise order, as make_sample writes it
    m.tris.push_back({{uint16_t(q[0]), uint16_t(q[2]), uint16_t(q[1])}, {0, 2, 1}});
    m.tris.push_back({{uint16_t(q[0]), uint16_t(q[3]), uint16_t(q[2])}, {0, 3, 2}});
  }
  for (const md2::Bounds& b : boxes) {
    const auto corners = md2::detail::box_corners(b);
    std::vector<glm::vec3> nrm;
    for (const glm::vec3& c : corners) nrm.push_back(glm::normalize(c - (b.min + b.max) * 0.5f));
    m.frames.push_back(md2::quantize_frame("frame" + std::to_string(m.frames.size()), corners, nrm));
  }
  m.glcmds = md2::make_glcmds(m);
  return m;
}

// A bullet tracer: 25 units long (Quake X, the way models face), 4 by 4 across, off the origin.
constexpr md2::Bounds kTracer{{-40, 7, 3}, {-15, 11, 7}};

struct View {
  float yaw, pitch;
  bool ortho;
  uint32_t width, height;
};
std::string describe(const View& v) {
  return std::string(v.ortho ? "ortho " : "perspective ") + std::to_string(v.width) + "x" + std::to_string(v.height) +
         " yaw " + std::to_string(int(v.yaw)) + " pitch " + std::to_string(int(v.pitch));
}
md2::RenderOptions options(const View& v) {
  md2::RenderOptions o;
  o.yaw = v.yaw, o.pitch = v.pitch, o.ortho = v.ortho, o.width = v.width, o.height = v.height;
  return o;
}
std::vector<View> views(std::initializer_list<float> yaws, std::initializer_list<float> pitches,
                        std::initializer_list<std::pair<uint32_t, uint32_t>> sizes) {
  std::vector<View> out;
  for (const bool ortho : {false, true})
    for (const auto& [w, h] : sizes)
      for (const float yaw : yaws)
        for (const float pitch : pitches) out.push_back({yaw, pitch, ortho, w, h});
  return out;
}

// Where the points land in normalised device coordinates: the largest |x| and |y|, the
// extremes of x and y, and whether every point is inside the clip volume.
struct Projected {
  glm::vec2 lo{1e9f}, hi{-1e9f};
  float max_abs_x = 0, max_abs_y = 0;
  bool inside = true;
};
Projected project(std::span<const glm::vec3> pts, const md2::detail::CameraFit& c) {
  Projected r;
  for (const glm::vec3& p : pts) {
    const glm::vec4 clip = c.proj * c.view * glm::vec4(p, 1.0f);
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    r.inside = r.inside && clip.w > 0 && std::abs(ndc.x) <= 1 && std::abs(ndc.y) <= 1 && std::abs(ndc.z) <= 1;
    r.lo = glm::min(r.lo, glm::vec2(ndc)), r.hi = glm::max(r.hi, glm::vec2(ndc));
    r.max_abs_x = std::max(r.max_abs_x, std::abs(ndc.x)), r.max_abs_y = std::max(r.max_abs_y, std::abs(ndc.y));
  }
  return r;
}

bool finite(const md2::detail::CameraFit& c) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (!std::isfinite(c.view[i][j]) || !std::isfinite(c.proj[i][j])) return false;
  return std::isfinite(c.light.x) && std::isfinite(c.light.y) && std::isfinite(c.light.z);
}

// A fixed scatter of points (a linear congruential generator), some far off the origin.
std::vector<glm::vec3> cloud() {
  std::vector<glm::vec3> pts;
  uint32_t s = 12345;
  const auto next = [&] { return static_cast<float>((s = s * 1664525u + 1013904223u) >> 8) / 16777216.0f - 0.5f; };
  for (int i = 0; i < 200; ++i) pts.push_back(glm::vec3(next() * 60, next() * 10 + 100, next() * 25 - 40));
  return pts;
}

}  // namespace

// The binding axis reaches 1/margin (within 1%), the other stays inside, every point is in the
// clip volume, and the silhouette is centred on both axes (perspective too: the axis that does
// not bind is balanced by bisection, so within float rounding).
TEST(Camera, FitsTheSilhouetteTightlyInEveryView) {
  const md2::Sample sample = md2::make_sample();
  const auto tracer = md2::detail::box_corners(kTracer);
  const std::vector<std::vector<glm::vec3>> sets = {to_gltf(tracer), to_gltf(md2::frame_points(sample.model, 0, 18)),
                                                    cloud()};
  for (std::size_t s = 0; s < sets.size(); ++s)
    for (const View& v : views({0, 35, 90, -120, 200}, {-45, 0, 20, 60, 89}, {{256, 256}, {320, 160}, {160, 320}})) {
      const md2::detail::CameraFit c = md2::detail::fit_camera(sets[s], options(v));
      const Projected p = project(sets[s], c);
      const std::string what = "set " + std::to_string(s) + ", " + describe(v);
      EXPECT_TRUE(p.inside) << what;
      EXPECT_LE(std::max(p.max_abs_x, p.max_abs_y), 1 / kMargin + 1e-4f) << what;
      EXPECT_GE(std::max(p.max_abs_x, p.max_abs_y), 0.99f / kMargin) << what;
      const float tolerance = v.ortho ? 1e-4f : 2e-3f;
      EXPECT_NEAR(p.lo.x + p.hi.x, 0.0f, tolerance) << what;
      EXPECT_NEAR(p.lo.y + p.hi.y, 0.0f, tolerance) << what;
    }
}

// The camera turns as before the fit changed (glm::lookAt from yaw and pitch, up +Y), and the
// light sits above and right of it.
TEST(Camera, LooksFromYawAndPitchAsBefore) {
  const auto pts = to_gltf(md2::detail::box_corners(kTracer));
  for (const View& v : views({0, 35, 90, -120}, {-60, 0, 20, 60}, {{256, 256}})) {
    const float yaw = glm::radians(v.yaw), pitch = glm::radians(v.pitch);
    const glm::vec3 dir(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
    const glm::mat4 look = glm::lookAt(dir, glm::vec3(0.0f), glm::vec3(0, 1, 0));
    const md2::detail::CameraFit c = md2::detail::fit_camera(pts, options(v));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(c.view[i][j], look[i][j], 1e-5f) << describe(v);
    const glm::vec3 light = glm::normalize(dir + glm::vec3(0.3f, 0.6f, 0.0f));
    EXPECT_NEAR(glm::distance(c.light, light), 0.0f, 1e-6f) << describe(v);
  }
}

TEST(Camera, DegenerateInputsGiveAFiniteCamera) {
  const std::vector<std::vector<glm::vec3>> sets = {
      {},                                                               // nothing to fit
      {glm::vec3(3, -2, 7)},                                            // one point
      std::vector<glm::vec3>(5, glm::vec3(-1, 1, 4)),                   // one point, repeated
      {glm::vec3(0, 0, -50), glm::vec3(0, 0, 0), glm::vec3(0, 0, 80)},  // a line seen end on at yaw 0
      {glm::vec3(-1e30f), glm::vec3(1e30f)},                            // decode's largest coordinates
      {glm::vec3(1e30f), glm::vec3(1e30f) + glm::vec3(0, 0, 1e25f)},
  };
  for (std::size_t s = 0; s < sets.size(); ++s)
    for (const View& v : views({0, 35}, {0, 20, 89}, {{256, 256}, {320, 160}})) {
      const md2::detail::CameraFit c = md2::detail::fit_camera(sets[s], options(v));
      const std::string what = "set " + std::to_string(s) + ", " + describe(v);
      ASSERT_TRUE(finite(c)) << what;
      if (s >= 1 && s <= 4) {
        EXPECT_TRUE(project(sets[s], c).inside) << what;
      }
      if (s == 1 || s == 2) {
        EXPECT_LT(project(sets[s], c).max_abs_x, 1e-3f) << what << ": a point is drawn centred";
      }
    }
}

TEST(Camera, FramePointsAreTheDecodedPositionsOfTheFrames) {
  const md2::Model m = md2::make_sample().model;
  const std::vector<glm::vec3> pts = md2::frame_points(m, 4, 9);
  ASSERT_EQ(pts.size(), 6u * m.num_xyz);
  for (uint32_t k = 0; k < pts.size(); ++k)
    EXPECT_EQ(pts[k], md2::position(m.frames[4 + k / m.num_xyz], k % m.num_xyz));
  EXPECT_EQ(md2::frame_points(m, 18, 18).size(), std::size_t{m.num_xyz});
}

namespace {

// The box around the pixels that differ from the (opaque, uniform) background.
struct Drawn {
  uint32_t x0 = UINT32_MAX, y0 = UINT32_MAX, x1 = 0, y1 = 0;
  bool any() const { return x0 <= x1; }
  uint32_t w() const { return x1 - x0 + 1; }
  uint32_t h() const { return y1 - y0 + 1; }
  // The larger of the two spans as a share of the image's side: the binding axis.
  double fill(const md2::RgbaImage& img) const { return std::max(double(w()) / img.width, double(h()) / img.height); }
  bool touches_edge(const md2::RgbaImage& img) const {
    return x0 == 0 || y0 == 0 || x1 + 1 == img.width || y1 + 1 == img.height;
  }
};
Drawn drawn(const md2::RgbaImage& img) {
  Drawn d;
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * img.width + x) * 4;
      if (std::equal(&img.pixels[i], &img.pixels[i] + 4, &img.pixels[0])) continue;  // the corner is background
      d.x0 = std::min(d.x0, x), d.x1 = std::max(d.x1, x), d.y0 = std::min(d.y0, y), d.y1 = std::max(d.y1, y);
    }
  return d;
}

std::vector<View> render_views() { return views({0, 35, 90}, {20, 60}, {{256, 256}, {320, 160}}); }

}  // namespace

// The case: the tracer spans at least 90% of the image's width or height less the
// margin, in every view, and nothing of it is cut off. (The bounding sphere filled about half.)
TEST(RenderFraming, TracerFillsTheViewInEveryView) {
  NEED_GL();
  const md2::Model m = box_model(std::span(&kTracer, 1));
  const md2::FloatFrame frame = md2::decode_frame(m.frames[0]);
  const std::vector<glm::vec3> fit = md2::frame_points(m, 0, 0);
  const md2::Renderer::Mesh mesh{&m, &frame, nullptr};
  for (const View& v : render_views()) {
    const md2::RgbaImage img = md2test::renderer()->render(std::span(&mesh, 1), fit, options(v));
    const Drawn d = drawn(img);
    ASSERT_TRUE(d.any()) << describe(v);
    const std::string span = std::to_string(d.w()) + "x" + std::to_string(d.h());
    RecordProperty(describe(v), span);
    EXPECT_GE(d.fill(img), 0.9 / kMargin) << describe(v) << ": drawn " << span;
    EXPECT_FALSE(d.touches_edge(img)) << describe(v) << ": drawn " << span;
  }
}

// One camera for a whole animation (fitted to every frame's points): the tracer flies and
// turns, each keyframe and an in-between stay in view, and together they fill it.
TEST(RenderFraming, AnimationKeepsOneCameraThatFitsEveryFrame) {
  NEED_GL();
  const md2::Bounds boxes[] = {kTracer, {{-10, 20, 3}, {15, 24, 7}}, {{-20, 0, -20}, {-16, 4, 5}}};
  const md2::Model m = box_model(boxes);
  const std::vector<glm::vec3> fit = md2::frame_points(m, 0, 2);
  std::vector<md2::FloatFrame> poses = {md2::decode_frame(m.frames[0]), md2::decode_frame(m.frames[1]),
                                        md2::decode_frame(m.frames[2]), md2::bake_frame(m, {1, 2, 0.5f})};
  for (const View& v : render_views()) {
    Drawn all;
    for (const md2::FloatFrame& f : poses) {
      const md2::Renderer::Mesh mesh{&m, &f, nullptr};
      const md2::RgbaImage img = md2test::renderer()->render(std::span(&mesh, 1), fit, options(v));
      const Drawn d = drawn(img);
      ASSERT_TRUE(d.any()) << describe(v);
      EXPECT_FALSE(d.touches_edge(img)) << describe(v) << ", " << f.name;
      all.x0 = std::min(all.x0, d.x0), all.y0 = std::min(all.y0, d.y0);
      all.x1 = std::max(all.x1, d.x1), all.y1 = std::max(all.y1, d.y1);
    }
    md2::RgbaImage size;
    size.width = v.width, size.height = v.height;
    EXPECT_GE(all.fill(size), 0.9 / kMargin) << describe(v);
  }
}

// The Bounds overloads fit the box's eight corners: the same pixels as passing them.
TEST(RenderFraming, BoundsFitIsItsEightCorners) {
  NEED_GL();
  const md2::Sample s = md2::make_sample();
  const md2::FloatFrame frame = md2::decode_frame(s.model.frames[3]);
  const md2::Bounds box = md2::model_bounds(s.model);
  const auto corners = md2::detail::box_corners(box);
  const md2::Renderer::Mesh mesh{&s.model, &frame, nullptr};
  for (const View& v : views({35}, {20}, {{96, 64}})) {
    const md2::RgbaImage a = md2test::renderer()->render(std::span(&mesh, 1), box, options(v));
    EXPECT_EQ(a, md2test::renderer()->render(std::span(&mesh, 1), corners, options(v))) << describe(v);
    EXPECT_EQ(a, md2test::renderer()->render(s.model, frame, box, nullptr, options(v))) << describe(v);
  }
}
