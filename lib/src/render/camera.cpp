// The thumbnail camera: it fits the points' projected silhouette rather than a bounding
// sphere, so a long thin model (a 25x4x4 tracer) fills the view as well as a round one.
#include "camera.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

namespace md2 {

namespace detail {

std::array<glm::vec3, 8> box_corners(const Bounds& box) {
  std::array<glm::vec3, 8> c;
  for (int i = 0; i < 8; ++i)
    c[static_cast<std::size_t>(i)] = {i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y,
                                      i & 4 ? box.max.z : box.min.z};
  return c;
}

namespace {

constexpr float kMinHalf = 1e-3f;       // the smallest silhouette half-size (one point's)
constexpr float kHalfFov = 0.2617994f;  // 15 degrees: 30 across the image's shorter axis

// The camera's axes in glTF space: right and up on the image, forward into it.
struct Basis {
  glm::vec3 right, up, forward;
};

glm::vec3 towards_camera(const RenderOptions& o) {
  const float yaw = glm::radians(o.yaw), pitch = glm::radians(o.pitch);
  return {std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
}

Basis view_basis(const RenderOptions& o) {
  const float yaw = glm::radians(o.yaw);
  const glm::vec3 forward = -towards_camera(o);
  // normalize(cross(forward, +Y)) as glm::lookAt takes it, written out so that a camera straight
  // above or below (cos pitch = 0, where that cross product vanishes) still has a right.
  const float side = std::cos(glm::radians(o.pitch)) < 0.0f ? -1.0f : 1.0f;
  const glm::vec3 right = glm::vec3(std::cos(yaw), 0.0f, -std::sin(yaw)) * side;
  return {right, glm::cross(right, forward), forward};
}

// The points in camera coordinates (x right, y up, z depth growing away from the camera),
// about the centre of their box so that big coordinates keep the precision they have.
struct Local {
  std::vector<glm::vec3> q;
  glm::vec3 origin{0.0f};        // the world point at local (0, 0, 0)
  glm::vec3 lo{0.0f}, hi{0.0f};  // q's extents
};

glm::vec3 box_centre(std::span<const glm::vec3> points) {
  if (points.empty()) return glm::vec3(0.0f);
  glm::vec3 lo = points[0], hi = points[0];
  for (const glm::vec3& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  return lo * 0.5f + hi * 0.5f;  // (lo + hi) / 2 could overflow
}

Local to_local(std::span<const glm::vec3> points, const Basis& b) {
  Local l;
  l.origin = box_centre(points);
  for (const glm::vec3& p : points) {
    const glm::vec3 d = p - l.origin;
    l.q.push_back({glm::dot(d, b.right), glm::dot(d, b.up), glm::dot(d, b.forward)});
  }
  if (l.q.empty()) l.q.push_back(glm::vec3(0.0f));  // nothing to fit: one point at the origin
  l.lo = l.hi = l.q[0];
  for (const glm::vec3& q : l.q) l.lo = glm::min(l.lo, q), l.hi = glm::max(l.hi, q);
  return l;
}

// Where the eye sits (local camera coordinates) and what it projects with.
struct Placement {
  glm::vec3 eye;
  glm::mat4 proj;
};

// The extents' rectangle times the margin, grown on one axis to the image's aspect.
Placement ortho_fit(const Local& l, float aspect, float margin, float min_half) {
  const glm::vec3 ext = l.hi - l.lo;
  const float hy = std::max({ext.x / aspect, ext.y, 2.0f * min_half}) * 0.5f * margin;
  const float pad = 0.05f * ext.z + min_half;  // depth slack, so rounding clips nothing
  const glm::vec3 eye(l.lo.x * 0.5f + l.hi.x * 0.5f, l.lo.y * 0.5f + l.hi.y * 0.5f, l.lo.z - 2.0f * pad);
  return {eye, glm::ortho(-hy * aspect, hy * aspect, -hy, hy, pad, ext.z + 3.0f * pad)};
}

// glm::frustum's symmetric case, with 2fn / (f - n) taken as 2n * (f / (f - n)): depths near
// the top of float's range (1e30 units) would overflow f * n.
glm::mat4 perspective(float tx, float ty, float n, float f) {
  glm::mat4 m(0.0f);
  m[0][0] = 1.0f / tx;
  m[1][1] = 1.0f / ty;
  m[2][2] = -(f + n) / (f - n);
  m[2][3] = -1.0f;
  m[3][2] = -2.0f * n * (f / (f - n));
  return m;
}

// The eye offset on one axis (0: x, 1: y) within [lo, hi] at which the points' projections
// (q - e) / (z - ez) reach as far on both sides: their max plus min falls as e grows, so
// bisection finds it. The midpoint of the feasible range centres the slack at the planes'
// slope, not the silhouette, which sits off centre on the axis that does not bind.
float centred(const Local& l, int axis, float ez, float lo, float hi) {
  const auto balance = [&](float e) {
    float most = -std::numeric_limits<float>::infinity(), least = std::numeric_limits<float>::infinity();
    for (const glm::vec3& q : l.q) {
      const float p = (q[axis] - e) / (q.z - ez);
      most = std::max(most, p), least = std::min(least, p);
    }
    return most + least;
  };
  for (int i = 0; i < 40 && lo < hi; ++i) {
    const float mid = lo * 0.5f + hi * 0.5f;
    (balance(mid) > 0.0f ? lo : hi) = mid;
  }
  return lo * 0.5f + hi * 0.5f;
}

// A point is inside the frustum's x planes, narrowed by the margin to slope k, when
// |x - ex| <= k (z - ez): ex - k ez >= A = max(x - k z) and ex + k ez <= B = min(x + k z).
// Both hold with equality at ez = (B - A) / 2k, ex = (A + B) / 2; any eye farther back (smaller
// ez) fits too, and its feasible ex range [A + k ez, B - k ez] keeps the midpoint (A + B) / 2.
// So the eye takes the farther of the two axes' depths and both axes' midpoints.
glm::vec3 perspective_eye(const Local& l, float kx, float ky, float min_half) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  float ax = -inf, bx = inf, ay = -inf, by = inf;
  for (const glm::vec3& q : l.q) {
    ax = std::max(ax, q.x - kx * q.z), bx = std::min(bx, q.x + kx * q.z);
    ay = std::max(ay, q.y - ky * q.z), by = std::min(by, q.y + ky * q.z);
  }
  // A silhouette that is one point (a line seen end on) would put the eye on it: keep the eye
  // back as far as a silhouette min_half across needs.
  const float back_off = l.lo.z - min_half / std::min(kx, ky);
  const float ez = std::min({(bx - ax) / (2.0f * kx), (by - ay) / (2.0f * ky), back_off});
  // Then each axis is centred on its silhouette, as far as the planes allow.
  return {centred(l, 0, ez, ax + kx * ez, bx - kx * ez), centred(l, 1, ez, ay + ky * ez, by - ky * ez), ez};
}

Placement perspective_fit(const Local& l, float aspect, float margin, float min_half) {
  const float t = std::tan(kHalfFov);
  const float tx = t * std::max(aspect, 1.0f), ty = t / std::min(aspect, 1.0f);
  const glm::vec3 eye = perspective_eye(l, tx / margin, ty / margin, min_half);
  // Every point lies between these depths (eye.z < lo.z); 10% slack against rounding.
  const float near = (l.lo.z - eye.z) * 0.9f, far = (l.hi.z - eye.z) * 1.1f;
  return {eye, perspective(tx, ty, near, far)};
}

// World to view: the basis as rows and GL's -Z forward; `eye` is about `origin`.
glm::mat4 view_matrix(const Basis& b, glm::vec3 origin, glm::vec3 eye) {
  const glm::vec3 rows[3] = {b.right, b.up, -b.forward};
  const glm::vec3 at(glm::dot(origin, b.right) + eye.x, glm::dot(origin, b.up) + eye.y,
                     -(glm::dot(origin, b.forward) + eye.z));
  glm::mat4 v(1.0f);
  for (int r = 0; r < 3; ++r) {
    v[0][r] = rows[r].x;
    v[1][r] = rows[r].y;
    v[2][r] = rows[r].z;
    v[3][r] = -at[r];
  }
  return v;
}

float largest(glm::vec3 v) { return std::max({v.x, v.y, v.z}); }

}  // namespace

CameraFit fit_camera(std::span<const glm::vec3> points, const RenderOptions& o) {
  assert(o.margin > 0.0f);  // the caller's contract
  const Basis b = view_basis(o);
  const Local l = to_local(points, b);
  const float aspect = o.width > 0 && o.height > 0 ? static_cast<float>(o.width) / static_cast<float>(o.height) : 1.0f;
  // Relative too, so that a model 1e30 units long still moves the eye by a representable step.
  const float min_half = std::max(kMinHalf, 1e-4f * largest(l.hi - l.lo));
  const Placement p =
      o.ortho ? ortho_fit(l, aspect, o.margin, min_half) : perspective_fit(l, aspect, o.margin, min_half);
  return {view_matrix(b, l.origin, p.eye), p.proj, glm::normalize(towards_camera(o) + glm::vec3(0.3f, 0.6f, 0.0f))};
}

}  // namespace detail
}  // namespace md2
