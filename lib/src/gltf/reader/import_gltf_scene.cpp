// The glTF reader's scene: the node tree checked (every child in range, one parent each, no
// cycle), every triangle primitive of the scene read once into one merged vertex list, and a
// pose evaluated into one frame: node transforms, morph targets with their weights, linear blend
// skinning (joint matrices = joint's world matrix * inverse bind matrix), then Quake axes.
#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/common/internal.hpp"
#include "import_gltf_internal.hpp"

namespace md2::gltfin {
namespace {

using tinygltf::Model;

Failure cycle(std::size_t node) { return {Code::IMPORT_NODE_CYCLE, 0, {std::to_string(node)}}; }

// parent[] for every node, refusing a child out of range, a second parent or a cycle; then
// every node in an order that puts parents first.
bool node_tree(const Model& m, Scene& s, Failure& fail) {
  const std::size_t n = m.nodes.size();
  s.parent.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (const int c : m.nodes[i].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= n) {
        fail = {Code::IMPORT_PARSE,
                0,
                {"node " + std::to_string(i) + " has child " + std::to_string(c) + ", which does not exist"}};
        return false;
      }
      if (s.parent[static_cast<std::size_t>(c)] != -1 || static_cast<std::size_t>(c) == i)
        return fail = cycle(static_cast<std::size_t>(c)), false;
      s.parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  std::vector<int> stack;
  for (std::size_t i = n; i-- > 0;)
    if (s.parent[i] < 0) stack.push_back(static_cast<int>(i));
  while (!stack.empty()) {
    const int at = stack.back();
    stack.pop_back();
    s.order.push_back(at);
    const auto& ch = m.nodes[static_cast<std::size_t>(at)].children;
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  // One parent each: a node no root reaches lies on a cycle.
  if (s.order.size() != n) {
    std::vector<char> seen(n, 0);
    for (const int i : s.order) seen[static_cast<std::size_t>(i)] = 1;
    return fail = cycle(static_cast<std::size_t>(std::find(seen.begin(), seen.end(), 0) - seen.begin())), false;
  }
  return true;
}

// The nodes of the default scene (or of every root when there is no scene), parents first.
std::vector<int> scene_nodes(const Model& m, const Scene& s) {
  std::vector<char> in(m.nodes.size(), m.scenes.empty() ? 1 : 0);
  if (!m.scenes.empty()) {
    const auto& sc = m.scenes[static_cast<std::size_t>(m.defaultScene < 0 ? 0 : m.defaultScene)];
    for (const int r : sc.nodes)
      if (r >= 0 && static_cast<std::size_t>(r) < m.nodes.size()) in[static_cast<std::size_t>(r)] = 1;
  }
  std::vector<int> out;
  for (const int n : s.order) {
    const int p = s.parent[static_cast<std::size_t>(n)];
    if (p >= 0 && in[static_cast<std::size_t>(p)]) in[static_cast<std::size_t>(n)] = 1;
    if (in[static_cast<std::size_t>(n)]) out.push_back(n);
  }
  return out;
}

std::vector<glm::mat4> world_matrices(const Model& m, const Scene& s, const Pose& pose) {
  std::vector<glm::mat4> w(m.nodes.size(), glm::mat4(1.0f));
  for (const int n : s.order) {
    const auto i = static_cast<std::size_t>(n);
    const glm::mat4 local = pose.nodes[i].local();
    w[i] = s.parent[i] >= 0 ? w[static_cast<std::size_t>(s.parent[i])] * local : local;
  }
  return w;
}

std::vector<glm::vec3> vec3s(const std::vector<float>& f) {
  std::vector<glm::vec3> v(f.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
  return v;
}

bool attribute(const Accessors& acc, const std::map<std::string, int>& attrs, const char* name, std::size_t count,
               std::vector<glm::vec3>& out, Failure& fail) {
  const auto it = attrs.find(name);
  if (it == attrs.end()) return true;
  std::vector<float> f;
  if (!acc.floats(it->second, {TINYGLTF_TYPE_VEC3}, f, fail)) return false;
  if (count != SIZE_MAX && f.size() != count * 3) {
    fail = {Code::IMPORT_ACCESSOR_BAD, 0, {std::to_string(it->second), name, "its count differs from POSITION's"}};
    return false;
  }
  out = vec3s(f);
  return true;
}

// Triangles of a primitive, as a list (strips and fans unrolled, each triangle's winding kept).
bool triangles(const Accessors& acc, const tinygltf::Primitive& p, std::size_t vertices, std::vector<uint32_t>& out,
               Failure& fail) {
  std::vector<uint32_t> idx;
  if (p.indices >= 0) {
    if (!acc.uints(p.indices, {TINYGLTF_TYPE_SCALAR}, idx, fail)) return false;
  } else {
    idx.resize(vertices);
    for (std::size_t i = 0; i < vertices; ++i) idx[i] = static_cast<uint32_t>(i);
  }
  for (const uint32_t i : idx)
    if (i >= vertices) {
      fail = {Code::IMPORT_ACCESSOR_BAD,
              0,
              {std::to_string(p.indices), "indices",
               "index " + std::to_string(i) + " past " + std::to_string(vertices) + " vertices"}};
      return false;
    }
  if (p.mode == TINYGLTF_MODE_TRIANGLES || p.mode == -1) {
    out.assign(idx.begin(), idx.end() - static_cast<std::ptrdiff_t>(idx.size() % 3));
  } else if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 2; i < idx.size(); ++i)
      if (i % 2 == 0)
        out.insert(out.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else
        out.insert(out.end(), {idx[i - 1], idx[i - 2], idx[i]});
  } else if (p.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (std::size_t i = 2; i < idx.size(); ++i) out.insert(out.end(), {idx[0], idx[i - 1], idx[i]});
  }
  return true;
}

bool read_skin(const Model& m, const Accessors& acc, int index, Skin& out, Failure& fail) {
  const tinygltf::Skin& s = m.skins[static_cast<std::size_t>(index)];
  for (const int j : s.joints)
    if (j < 0 || static_cast<std::size_t>(j) >= m.nodes.size()) {
      fail = {Code::IMPORT_PARSE,
              0,
              {"skin " + std::to_string(index) + " names node " + std::to_string(j) + ", which does not exist"}};
      return false;
    }
  out.joints = s.joints;
  out.inverse_bind.assign(s.joints.size(), glm::mat4(1.0f));
  if (s.inverseBindMatrices < 0) return true;
  std::vector<float> f;
  if (!acc.floats(s.inverseBindMatrices, {TINYGLTF_TYPE_MAT4}, f, fail)) return false;
  if (f.size() < s.joints.size() * 16) {
    fail = {Code::IMPORT_ACCESSOR_BAD,
            0,
            {std::to_string(s.inverseBindMatrices), "inverseBindMatrices", "fewer than its joints"}};
    return false;
  }
  for (std::size_t j = 0; j < s.joints.size(); ++j) out.inverse_bind[j] = glm::make_mat4(f.data() + 16 * j);
  return true;
}

// One set of influences (JOINTS_n/WEIGHTS_n) into slots 4n..4n+3 of every vertex.
bool influence_set(const Accessors& acc, const tinygltf::Primitive& p, int set, const Skin& skin, Primitive& out,
                   Failure& fail) {
  const std::string js = "JOINTS_" + std::to_string(set), ws = "WEIGHTS_" + std::to_string(set);
  const auto j = p.attributes.find(js), w = p.attributes.find(ws);
  if (j == p.attributes.end() || w == p.attributes.end()) {
    if (set == 0) fail = {Code::IMPORT_UNSUPPORTED, 0, {"a skinned primitive", "without JOINTS_0 and WEIGHTS_0"}};
    return set != 0;
  }
  std::vector<uint32_t> ji;
  std::vector<float> wf;
  if (!acc.uints(j->second, {TINYGLTF_TYPE_VEC4}, ji, fail) || !acc.floats(w->second, {TINYGLTF_TYPE_VEC4}, wf, fail))
    return false;
  if (ji.size() != out.positions.size() * 4 || wf.size() != ji.size()) {
    fail = {Code::IMPORT_ACCESSOR_BAD, 0, {std::to_string(j->second), js + "/" + ws, "counts differ from POSITION's"}};
    return false;
  }
  for (std::size_t v = 0; v < out.positions.size(); ++v)
    for (std::size_t k = 0; k < 4; ++k) {
      out.joints[v][4 * set + k] = ji[4 * v + k];
      out.joint_weights[v][4 * set + k] = wf[4 * v + k];
      if (wf[4 * v + k] != 0.0f && ji[4 * v + k] >= skin.joints.size()) {
        fail = {Code::IMPORT_ACCESSOR_BAD,
                0,
                {std::to_string(j->second), js,
                 "joint " + std::to_string(ji[4 * v + k]) + " past the skin's " + std::to_string(skin.joints.size())}};
        return false;
      }
    }
  return true;
}

bool skin_attributes(const Accessors& acc, const tinygltf::Primitive& p, const Skin& skin, Primitive& out,
                     Failure& fail) {
  out.joints.assign(out.positions.size(), {});
  out.joint_weights.assign(out.positions.size(), {});
  if (!influence_set(acc, p, 0, skin, out, fail) || !influence_set(acc, p, 1, skin, out, fail)) return false;
  for (std::array<float, 8>& w : out.joint_weights) {  // weights that do not sum to 1, normalised
    float sum = 0.0f;
    for (const float x : w) sum += x;
    if (sum > 0.0f && std::isfinite(sum) && std::fabs(sum - 1.0f) > 1e-5f)
      for (float& x : w) x /= sum;
  }
  return true;
}

// Whether a skinned primitive is mirrored at rest: its first vertex's strongest joint's matrix
// (joint at rest x inverse bind) turns space inside out.
bool skin_mirrored(const Primitive& p, const Skin& skin, const std::vector<glm::mat4>& rest) {
  if (p.joints.empty()) return false;
  const std::array<float, 8>& w = p.joint_weights[0];
  const std::size_t k = static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
  const uint32_t j = p.joints[0][k];
  if (j >= skin.joints.size()) return false;
  return glm::determinant(rest[static_cast<std::size_t>(skin.joints[j])] * skin.inverse_bind[j]) < 0.0f;
}

// Default weights: the node's, else the mesh's, else zeros (glTF 2.0, 3.7.2.2).
bool morph_targets(const Accessors& acc, const tinygltf::Primitive& p, const tinygltf::Mesh& mesh,
                   const std::vector<double>& node_weights, Primitive& out, Failure& fail) {
  for (const auto& t : p.targets) {
    out.target_positions.emplace_back();
    out.target_normals.emplace_back();
    if (!attribute(acc, t, "POSITION", out.positions.size(), out.target_positions.back(), fail) ||
        !attribute(acc, t, "NORMAL", out.positions.size(), out.target_normals.back(), fail))
      return false;
  }
  out.default_weights.assign(p.targets.size(), 0.0f);
  const std::vector<double>& w = node_weights.empty() ? mesh.weights : node_weights;
  for (std::size_t i = 0; i < std::min(w.size(), p.targets.size()); ++i)
    out.default_weights[i] = static_cast<float>(w[i]);
  return true;
}

struct Gather {
  const Model& m;
  const Accessors& acc;
  const ImportOptions& o;
  Scene& s;
  Failure& fail;
  std::vector<glm::mat4> rest;  // world matrices at rest: a mirroring one flips the winding
  std::vector<int> images;      // distinct base colour images, in order of first use
  std::map<int, int> skin_index;

  bool primitive(int node, const tinygltf::Primitive& p, const tinygltf::Mesh& mesh);
  bool skin_of(int node, const tinygltf::Primitive& p, Primitive& out);
  bool material_and_colours(const tinygltf::Primitive& p, std::size_t vertices);
  bool node(int n);
};

// The primitive's material for each of its vertices, and its COLOR_0 (RGB or RGBA, normalised
// integers or floats), white for the parts before that had none.
bool Gather::material_and_colours(const tinygltf::Primitive& p, std::size_t vertices) {
  const int material = p.material >= 0 && static_cast<std::size_t>(p.material) < m.materials.size() ? p.material : -1;
  auto slot = std::find(s.materials.begin(), s.materials.end(), material);
  if (slot == s.materials.end()) slot = s.materials.insert(slot, material);
  s.vertex_material.insert(s.vertex_material.end(), vertices, static_cast<uint32_t>(slot - s.materials.begin()));
  const auto it = p.attributes.find("COLOR_0");
  if (it == p.attributes.end()) {
    if (!s.colours.empty()) s.colours.resize(s.texcoords.size() + vertices, glm::vec4(1.0f));
    return true;
  }
  const tinygltf::Accessor* a = acc.get(it->second);
  const std::size_t width = a && a->type == TINYGLTF_TYPE_VEC3 ? 3 : 4;
  std::vector<float> c;
  if (!acc.floats(it->second, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, c, fail)) return false;
  if (c.size() != vertices * width)
    return fail = {Code::IMPORT_ACCESSOR_BAD,
                   0,
                   {std::to_string(it->second), "COLOR_0", "its count differs from POSITION's"}},
           false;
  s.colours.resize(s.texcoords.size(), glm::vec4(1.0f));
  for (std::size_t v = 0; v < vertices; ++v)
    s.colours.emplace_back(c[v * width], c[v * width + 1], c[v * width + 2], width == 4 ? c[v * width + 3] : 1.0f);
  return true;
}

// The node's skin (read once), and the primitive's influences on it.
bool Gather::skin_of(int node_index, const tinygltf::Primitive& p, Primitive& out) {
  const int skin = m.nodes[static_cast<std::size_t>(node_index)].skin;
  if (skin < 0) return true;
  if (static_cast<std::size_t>(skin) >= m.skins.size())
    return fail = {Code::IMPORT_PARSE, 0, {"node " + std::to_string(node_index) + " names a skin that does not exist"}},
           false;
  if (!skin_index.count(skin)) {
    s.skins.emplace_back();
    if (!read_skin(m, acc, skin, s.skins.back(), fail)) return false;
    skin_index[skin] = static_cast<int>(s.skins.size() - 1);
  }
  out.skin = skin_index[skin];
  return skin_attributes(acc, p, s.skins[static_cast<std::size_t>(out.skin)], out, fail);
}

bool Gather::primitive(int node_index, const tinygltf::Primitive& p, const tinygltf::Mesh& mesh) {
  if (p.mode != -1 && p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      p.mode != TINYGLTF_MODE_TRIANGLE_FAN)
    return true;
  if (!p.attributes.count("POSITION")) return true;
  Primitive out;
  out.node = node_index;
  if (!attribute(acc, p.attributes, "POSITION", SIZE_MAX, out.positions, fail)) return false;
  if (s.texcoords.size() + out.positions.size() > o.max_vertices)
    return fail = {Code::IMPORT_OVER_LIMIT,
                   0,
                   {"source vertices", std::to_string(s.texcoords.size() + out.positions.size()),
                    std::to_string(o.max_vertices)}},
           false;
  if (!attribute(acc, p.attributes, "NORMAL", out.positions.size(), out.normals, fail) ||
      !morph_targets(acc, p, mesh, m.nodes[static_cast<std::size_t>(node_index)].weights, out, fail))
    return false;
  if (out.normals.empty()) s.has_normals = false;
  int set = 0;
  const int image = base_color_image(m, p.material, set);
  if (image >= 0 && std::find(images.begin(), images.end(), image) == images.end()) images.push_back(image);
  std::vector<float> uv(out.positions.size() * 2, 0.0f);
  if (const auto it = p.attributes.find("TEXCOORD_" + std::to_string(set)); it != p.attributes.end()) {
    if (!acc.floats(it->second, {TINYGLTF_TYPE_VEC2}, uv, fail)) return false;
    if (uv.size() != out.positions.size() * 2)
      return fail = {Code::IMPORT_ACCESSOR_BAD,
                     0,
                     {std::to_string(it->second), "TEXCOORD", "its count differs from POSITION's"}},
             false;
  }
  if (!skin_of(node_index, p, out)) return false;
  std::vector<uint32_t> tris;
  if (!triangles(acc, p, out.positions.size(), tris, fail)) return false;
  out.first_vertex = static_cast<uint32_t>(s.texcoords.size());
  if (!material_and_colours(p, out.positions.size())) return false;
  for (std::size_t i = 0; i < uv.size(); i += 2) s.texcoords.emplace_back(uv[i], uv[i + 1]);
  const bool mirrored = out.skin < 0 ? glm::determinant(rest[static_cast<std::size_t>(node_index)]) < 0.0f
                                     : skin_mirrored(out, s.skins[static_cast<std::size_t>(out.skin)], rest);
  for (std::size_t t = 0; t + 2 < tris.size(); t += 3)
    for (const std::size_t c : {t, mirrored ? t + 2 : t + 1, mirrored ? t + 1 : t + 2})
      s.indices.push_back(out.first_vertex + tris[c]);
  if (s.indices.size() / 3 > static_cast<std::size_t>(Limits{}.max_tris))
    return fail = {Code::IMPORT_OVER_LIMIT,
                   0,
                   {"triangles", std::to_string(s.indices.size() / 3), std::to_string(Limits{}.max_tris)}},
           false;
  s.prims.push_back(std::move(out));
  return true;
}

bool Gather::node(int n) {
  const tinygltf::Node& node = m.nodes[static_cast<std::size_t>(n)];
  if (node.mesh < 0) return true;
  if (static_cast<std::size_t>(node.mesh) >= m.meshes.size())
    return fail = {Code::IMPORT_PARSE,
                   0,
                   {"node " + std::to_string(n) + " names mesh " + std::to_string(node.mesh) +
                    ", which does not exist"}},
           false;
  const tinygltf::Mesh& mesh = m.meshes[static_cast<std::size_t>(node.mesh)];
  if (!o.mesh.empty() && mesh.name != o.mesh && node.name != o.mesh) return true;
  for (const tinygltf::Primitive& p : mesh.primitives)
    if (!primitive(n, p, mesh)) return false;
  return true;
}

}  // namespace

// The base colour texture's image of a material, -1 when it has none; its texcoord set.
int base_color_image(const tinygltf::Model& m, int material, int& texcoord) {
  texcoord = 0;
  if (material < 0 || static_cast<std::size_t>(material) >= m.materials.size()) return -1;
  const tinygltf::TextureInfo& t =
      m.materials[static_cast<std::size_t>(material)].pbrMetallicRoughness.baseColorTexture;
  texcoord = std::max(0, t.texCoord);
  if (t.index < 0 || static_cast<std::size_t>(t.index) >= m.textures.size()) return -1;
  const int src = m.textures[static_cast<std::size_t>(t.index)].source;
  return src >= 0 && static_cast<std::size_t>(src) < m.images.size() ? src : -1;
}

glm::mat4 Trs::local() const {
  if (matrix) return *matrix;
  return glm::translate(glm::mat4(1.0f), t) * glm::mat4_cast(r) * glm::scale(glm::mat4(1.0f), s);
}

Pose rest_pose(const Model& m) {
  Pose p;
  p.nodes.resize(m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const tinygltf::Node& n = m.nodes[i];
    Trs& t = p.nodes[i];
    if (n.matrix.size() == 16) {
      glm::mat4 mm;
      for (int k = 0; k < 16; ++k) glm::value_ptr(mm)[k] = static_cast<float>(n.matrix[static_cast<std::size_t>(k)]);
      t.matrix = mm;
    }
    if (n.translation.size() == 3) t.t = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.scale.size() == 3) t.s = {n.scale[0], n.scale[1], n.scale[2]};
    if (n.rotation.size() == 4)
      t.r = glm::normalize(glm::quat(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                                     static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2])));
  }
  return p;
}

