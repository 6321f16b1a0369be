// Several imports of one mesh joined into one: the frames of each part follow the first's, so
// `convert idle.glb walk.glb run.glb -o tris.md2` plays three clips of one MD2. The parts must
// be the same mesh as build_model will lay it out: the same vertex count, the same triangles
// corner for corner and the same texcoords; positions and normals are the frames' own.
#include <cmath>
#include <string>

#include "md2/core.hpp"

namespace md2 {
namespace {

// Texcoords written by two exports of one file agree to the bit; a part whose values were
// re-encoded (quantised by one exporter, float in another) still agrees to far less than a
// texel of the largest skin an engine takes.
constexpr float kTexcoordTolerance = 1e-5f;

// What of `part` differs from `first`'s mesh, or empty.
std::string mesh_difference(const ImportedMesh& first, const ImportedMesh& part) {
  if (part.texcoords.size() != first.texcoords.size())
    return "its vertex count (" + std::to_string(part.texcoords.size()) + " against " +
           std::to_string(first.texcoords.size()) + ")";
  if (part.indices.size() != first.indices.size())
    return "its triangle count (" + std::to_string(part.indices.size() / 3) + " against " +
           std::to_string(first.indices.size() / 3) + ")";
  for (std::size_t i = 0; i < part.indices.size(); ++i)
    if (part.indices[i] != first.indices[i]) return "triangle " + std::to_string(i / 3) + "'s corners";
  for (std::size_t v = 0; v < part.texcoords.size(); ++v) {
    const glm::vec2 d = part.texcoords[v] - first.texcoords[v];
    if (!(std::fabs(d.x) <= kTexcoordTolerance && std::fabs(d.y) <= kTexcoordTolerance))
      return "vertex " + std::to_string(v) + "'s texcoord";
  }
  return {};
}

void append_part(ImportPart& part, ImportedMesh& out) {
  const auto offset = static_cast<uint32_t>(out.frames.size());
  const bool single = part.mesh.clips.size() == 1;
  for (Clip c : part.mesh.clips) {
    c.first += offset, c.last += offset;
    if (single && !part.stem.empty()) c.name = part.stem;
    out.clips.push_back(std::move(c));
  }
  for (FloatFrame& f : part.mesh.frames) out.frames.push_back(std::move(f));
  out.notes.insert(out.notes.end(), part.mesh.notes.begin(), part.mesh.notes.end());
}

}  // namespace

ImportResult merge_imports(std::vector<ImportPart> parts) {
  ImportResult r;
  if (parts.empty()) return r;
  ImportedMesh out;
  out.texcoords = parts[0].mesh.texcoords;
  out.indices = parts[0].mesh.indices;
  out.image = std::move(parts[0].mesh.image);
  out.image_name = parts[0].mesh.image_name;
  // The materials are the first part's, as its texture is (the parts share texcoords).
  out.materials = std::move(parts[0].mesh.materials);
  out.vertex_material = std::move(parts[0].mesh.vertex_material);
  out.colours = std::move(parts[0].mesh.colours);
  uint64_t vertex_frames = 0;
  for (ImportPart& part : parts) {
    vertex_frames += uint64_t{part.mesh.frames.size()} * out.texcoords.size();
    if (vertex_frames > kMaxImportVertexFrames) {
      r.diagnostics.push_back(
          diagnostic(Code::IMPORT_OVER_LIMIT, 0,
                     {"vertices x frames", std::to_string(vertex_frames), std::to_string(kMaxImportVertexFrames)}));
      return r;
    }
    if (std::string why = mesh_difference(out, part.mesh); !why.empty()) {
      r.diagnostics.push_back(diagnostic(Code::IMPORT_RIG_MISMATCH, 0, {part.name, why, parts[0].name}));
      return r;
    }
    append_part(part, out);
  }
  r.mesh = std::move(out);
  return r;
}

}  // namespace md2
