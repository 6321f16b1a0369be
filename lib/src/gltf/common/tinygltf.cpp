// The one translation unit that compiles tinygltf's implementation, for the writer and the reader
// alike, and the three of its serialisers the writer uses: tinygltf declares them static, so only
// this file can call them.
#define TINYGLTF_IMPLEMENTATION
#include "tinygltf.hpp"

namespace md2::gltf {

void json_to_value(const nlohmann::json& j, tinygltf::Value* out) { tinygltf::ParseJsonAsValue(out, j); }

void serialize_model(tinygltf::Model* model, nlohmann::json& out) { tinygltf::SerializeGltfModel(model, out); }

void serialize_image(const tinygltf::Image& image, const std::string& uri, nlohmann::json& out) {
  tinygltf::SerializeGltfImage(image, uri, out);
}

}  // namespace md2::gltf