bool build_scene(const Model& m, const Accessors& acc, const ImportOptions& o, Scene& s, Failure& fail) {
  if (m.defaultScene >= 0 && static_cast<std::size_t>(m.defaultScene) >= m.scenes.size())
    return fail = {Code::IMPORT_PARSE, 0, {"scene " + std::to_string(m.defaultScene) + " does not exist"}}, false;
  if (!node_tree(m, s, fail)) return false;
  Gather g{m, acc, o, s, fail, world_matrices(m, s, rest_pose(m)), {}, {}};
  for (const int n : scene_nodes(m, s))
    if (!g.node(n)) return false;
  if (s.indices.empty()) {
    fail = {
        Code::IMPORT_NO_GEOMETRY, 0, {o.mesh.empty() ? std::string(" in the scene") : " in a mesh named " + o.mesh}};
    return false;
  }
  s.image = g.images.empty() ? -1 : g.images[0];
  s.materials_with_textures = static_cast<uint32_t>(g.images.size());
  return true;
}

namespace {

// Quake (x, y, z) from glTF: glTF = scale * Quake (y, z, x).

void morph(const Primitive& p, const std::vector<float>& w, std::vector<glm::vec3>& pos, std::vector<glm::vec3>& nrm) {
  pos = p.positions;
  nrm = p.normals;
  for (std::size_t t = 0; t < std::min(w.size(), p.target_positions.size()); ++t) {
    if (w[t] == 0.0f) continue;
    for (std::size_t v = 0; v < p.target_positions[t].size(); ++v) pos[v] += w[t] * p.target_positions[t][v];
    for (std::size_t v = 0; v < std::min(nrm.size(), p.target_normals[t].size()); ++v)
      nrm[v] += w[t] * p.target_normals[t][v];
  }
}

}  // namespace

