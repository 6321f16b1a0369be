// KHR_draco_mesh_compression input: each compressed primitive's buffer view is decoded with
// Draco (draco.cpp, the one file that includes it) before the scene is read, and the decoded
// values stand in for its attributes' and indices' accessors, with the same checks as any other:
// the counts must be the accessors' own, the values finite.
#include <cmath>

#include "core/common/internal.hpp"
#include "gltf/common/draco.hpp"
#include "import_gltf_internal.hpp"

namespace md2::gltfin {

namespace {

// Named by the primitive's POSITION accessor, which every Draco primitive has.
Failure draco_failure(const tinygltf::Primitive& p, int view, const std::string& why) {
  const auto pos = p.attributes.find("POSITION");
  return {Code::IMPORT_ACCESSOR_BAD,
          0,
          {pos == p.attributes.end() ? std::string("POSITION") : std::to_string(pos->second),
           "KHR_draco_mesh_compression in buffer view " + std::to_string(view), why}};
}

// An integer attribute's decoded values (JOINTS_n, or any accessor that claims an integer
// type) as the whole numbers its component type can hold, as an undecoded accessor's would be;
// false for any other value (a hostile stream decodes to 7.7e26 or 2.5 as readily, and no cast
// to uint32_t may meet those).
bool whole_numbers(const std::vector<float>& values, int component, std::vector<uint32_t>& out) {
  const double most = component == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 255.0
                      : component == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 65535.0
                                                                            : 4294967295.0;
  out.clear();
  out.reserve(values.size());
  for (const float f : values) {
    if (!(f >= 0.0f) || f > most || std::floor(f) != f) return false;
    out.push_back(static_cast<uint32_t>(f));
  }
  return true;
}

}  // namespace

bool Accessors::draco_primitive(const tinygltf::Primitive& p, uint64_t max_points, Failure& fail) {
  const tinygltf::Value& e = p.extensions.at("KHR_draco_mesh_compression");
  const tinygltf::Value& view_v = e.Get("bufferView");
  const tinygltf::Value& attrs = e.Get("attributes");
  if (!view_v.IsInt() || !attrs.IsObject())
    return fail = {Code::IMPORT_PARSE, 0, {"KHR_draco_mesh_compression without bufferView or attributes"}}, false;
  const int view_index = view_v.Get<int>();
  const auto bytes = view(view_index, fail);
  if (!bytes) return false;
  std::vector<detail::DracoWanted> wanted;
  std::vector<int> accessors;
  for (const std::string& name : attrs.Keys()) {
    const auto a = p.attributes.find(name);
    const tinygltf::Value& id = attrs.Get(name);
    if (a == p.attributes.end() || !id.IsInt() || !get(a->second)) continue;  // nothing reads it
    wanted.push_back({id.Get<int>(), tinygltf::GetNumComponentsInType(static_cast<uint32_t>(get(a->second)->type))});
    accessors.push_back(a->second);
  }
  detail::DracoDecoded d = detail::draco_decode(*bytes, wanted, max_points);
  if (!d.error.empty()) return fail = draco_failure(p, view_index, d.error), false;
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const tinygltf::Accessor& a = *get(accessors[i]);
    if (a.count != d.points)
      return fail = draco_failure(p, view_index,
                                  "accessor " + std::to_string(accessors[i]) + " has " + std::to_string(a.count) +
                                      " values, the Draco mesh " + std::to_string(d.points) + " points"),
             false;
    for (const float f : d.attributes[i])
      if (!std::isfinite(f) || std::fabs(f) > static_cast<float>(detail::kMaxCoordinate))
        return fail = draco_failure(p, view_index, "a value that is not a finite number within 1e30"), false;
    const bool integers = a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized;
    if (integers && !whole_numbers(d.attributes[i], a.componentType, draco_uints_[accessors[i]]))
      return fail = draco_failure(p, view_index, "a value that is not a whole number its component type holds"), false;
    draco_floats_[accessors[i]] = std::move(d.attributes[i]);
  }
  for (const uint32_t i : d.indices)
    if (i >= d.points) return fail = draco_failure(p, view_index, "an index past its points"), false;
  if (p.indices >= 0) {
    if (get(p.indices) && get(p.indices)->count != d.indices.size())
      return fail = draco_failure(p, view_index, "its indices accessor's count is not the Draco mesh's"), false;
    draco_uints_[p.indices] = std::move(d.indices);
  }
  return true;
}

bool Accessors::decode_draco(uint64_t max_points, Failure& fail) {
  for (const tinygltf::Mesh& mesh : m_.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives)
      if (p.extensions.count("KHR_draco_mesh_compression") && !draco_primitive(p, max_points, fail)) return false;
  return true;
}

}  // namespace md2::gltfin
