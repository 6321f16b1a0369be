// The glTF reader's animations: each channel's keys read once (times strictly increasing),
// sampled as glTF 2.0 defines its interpolations (LINEAR: lerp, rotations slerped; STEP;
// CUBICSPLINE: Hermite with tangents scaled by the interval), and the sample times of a clip.
#include <algorithm>
#include <cmath>

#include "import_gltf_internal.hpp"

namespace md2::gltfin {
namespace {

std::size_t path_width(const std::string& path, const tinygltf::Model& m, int node) {
  if (path == "translation" || path == "scale") return 3;
  if (path == "rotation") return 4;
  if (path != "weights" || node < 0) return 0;
  const int mesh = m.nodes[static_cast<std::size_t>(node)].mesh;
  if (mesh < 0 || static_cast<std::size_t>(mesh) >= m.meshes.size() ||
      m.meshes[static_cast<std::size_t>(mesh)].primitives.empty())
    return 0;
  return m.meshes[static_cast<std::size_t>(mesh)].primitives[0].targets.size();
}

Failure bad_channel(int anim, std::size_t ch, const std::string& why) {
  return {Code::IMPORT_PARSE, 0, {"animation " + std::to_string(anim) + " channel " + std::to_string(ch) + ": " + why}};
}

bool read_channel(const tinygltf::Model& m, const Accessors& acc, int a, std::size_t c, Channel& out, Failure& fail) {
  const tinygltf::Animation& anim = m.animations[static_cast<std::size_t>(a)];
  const tinygltf::AnimationChannel& ch = anim.channels[c];
  if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= anim.samplers.size())
    return fail = bad_channel(a, c, "its sampler does not exist"), false;
  if (ch.target_node < 0 || static_cast<std::size_t>(ch.target_node) >= m.nodes.size())
    return fail = bad_channel(a, c, "its node does not exist"), false;
  const tinygltf::AnimationSampler& s = anim.samplers[static_cast<std::size_t>(ch.sampler)];
  out.node = ch.target_node;
  out.path = ch.target_path;
  out.interpolation = s.interpolation.empty() ? "LINEAR" : s.interpolation;
  out.width = path_width(out.path, m, out.node);
  if (out.width == 0) return true;  // a path we do not animate (pointer, weights of no targets)
  if (out.interpolation != "LINEAR" && out.interpolation != "STEP" && out.interpolation != "CUBICSPLINE")
    return fail = bad_channel(a, c, "interpolation " + out.interpolation), false;
  if (!acc.floats(s.input, {TINYGLTF_TYPE_SCALAR}, out.times, fail)) return false;
  if (!acc.floats(s.output, {TINYGLTF_TYPE_SCALAR, TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, out.values, fail))
    return false;
  const std::size_t per_key = out.width * (out.interpolation == "CUBICSPLINE" ? 3 : 1);
  if (out.times.empty() || out.values.size() != out.times.size() * per_key)
    return fail = bad_channel(a, c,
                              std::to_string(out.values.size()) + " output values for " +
                                  std::to_string(out.times.size()) + " keys of " + std::to_string(per_key)),
           false;
  for (std::size_t k = 0; k < out.times.size(); ++k)
    if (out.times[k] < 0.0f || (k > 0 && out.times[k] <= out.times[k - 1]))
      return fail = bad_channel(a, c, "key times must increase from 0"), false;
  return true;
}

// The key interval of t: i with times[i] <= t < times[i + 1], and u in [0, 1) across it. A time
// within a few ulps of a key is that key, so k / fps lands on keys written as k / fps.
void locate(const std::vector<float>& times, float t, std::size_t& i, float& u) {
  if (t <= times.front()) return void((i = 0, u = 0.0f));
  if (t >= times.back()) return void((i = times.size() - 1, u = 0.0f));
  i = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  u = (t - times[i]) / (times[i + 1] - times[i]);
  const float eps = 1e-5f;
  if (u < eps) u = 0.0f;
  if (u > 1.0f - eps) ++i, u = 0.0f;
}

std::vector<float> sample(const Channel& c, float t) {
  std::size_t i = 0;
  float u = 0.0f;
  locate(c.times, t, i, u);
  const std::size_t w = c.width;
  std::vector<float> out(w);
  const bool cubic = c.interpolation == "CUBICSPLINE";
  auto value = [&](std::size_t k, std::size_t j) {
    return cubic ? c.values[(3 * k + 1) * w + j] : c.values[k * w + j];
  };
  if (u == 0.0f || c.interpolation == "STEP") {
    for (std::size_t j = 0; j < w; ++j) out[j] = value(i, j);
    return out;
  }
  if (cubic) {
    const float dt = c.times[i + 1] - c.times[i], u2 = u * u, u3 = u2 * u;
    for (std::size_t j = 0; j < w; ++j) {
      const float p0 = value(i, j), m0 = dt * c.values[(3 * i + 2) * w + j];
      const float p1 = value(i + 1, j), m1 = dt * c.values[(3 * (i + 1)) * w + j];
      out[j] = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
    }
  } else if (c.path == "rotation") {
    const glm::quat a(value(i, 3), value(i, 0), value(i, 1), value(i, 2)),
        b(value(i + 1, 3), value(i + 1, 0), value(i + 1, 1), value(i + 1, 2));
    const glm::quat q = glm::slerp(a, b, u);
    out = {q.x, q.y, q.z, q.w};
  } else {
    for (std::size_t j = 0; j < w; ++j) out[j] = value(i, j) + u * (value(i + 1, j) - value(i, j));
  }
  return out;
}

void apply(const Channel& c, const std::vector<float>& v, Pose& p) {
  Trs& t = p.nodes[static_cast<std::size_t>(c.node)];
  if (c.path == "weights")
    p.weights[c.node] = v;
  else if (c.path == "translation")
    t.t = {v[0], v[1], v[2]}, t.matrix.reset();
  else if (c.path == "scale")
    t.s = {v[0], v[1], v[2]}, t.matrix.reset();
  else if (c.path == "rotation") {
    const glm::quat q(v[3], v[0], v[1], v[2]);
    const float len = glm::length(q);
    t.r = len > 0.0f ? q / len : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    t.matrix.reset();
  }
}

}  // namespace

bool read_animation(const tinygltf::Model& m, const Accessors& acc, int index, Animation& out, Failure& fail) {
  const tinygltf::Animation& a = m.animations[static_cast<std::size_t>(index)];
  out.name = a.name.empty() ? "anim" + std::to_string(index) : a.name;
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    Channel ch;
    if (!read_channel(m, acc, index, c, ch, fail)) return false;
    if (ch.width == 0) continue;
    out.start = out.channels.empty() ? ch.times.front() : std::min(out.start, ch.times.front());
    out.duration = std::max(out.duration, ch.times.back());
    out.channels.push_back(std::move(ch));
  }
  return true;
}

Pose pose_at(const Animation& a, const Pose& rest, float t) {
  Pose p = rest;
  for (const Channel& c : a.channels) apply(c, sample(c, t), p);
  return p;
}

std::vector<float> sample_times(const Animation& a, const ImportOptions& o, bool& closed) {
  std::vector<float> times;
  closed = false;
  if (o.sample == SampleMode::keys) {
    for (const Channel& c : a.channels) times.insert(times.end(), c.times.begin(), c.times.end());
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
  } else {
    // From the first key (Blender's exporter starts at frame 1's time, not 0); k / fps as the
    // writer computes its key times, so that keys land on samples exactly.
    const double keys = std::floor(static_cast<double>(a.duration - a.start) * o.fps + 1e-3);
    for (double k = 0; k <= keys && times.size() <= o.max_frames; ++k)
      times.push_back(a.start + static_cast<float>(k) / o.fps);
  }
  if (times.empty()) times.push_back(0.0f);
  if (times.size() < 2) return times;
  for (const Channel& c : a.channels)
    if (sample(c, times.back()) != sample(c, times.front())) return times;
  times.pop_back();  // the closing key of a loop
  closed = true;
  return times;
}

}  // namespace md2::gltfin
