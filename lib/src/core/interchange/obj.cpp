// OBJ writer: one frame per file, the MD2's own indexing (v per xyz, vt per st, vn per xyz).
#include <cstdio>
#include <string>

#include "md2/core.hpp"

namespace md2 {
namespace {

void append(std::string& s, const char* fmt, float a, float b, float c) {
  char buf[96];
  const int n =
      std::snprintf(buf, sizeof buf, fmt, static_cast<double>(a), static_cast<double>(b), static_cast<double>(c));
  s.append(buf, static_cast<std::size_t>(n));
}

}  // namespace

std::string write_obj(const Model& m, const FloatFrame& f, const ObjOptions& o) {
  std::string s;
  s.reserve(m.num_xyz * 80 + m.st.size() * 24 + m.tris.size() * 40 + 256);
  s += "# md2tool: " + (f.name.empty() ? std::string("frame") : f.name) + "\n";
  if (!o.mtl_file.empty()) s += "mtllib " + o.mtl_file + "\n";
  s += "o " + (f.name.empty() ? std::string("frame") : f.name) + "\n";
  for (const glm::vec3& p : f.positions) {
    const glm::vec3 g = gltf_direction(p) * o.scale;  // Y up, like the glTF writer
    append(s, "v %.6g %.6g %.6g\n", g.x, g.y, g.z);
  }
  for (const St& st : m.st) {
    const float u = static_cast<float>(st.s) / static_cast<float>(m.skinwidth);
    const float v = 1.0f - static_cast<float>(st.t) / static_cast<float>(m.skinheight);  // OBJ: origin bottom-left
    char buf[64];
    const int n = std::snprintf(buf, sizeof buf, "vt %.6g %.6g\n", static_cast<double>(u), static_cast<double>(v));
    s.append(buf, static_cast<std::size_t>(n));
  }
  for (const glm::vec3& nrm : f.normals) {
    const glm::vec3 g = gltf_direction(nrm);
    append(s, "vn %.6g %.6g %.6g\n", g.x, g.y, g.z);
  }
  s += "usemtl " + o.material + "\ns off\n";
  for (const Triangle& t : m.tris) {
    if (t.xyz[0] == t.xyz[1] || t.xyz[1] == t.xyz[2] || t.xyz[0] == t.xyz[2]) continue;  // draws nothing
    // Counter-clockwise: corners 0, 2, 1 of the MD2's clockwise triangle. OBJ indices are 1-based.
    char buf[128];
    const int n =
        std::snprintf(buf, sizeof buf, "f %u/%u/%u %u/%u/%u %u/%u/%u\n", t.xyz[0] + 1u, t.st[0] + 1u, t.xyz[0] + 1u,
                      t.xyz[2] + 1u, t.st[2] + 1u, t.xyz[2] + 1u, t.xyz[1] + 1u, t.st[1] + 1u, t.xyz[1] + 1u);
    s.append(buf, static_cast<std::size_t>(n));
  }
  return s;
}

std::string write_mtl(const std::string& material, const std::string& texture) {
  std::string s = "# md2tool\nnewmtl " + material + "\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\n";
  if (!texture.empty()) s += "map_Kd " + texture + "\n";
  return s;
}

}  // namespace md2
