// The glTF writer's animations: one per clip, keys at the clip's rate, a weights channel per
// mesh with targets. A looping clip closes on its first frame. Every clip's key times share
// one view, and so do their weights (sparse indices and values, or dense values): four views
// in all rather than some per clip and mesh.
#include <algorithm>

#include "gltf_internal.hpp"

namespace md2::gltf {

namespace {

// One mesh's weights for one clip: where they start in the shared streams.
struct MeshKeys {
  std::size_t first_one = 0, ones = 0, first_dense = 0;
};

struct ClipKeys {
  const Clip* clip = nullptr;
  std::size_t first_time = 0, keys = 0;
  std::vector<MeshKeys> meshes;  // one per mesh with targets
};

// Every clip's keys and weights, as the four shared views hold them.
struct Streams {
  std::vector<ClipKeys> clips;
  std::vector<float> times, dense;
  std::vector<uint32_t> one_at;
};

// The first mesh's frame at each key of a clip (a 1-frame clip is held for one frame).
std::vector<uint32_t> key_frames(const Clip& c, std::vector<float>& times) {
  std::vector<uint32_t> frames;
  const uint32_t n = c.last - c.first + 1;
  for (uint32_t k = 0; k < n + (c.loop ? 1 : 0); ++k) {
    times.push_back(static_cast<float>(k) / c.fps);
    frames.push_back(c.first + (k % n));
  }
  if (frames.size() < 2) times.push_back(1.0f / c.fps), frames.push_back(frames[0]);
  return frames;
}

// Weights: keys * targets values, one 1.0 per key that shows a target. Sparse stores only
// those ones (indices strictly increase with the key); dense stores every zero. Another mesh
// shows its own frame of the same number, or its last when it has fewer.
MeshKeys mesh_weights(const MeshInput& mesh, const EncodedMesh& enc, const std::vector<uint32_t>& frames,
                      WeightsLayout layout, Streams& s) {
  const std::size_t targets = enc.prim.targets.size();
  const auto last = static_cast<uint32_t>(mesh.frames.size() - 1);
  MeshKeys mk{s.one_at.size(), 0, s.dense.size()};
  if (layout == WeightsLayout::dense) s.dense.resize(mk.first_dense + frames.size() * targets, 0.0f);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const int target = enc.target_of_frame[std::min(frames[k], last)];
    if (target < 0) continue;
    const std::size_t at = k * targets + static_cast<std::size_t>(target);
    if (layout == WeightsLayout::dense)
      s.dense[mk.first_dense + at] = 1.0f;
    else
      s.one_at.push_back(static_cast<uint32_t>(at));
  }
  mk.ones = s.one_at.size() - mk.first_one;
  return mk;
}

Streams clip_streams(std::span<const MeshInput> meshes, std::span<const EncodedMesh> encoded,
                     std::span<const Clip> clips, WeightsLayout layout) {
  Streams s;
  for (const Clip& c : clips) {
    if (c.first > c.last || c.last >= meshes[0].frames.size()) continue;
    ClipKeys ck{&c, s.times.size(), 0, {}};
    const std::vector<uint32_t> frames = key_frames(c, s.times);
    ck.keys = frames.size();
    for (std::size_t m = 0; m < meshes.size(); ++m)
      if (!encoded[m].prim.targets.empty()) ck.meshes.push_back(mesh_weights(meshes[m], encoded[m], frames, layout, s));
    s.clips.push_back(std::move(ck));
  }
  return s;
}

struct Views {
  int times = -1, dense = -1, index = -1, ones = -1;
};

int key_times(Builder& b, const Streams& s, const ClipKeys& ck, int view) {
  Accessor in;
  in.bufferView = view;
  in.byteOffset = ck.first_time * 4;
  in.componentType = kFloat;
  in.type = TINYGLTF_TYPE_SCALAR;
  in.count = ck.keys;
  in.minValues = {s.times[ck.first_time]};
  in.maxValues = {s.times[ck.first_time + ck.keys - 1]};
  return b.accessor(std::move(in));
}

int key_weights(Builder& b, const ClipKeys& ck, const MeshKeys& mk, std::size_t targets, const Views& v,
                WeightsLayout layout) {
  Accessor w;
  w.componentType = kFloat;
  w.type = TINYGLTF_TYPE_SCALAR;
  w.count = ck.keys * targets;
  if (layout == WeightsLayout::dense) {
    w.bufferView = v.dense;
    w.byteOffset = mk.first_dense * 4;
  } else if (mk.ones > 0) {  // none: an accessor with no data is all zeros
    w.sparse.isSparse = true;
    w.sparse.count = static_cast<int>(mk.ones);
    w.sparse.indices.bufferView = v.index;
    w.sparse.indices.byteOffset = static_cast<int>(mk.first_one * 4);
    w.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    w.sparse.values.bufferView = v.ones;
    w.sparse.values.byteOffset = static_cast<int>(mk.first_one * 4);
  }
  return b.accessor(std::move(w));
}

tinygltf::Animation clip_animation(Builder& b, const Streams& s, const ClipKeys& ck,
                                   std::span<const EncodedMesh> encoded, const Views& v, const GltfOptions& o) {
  tinygltf::Animation anim;
  anim.name = ck.clip->name;
  const int input = key_times(b, s, ck, v.times);
  std::size_t k = 0;
  for (std::size_t m = 0; m < encoded.size(); ++m) {
    const std::size_t targets = encoded[m].prim.targets.size();
    if (targets == 0) continue;
    tinygltf::AnimationSampler smp;
    smp.input = input;
    smp.output = key_weights(b, ck, ck.meshes[k++], targets, v, o.weights);
    smp.interpolation = o.interpolation == Interpolation::step ? "STEP" : "LINEAR";
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size());
    ch.target_node = static_cast<int>(m);
    ch.target_path = "weights";
    anim.samplers.push_back(smp);
    anim.channels.push_back(ch);
  }
  return anim;
}

}  // namespace

void write_animations(Builder& b, std::span<const MeshInput> meshes, std::span<const EncodedMesh> encoded,
                      std::span<const Clip> clips, const GltfOptions& o, GltfStats& st) {
  if (std::all_of(encoded.begin(), encoded.end(), [](const EncodedMesh& e) { return e.prim.targets.empty(); })) return;
  const Streams s = clip_streams(meshes, encoded, clips, o.weights);
  const std::vector<float> ones(s.one_at.size(), 1.0f);
  Views v;
  v.times = s.times.empty() ? -1 : b.view(s.times.data(), s.times.size() * 4, 0);
  v.dense = s.dense.empty() ? -1 : b.view(s.dense.data(), s.dense.size() * 4, 0);
  v.index = s.one_at.empty() ? -1 : b.view(s.one_at.data(), s.one_at.size() * 4, 0);
  v.ones = ones.empty() ? -1 : b.view(ones.data(), ones.size() * 4, 0);
  st.weights_bytes += s.dense.size() * 4 + s.one_at.size() * 8;
  for (const ClipKeys& ck : s.clips) {
    b.model().animations.push_back(clip_animation(b, s, ck, encoded, v, o));
    ++st.clips;
  }
}

}  // namespace md2::gltf
