// The glTF reader's stages, private to its files. tinygltf parses the JSON (and the GLB
// container, buffers and data URIs) into its model; nothing after that trusts an index, count,
// offset or stride from it:
// - import_gltf_accessor.cpp: buffer views (EXT_meshopt_compression decoded first) and every
//   accessor read through bounds checks into floats or indices;
// - import_gltf_scene.cpp: the node tree (cycles refused), the primitives gathered once, and a
//   pose evaluated at a sample (node TRS, morph weights, linear blend skinning);
// - import_gltf_anim.cpp: animation samplers (LINEAR, STEP, CUBICSPLINE) and the sample times;
// - import_gltf.cpp: parsing, the checks on the whole file, and import_gltf itself.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "gltf/common/tinygltf.hpp"
#include "md2/gltf.hpp"

namespace md2::gltfin {

// The first problem found: a diagnostic waiting to be reported.
struct Failure {
  Code code{};
  uint64_t offset = 0;
  std::vector<std::string> args;
};
Diagnostic to_diagnostic(const Failure& f);

// Buffer views' bytes and accessors, checked. bin_offset is where buffer 0's data starts in a
// GLB (the offset diagnostics report is bin_offset + the data's offset in it), 0 for text.
class Accessors {
 public:
  Accessors(const tinygltf::Model& m, uint64_t bin_offset) : m_(m), bin_offset_(bin_offset) {}
  // Decodes every EXT_meshopt_compression view; false with `fail` set on a bad one.
  bool decode_meshopt(Failure& fail);
  // Decodes every KHR_draco_mesh_compression primitive (import_gltf_draco.cpp): its attributes'
  // and indices' accessors then read the decoded values. At most max_points points a primitive.
  bool decode_draco(uint64_t max_points, Failure& fail);
  // count * components floats (normalised integers mapped as glTF defines, others as their
  // value), sparse substitution applied; `types` lists the accepted TINYGLTF_TYPE_*s.
  bool floats(int index, std::initializer_list<int> types, std::vector<float>& out, Failure& fail) const;
  // Unsigned integer data (indices, joints) as uint32.
  bool uints(int index, std::initializer_list<int> types, std::vector<uint32_t>& out, Failure& fail) const;
  const tinygltf::Accessor* get(int index) const;
  // The bytes of a view (decoded when compressed), or nothing with `fail` set.
  std::optional<std::span<const unsigned char>> view(int index, Failure& fail) const;

 private:
  bool check(int index, std::initializer_list<int> types, Failure& fail) const;
  bool typed(int index, std::initializer_list<int> types, Failure& fail) const;
  bool sparse(const tinygltf::Accessor& a, int index, std::vector<float>& out, Failure& fail) const;
  uint64_t where(const tinygltf::Accessor& a) const;
  bool spend(uint64_t values, int index, Failure& fail) const;
  const tinygltf::Model& m_;
  uint64_t bin_offset_ = 0;
  std::map<int, std::vector<unsigned char>> decoded_;
  std::map<int, std::vector<float>> draco_floats_;    // by accessor: a Draco attribute's values
  std::map<int, std::vector<uint32_t>> draco_uints_;  // by accessor: indices, joints
  bool draco_primitive(const tinygltf::Primitive& p, uint64_t max_points, Failure& fail);
  // Values read so far: every accessor read counts, so a file that points many targets,
  // channels or nodes at one large accessor cannot multiply it without bound.
  mutable uint64_t spent_ = 0;
};

// Node transforms as one sample sees them.
struct Trs {
  glm::vec3 t{0.0f}, s{1.0f};
  glm::quat r{1.0f, 0.0f, 0.0f, 0.0f};
  std::optional<glm::mat4> matrix;  // a node's `matrix` (never animated)
  glm::mat4 local() const;
};
struct Pose {
  std::vector<Trs> nodes;                     // one per node
  std::map<int, std::vector<float>> weights;  // animated morph weights per node
};

// One primitive, read once: base attributes, morph targets, skin data, and where its vertices
// go in the merged mesh.
struct Primitive {
  int node = -1, skin = -1;
  std::vector<glm::vec3> positions, normals;  // glTF space, before node or skin transform
  std::vector<std::vector<glm::vec3>> target_positions, target_normals;
  std::vector<float> default_weights;
  // Per vertex: up to 8 influences (JOINTS_0/WEIGHTS_0, then JOINTS_1/WEIGHTS_1), the weights
  // normalised to sum to 1 as engines do.
  std::vector<std::array<uint32_t, 8>> joints;
  std::vector<std::array<float, 8>> joint_weights;
  uint32_t first_vertex = 0;
};
struct Skin {
  std::vector<int> joints;
  std::vector<glm::mat4> inverse_bind;
};

// The scene: nodes in a checked tree, the primitives merged into one vertex list.
struct Scene {
  std::vector<int> parent;  // -1 for roots; nodes outside the scene too
  std::vector<int> order;   // the scene's nodes, parents before children
  std::vector<Primitive> prims;
  std::vector<Skin> skins;
  std::vector<glm::vec2> texcoords;
  std::vector<uint32_t> indices;          // merged, counter-clockwise after the node's mirroring
  int image = -1;                         // the base colour texture's image
  std::vector<int> materials;             // the primitives' glTF materials in order of first use (-1: none)
  std::vector<uint32_t> vertex_material;  // per merged vertex: an index into materials
  std::vector<glm::vec4> colours;         // COLOR_0 per merged vertex, white where a part has none; empty: none has
  uint32_t materials_with_textures = 0;
  bool has_normals = true;
};
// The base colour texture's image of a material, -1 when it has none; its texcoord set.
int base_color_image(const tinygltf::Model& m, int material, int& texcoord);
bool build_scene(const tinygltf::Model& m, const Accessors& acc, const ImportOptions& o, Scene& scene, Failure& fail);
// The rest pose: every node's own TRS (or matrix), no animated weights.
Pose rest_pose(const tinygltf::Model& m);
// One frame of the merged mesh at a pose, in Quake axes and units.
FloatFrame evaluate(const tinygltf::Model& m, const Scene& scene, const Pose& pose, float scale);

// An animation read once: per channel its node, path, interpolation and key data.
struct Channel {
  int node = -1;
  std::string path;  // translation, rotation, scale, weights
  std::string interpolation;
  std::vector<float> times, values;  // values: keys * width (CUBICSPLINE: 3 * keys * width)
  std::size_t width = 0;             // floats per key value
};
struct Animation {
  std::string name;
  std::vector<Channel> channels;
  float start = 0.0f, duration = 0.0f;  // the first and the last key time over the channels
};
bool read_animation(const tinygltf::Model& m, const Accessors& acc, int index, Animation& out, Failure& fail);
// The channels applied over a rest pose at time t.
Pose pose_at(const Animation& a, const Pose& rest, float t);
// The sample times: start + k / fps up to the last key, or the keys; the last dropped when
// every channel there equals its value at the first (a looping animation's closing key).
std::vector<float> sample_times(const Animation& a, const ImportOptions& o, bool& closed);
// --merge-animations: "Armature|walk.001" -> "walk" (after the last '|', less a ".NNN" copy number).
std::string animation_stem(const std::string& name);
// The animations grouped by options.merge_animations, each group one Animation holding every
// channel of its members (in order), from the first key of any to the last; `merged` gets the
// note of each group of more than one.
std::vector<Animation> group_animations(std::vector<Animation> anims, AnimationMerge mode,
                                        std::vector<Diagnostic>& merged);

}  // namespace md2::gltfin