FloatFrame evaluate(const Model& m, const Scene& s, const Pose& pose, float scale) {
  const std::vector<glm::mat4> world = world_matrices(m, s, pose);
  FloatFrame f;
  f.positions.resize(s.texcoords.size());
  if (s.has_normals) f.normals.resize(s.texcoords.size());
  std::vector<glm::vec3> pos, nrm;
  std::vector<std::vector<glm::mat4>> skin_joints(s.skins.size());  // each skin's joint matrices
  for (std::size_t k = 0; k < s.skins.size(); ++k)
    for (std::size_t j = 0; j < s.skins[k].joints.size(); ++j)
      skin_joints[k].push_back(world[static_cast<std::size_t>(s.skins[k].joints[j])] * s.skins[k].inverse_bind[j]);
  for (const Primitive& p : s.prims) {
    const auto wit = pose.weights.find(p.node);
    morph(p, wit != pose.weights.end() ? wit->second : p.default_weights, pos, nrm);
    static const std::vector<glm::mat4> kNone;
    const std::vector<glm::mat4>& joints = p.skin >= 0 ? skin_joints[static_cast<std::size_t>(p.skin)] : kNone;
    const glm::mat4& node = world[static_cast<std::size_t>(p.node)];
    for (std::size_t v = 0; v < pos.size(); ++v) {
      glm::mat4 mm = node;
      if (p.skin >= 0) {
        mm = glm::mat4(0.0f);
        for (std::size_t k = 0; k < 8; ++k)
          if (p.joint_weights[v][k] != 0.0f) mm += p.joint_weights[v][k] * joints[p.joints[v][k]];
      }
      f.positions[p.first_vertex + v] = quake_direction(glm::vec3(mm * glm::vec4(pos[v], 1.0f))) / scale;
      if (!s.has_normals) continue;
      const glm::vec3 n = glm::inverseTranspose(glm::mat3(mm)) * nrm[v];
      f.normals[p.first_vertex + v] = quake_direction(detail::normalize_or(n, glm::vec3(0.0f)));
    }
  }
  return f;
}

}  // namespace md2::gltfin
