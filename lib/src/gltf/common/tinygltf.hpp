// The one tinygltf configuration of the glTF part, for the writer and the reader alike: images
// are md2tool's own business (no stb inside tinygltf, no external image loading), and the JSON
// library is the system's nlohmann/json. gltf.cpp alone compiles tinygltf's implementation.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_INCLUDE_JSON
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
