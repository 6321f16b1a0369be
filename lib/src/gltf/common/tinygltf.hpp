// The one tinygltf configuration of the glTF part, for the writer and the reader alike: images
// are md2tool's own business (no stb inside tinygltf, no external image loading), and the JSON
// library is the system's nlohmann/json. tinygltf.cpp alone compiles tinygltf's implementation.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_INCLUDE_JSON
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <string>

namespace md2::gltf {

// tinygltf's own serialisers (static in its implementation, so called through tinygltf.cpp): a
// JSON value as tinygltf's Value, a model's JSON tree (everything but buffers and images), an
// image's JSON object.
void json_to_value(const nlohmann::json& j, tinygltf::Value* out);
void serialize_model(tinygltf::Model* model, nlohmann::json& out);
void serialize_image(const tinygltf::Image& image, const std::string& uri, nlohmann::json& out);

}  // namespace md2::gltf
