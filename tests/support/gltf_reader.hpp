// A small glTF reader for tests, independent of the writer: GLB or .gltf JSON + .bin, accessors
// (sparse included) read as floats or indices.
#pragma once

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "md2/md2.hpp"

namespace md2test {

struct Gltf {
  nlohmann::json j;
  std::vector<std::byte> bin;

  static Gltf from_glb(const std::vector<std::byte>& b) {
    const auto u32 = [&](std::size_t at) {
      uint32_t v;
      std::memcpy(&v, b.data() + at, 4);
      return v;
    };
    if (b.size() < 20 || u32(0) != 0x46546C67 || u32(4) != 2 || u32(8) != b.size())
      throw std::runtime_error("bad GLB header");
    const uint32_t json_len = u32(12);
    if (u32(16) != 0x4E4F534A || json_len % 4) throw std::runtime_error("bad JSON chunk");
    Gltf g;
    g.j = nlohmann::json::parse(reinterpret_cast<const char*>(b.data()) + 20,
                                reinterpret_cast<const char*>(b.data()) + 20 + json_len);
    const std::size_t bin_at = 20 + json_len;
    if (bin_at < b.size()) {
      const uint32_t bin_len = u32(bin_at);
      if (u32(bin_at + 4) != 0x004E4942 || bin_at + 8 + bin_len != b.size()) throw std::runtime_error("bad BIN chunk");
      g.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(bin_at + 8), b.end());
    }
    return g;
  }

  const std::byte* view_data(int view, std::size_t offset) const {
    const auto& bv = j["bufferViews"][view];
    return bin.data() + bv.value("byteOffset", std::size_t{0}) + offset;
  }

  static std::size_t components(const std::string& type) {
    return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
  }

  // One component; a normalised integer as glTF defines it (signed: max(c / MAX, -1)).
  static double read_component(const std::byte* p, int type, bool normalized = false) {
    switch (type) {
      case 5126: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case 5125: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      case 5123: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : v;
      }
      case 5122: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0, -1.0) : v;
      }
      case 5121: {
        const auto v = std::to_integer<uint8_t>(*p);
        return normalized ? v / 255.0 : v;
      }
      case 5120: {
        const auto v = static_cast<int8_t>(std::to_integer<uint8_t>(*p));
        return normalized ? std::max(v / 127.0, -1.0) : v;
      }
    }
    throw std::runtime_error("unexpected component type");
  }
  static std::size_t component_size(int type) {
    return type == 5126 || type == 5125 ? 4 : type == 5123 || type == 5122 ? 2 : 1;
  }

  // Every component of an accessor, sparse substitutions applied.
  std::vector<double> read(int index) const {
    const auto& a = j["accessors"][index];
    const std::size_t n = a["count"].get<std::size_t>() * components(a["type"]);
    const int ct = a["componentType"];
    std::vector<double> out(n, 0.0);
    const bool normalized = a.value("normalized", false);
    if (a.contains("bufferView")) {
      const std::size_t cs = component_size(ct), comps = components(a["type"]);
      const auto& bv = j["bufferViews"][a["bufferView"].get<std::size_t>()];
      const std::size_t stride = bv.value("byteStride", cs * comps);  // elements may be padded
      const std::byte* p = view_data(a["bufferView"], a.value("byteOffset", std::size_t{0}));
      for (std::size_t i = 0; i < n; ++i)
        out[i] = read_component(p + (i / comps) * stride + (i % comps) * cs, ct, normalized);
    }
    if (a.contains("sparse")) {
      const auto& s = a["sparse"];
      const std::size_t count = s["count"], comps = components(a["type"]);
      const int ict = s["indices"]["componentType"];
      const std::byte* ip = view_data(s["indices"]["bufferView"], s["indices"].value("byteOffset", std::size_t{0}));
      const std::byte* vp = view_data(s["values"]["bufferView"], s["values"].value("byteOffset", std::size_t{0}));
      for (std::size_t k = 0; k < count; ++k) {
        const auto i = static_cast<std::size_t>(read_component(ip + k * component_size(ict), ict));
        for (std::size_t c = 0; c < comps; ++c)
          out[i * comps + c] = read_component(vp + (k * comps + c) * component_size(ct), ct);
      }
    }
    return out;
  }
};

// The pixels of a glTF's embedded image as RGBA (none, with a failure, when it does not decode).
inline md2::RgbaImage glb_image(const Gltf& g, int image) {
  const auto& bv = g.j["bufferViews"][g.j["images"][image]["bufferView"].get<int>()];
  const std::byte* p = g.bin.data() + bv.value("byteOffset", std::size_t{0});
  const md2::ImageResult r = md2::decode_image({p, bv["byteLength"].get<std::size_t>()});
  EXPECT_TRUE(r.image);
  return r.image.value_or(md2::RgbaImage{});
}

}  // namespace md2test
