// import_obj_sequence: write_obj's frames read back, the OBJ syntax it does not write itself
// (relative indices, quads, v//vn, comments), and every refusal with its code and offset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>

#include "support/helpers.hpp"

namespace {

md2::ImportResult import(const std::vector<std::string>& texts, const std::vector<std::string>& names,
                         const md2::ImportOptions& options = {}) {
  const std::vector<std::string_view> t(texts.begin(), texts.end()), n(names.begin(), names.end());
  return md2::import_obj_sequence(t, n, options);
}

md2::ImportResult import_one(const std::string& text, const md2::ImportOptions& options = {}) {
  return import({text}, {"one.obj"}, options);
}

// The one diagnostic of a refused import.
md2::Diagnostic refusal(const md2::ImportResult& r) {
  EXPECT_FALSE(r.mesh.has_value());
  EXPECT_EQ(r.diagnostics.size(), 1u);
  return r.diagnostics.empty() ? md2::Diagnostic{} : r.diagnostics[0];
}

void expect_near(glm::vec3 got, glm::vec3 want, const char* what) {
  const float tol = 1e-3f * std::max(1.0f, glm::length(want));
  EXPECT_LE(glm::length(got - want), tol) << what << ": (" << got.x << ", " << got.y << ", " << got.z << ") vs ("
                                          << want.x << ", " << want.y << ", " << want.z << ")";
}

md2::ImportOptions with_scale(float scale) {
  md2::ImportOptions o;
  o.scale = scale;
  return o;
}

bool degenerate(const md2::Triangle& t) { return t.xyz[0] == t.xyz[1] || t.xyz[1] == t.xyz[2] || t.xyz[0] == t.xyz[2]; }

constexpr std::string_view kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

}  // namespace

TEST(ImportObj, WriteObjFramesReadBackAsTheDecodedMd2) {
  const md2::Model m = md2::make_sample().model;
  ASSERT_GE(m.frames.size(), 3u);
  const md2::ObjOptions oo{.scale = 1.0f / 32, .mtl_file = "sample.mtl", .material = "skin"};
  std::vector<md2::FloatFrame> decoded;
  std::vector<std::string> texts, names;
  for (std::size_t f = 0; f < 3; ++f) {
    decoded.push_back(md2::decode_frame(m.frames[f]));
    texts.push_back(md2::write_obj(m, decoded.back(), oo));
    names.push_back("sample_000" + std::to_string(f) + ".obj");
  }
  md2::ImportOptions options = with_scale(oo.scale);
  options.fps = 12.0f;
  const md2::ImportResult r = import(texts, names, options);
  ASSERT_TRUE(r.mesh.has_value()) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
  const md2::ImportedMesh& mesh = *r.mesh;
  EXPECT_TRUE(r.diagnostics.empty());
  EXPECT_EQ(mesh.image_name, "sample.mtl");  // the mtllib: the caller reads its map_Kd
  ASSERT_EQ(mesh.clips.size(), 1u);
  EXPECT_EQ(mesh.clips[0], (md2::Clip{"sample", 0, 2, 12.0f, true}));
  ASSERT_EQ(mesh.frames.size(), 3u);

  constexpr int kOrder[3] = {0, 2, 1};  // write_obj's counter-clockwise corners
  std::size_t k = 0;                    // imported triangle
  for (const md2::Triangle& t : m.tris) {
    if (degenerate(t)) continue;
    ASSERT_LE(3 * k + 3, mesh.indices.size());
    for (int j = 0; j < 3; ++j) {
      const uint32_t idx = mesh.indices[3 * k + j];
      ASSERT_LT(idx, mesh.texcoords.size());
      const md2::St st = m.st[t.st[kOrder[j]]];
      const glm::vec2 want_st(float(st.s) / float(m.skinwidth), float(st.t) / float(m.skinheight));
      EXPECT_NEAR(mesh.texcoords[idx].x, want_st.x, 1e-5);
      EXPECT_NEAR(mesh.texcoords[idx].y, want_st.y, 1e-5);
      for (std::size_t f = 0; f < 3; ++f) {
        ASSERT_EQ(mesh.frames[f].positions.size(), mesh.texcoords.size());
        ASSERT_EQ(mesh.frames[f].normals.size(), mesh.texcoords.size());  // every corner has vn
        const uint32_t xyz = t.xyz[kOrder[j]];
        expect_near(mesh.frames[f].positions[idx], decoded[f].positions[xyz], "position");
        expect_near(mesh.frames[f].normals[idx], decoded[f].normals[xyz], "normal");
      }
    }
    ++k;
  }
  EXPECT_GT(k, 0u);
  EXPECT_EQ(mesh.indices.size(), 3 * k);
  // One vertex per distinct (xyz, st) pair, as write_obj's v/vt/vn share the xyz index.
  std::set<std::pair<uint16_t, uint16_t>> pairs;
  for (const md2::Triangle& t : m.tris)
    if (!degenerate(t))
      for (int j = 0; j < 3; ++j) pairs.insert({t.xyz[j], t.st[j]});
  EXPECT_EQ(mesh.texcoords.size(), pairs.size());
  // The frames really differ: positions come from each file.
  EXPECT_NE(mesh.frames[0].positions, mesh.frames[1].positions);
}

TEST(ImportObj, RelativeIndicesQuadsNormalsAndComments) {
  const std::string text =
      "# a quad, written the way other exporters do\n"
      "mtllib my skin.mtl\n"
      "o quad\ng part\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0  # trailing comment\n\tv 0 1 0\n"
      "vn 0 0 2\n"
      "\n"
      "s off\nusemtl x\nvp 1 2\nfrobnicate 1 2 3\n"
      "f -4//1 -3//1 -2//1 -1//1\r\n";
  const md2::ImportResult r = import_one(text, with_scale(0.5f));
  ASSERT_TRUE(r.mesh.has_value()) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
  const md2::ImportedMesh& mesh = *r.mesh;
  EXPECT_EQ(mesh.image_name, "my skin.mtl");
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));  // fanned (0, i, i+1)
  ASSERT_EQ(mesh.texcoords.size(), 4u);
  for (const glm::vec2 t : mesh.texcoords) EXPECT_EQ(t, glm::vec2(0.0f));  // no vt: (0, 0)
  ASSERT_EQ(mesh.frames.size(), 1u);
  // OBJ (x, y, z) is glTF's Y up: Quake = (z, x, y) / scale.
  const std::vector<glm::vec3> want{{0, 0, 0}, {0, 2, 0}, {0, 2, 2}, {0, 0, 2}};
  EXPECT_EQ(mesh.frames[0].positions, want);
  ASSERT_EQ(mesh.frames[0].normals.size(), 4u);
  for (const glm::vec3 n : mesh.frames[0].normals) EXPECT_EQ(n, glm::vec3(1, 0, 0));  // normalised, no scale
  EXPECT_EQ(mesh.clips[0].name, "one");
}

TEST(ImportObj, CornersWeldOnVVtVnAndTexcoordsFlip) {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0.25 0.75\n"
      "f 1/1 2/2 3/3\nf 1/4 3/3 4/4\n";
  const md2::ImportResult r = import_one(text, with_scale(1.0f));
  ASSERT_TRUE(r.mesh.has_value());
  const md2::ImportedMesh& mesh = *r.mesh;
  // 1/1, 2/2, 3/3, then 1/4 (the same v, another vt: a new vertex), 3/3 again, 4/4.
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 2, 4}));
  const std::vector<glm::vec2> want{{0, 1}, {1, 1}, {1, 0}, {0.25f, 0.25f}, {0.25f, 0.25f}};
  EXPECT_EQ(mesh.texcoords, want);  // (u, 1 - v): top-left origin
  EXPECT_EQ(mesh.frames[0].positions[3], mesh.frames[0].positions[0]);
  EXPECT_TRUE(mesh.frames[0].normals.empty());  // no vn: build_model computes them
}

TEST(ImportObj, NormalsOnlyWhenEveryCornerHasOne) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 1 0\nf 1//1 2//1 3//1\nf 2 4 3\n";
  const md2::ImportResult r = import_one(text);
  ASSERT_TRUE(r.mesh.has_value());
  EXPECT_TRUE(r.mesh->frames[0].normals.empty());
}

TEST(ImportObj, ClipIsNamedAfterTheFirstFilesStem) {
  const std::string t(kTriangle);
  const md2::ImportResult run = import({t, t}, {"models/run_0000.obj", "models/run_0001.obj"});
  ASSERT_TRUE(run.mesh.has_value());
  ASSERT_EQ(run.mesh->clips.size(), 1u);
  EXPECT_EQ(run.mesh->clips[0], (md2::Clip{"run", 0, 1, 10.0f, true}));
  const auto clip_name = [&](const char* name) {
    const md2::ImportResult r = import({t}, {name});
    return r.mesh && r.mesh->clips.size() == 1 ? r.mesh->clips[0].name : std::string("(refused)");
  };
  EXPECT_EQ(clip_name("walk12.obj"), "walk");
  EXPECT_EQ(clip_name("C:\\obj\\jump-07.obj"), "jump");
  EXPECT_EQ(clip_name("0001.obj"), "frame");
  EXPECT_EQ(clip_name("pose.obj"), "pose");
}

TEST(ImportObj, SyntaxErrorGivesLineAndOffset) {
  const std::string text = "v 0 0 0\r\n# comment\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n";
  const md2::Diagnostic d = refusal(import_one(text));
  EXPECT_EQ(d.code, md2::Code::IMPORT_OBJ_SYNTAX);
  EXPECT_EQ(d.severity, md2::Severity::error);
  EXPECT_EQ(d.offset, 19u);  // "v 0 0 0\r\n" + "# comment\n"
  ASSERT_EQ(d.args.size(), 3u);
  EXPECT_EQ(d.args[0], "one.obj");
  EXPECT_EQ(d.args[1], "3");
  EXPECT_NE(d.args[2].find("zero"), std::string::npos) << d.args[2];
}

TEST(ImportObj, BadValuesAreSyntaxErrors) {
  for (const char* line : {"v 1 nan 0\n", "v inf 0 0\n", "v 1e31 0 0\n", "v 1e400 0 0\n", "vn 0 0\n", "vt\n",
                           "v 0x10 0 0\n", "v 1.0.0 0 0\n"}) {
    const md2::Diagnostic d = refusal(import_one(std::string(kTriangle) + line));
    EXPECT_EQ(d.code, md2::Code::IMPORT_OBJ_SYNTAX) << line;
    EXPECT_EQ(d.offset, kTriangle.size()) << line;
    EXPECT_EQ(d.args.at(1), "5") << line;
  }
  // Accepted: exponents, a leading '+', the w of v and vt, vertex colours.
  EXPECT_TRUE(import_one("v +1e2 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0\nvt 0.5 0.5 0\nf 1/1 2/1 3/1\n").mesh);
}

TEST(ImportObj, BadFacesAreSyntaxErrors) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";  // 5 lines, 40 bytes
  for (const char* face : {"f 1 2 4\n", "f 0 1 2\n", "f 1 2 -4\n", "f 1/2 2/1 3/1\n", "f 1//2 2//1 3//1\n", "f 1 2\n",
                           "f\n", "f 1/1/1/1 2 3\n", "f a 2 3\n", "f /1 2 3\n"}) {
    const md2::Diagnostic d = refusal(import_one(head + face));
    EXPECT_EQ(d.code, md2::Code::IMPORT_OBJ_SYNTAX) << face;
    EXPECT_EQ(d.offset, head.size()) << face;
    EXPECT_EQ(d.args.at(1), "6") << face;
  }
  // A face may only name vertices defined above it.
  const md2::Diagnostic d = refusal(import_one("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n"));
  EXPECT_EQ(d.code, md2::Code::IMPORT_OBJ_SYNTAX);
  EXPECT_EQ(d.args.at(1), "3");
}

TEST(ImportObj, FramesMustKeepFacesAndTexcoords) {
  const std::string a = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 1\nf 1/1 2/1 3/2\nf 2/1 4/2 3/2\n";
  const std::string moved = "v 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\nvt 0 0\nvt 1 1\nf 1/1 2/1 3/2\nf 2/1 4/2 3/2\n";
  const md2::ImportResult ok = import({a, moved}, {"a.obj", "b.obj"}, with_scale(1.0f));
  ASSERT_TRUE(ok.mesh.has_value());
  EXPECT_EQ(ok.mesh->frames[1].positions[0], glm::vec3(1, 0, 0));  // only positions move

  const auto mismatch = [&](const std::string& b, uint64_t offset, const char* what) {
    const md2::Diagnostic d = refusal(import({a, b}, {"a.obj", "b.obj"}));
    EXPECT_EQ(d.code, md2::Code::IMPORT_OBJ_MISMATCH) << b;
    EXPECT_EQ(d.severity, md2::Severity::error);
    EXPECT_EQ(d.offset, offset) << b;
    EXPECT_EQ(d.args, (std::vector<std::string>{"b.obj", what})) << b;
  };
  const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 1\n";  // 46 bytes
  mismatch(verts + "f 1/1 2/1 3/2\n", 0, "its faces");                               // one face fewer
  mismatch(verts + "f 1/1 2/1 3/2\nf 2/1 4/2 3/2\nf 1 2 3\n", 74, "its faces");      // one more
  mismatch(verts + "f 1/1 2/1 3/2\nf 2/1 4/1 3/2\n", 60, "its faces");               // another vt index
  mismatch(verts + "f 1/1 2/1 3/2\nf 2/1 3/2 4/2\n", 60, "its faces");               // other corners
  mismatch("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0.5\nf 1/1 2/1 3/2\nf 2/1 4/2 3/2\n", 48,
           "its texcoords");  // vt 2, first used by the first face
  mismatch(verts + "v 2 2 2\nf 1/1 2/1 3/2\nf 2/1 4/2 3/2\n", 0, "its count of v lines");
  mismatch(verts, 0, "its faces");
}

TEST(ImportObj, NothingToImport) {
  const md2::Diagnostic none = refusal(import({}, {}));
  EXPECT_EQ(none.code, md2::Code::IMPORT_NO_GEOMETRY);
  EXPECT_EQ(none.severity, md2::Severity::error);
  const md2::Diagnostic faceless = refusal(import_one("# only points\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"));
  EXPECT_EQ(faceless.code, md2::Code::IMPORT_NO_GEOMETRY);
  EXPECT_NE(faceless.args.at(0).find("one.obj"), std::string::npos);
  EXPECT_EQ(refusal(import_one("")).code, md2::Code::IMPORT_NO_GEOMETRY);
}

TEST(ImportObj, BoundsAreRefused) {
  const std::string t(kTriangle);
  md2::ImportOptions o;
  o.max_frames = 2;
  const md2::Diagnostic frames = refusal(import({t, t, t}, {"a", "b", "c"}, o));
  EXPECT_EQ(frames.code, md2::Code::IMPORT_OVER_LIMIT);
  EXPECT_EQ(frames.args, (std::vector<std::string>{"frames", "3", "2"}));
  o.max_vertices = 2;
  const md2::Diagnostic verts = refusal(import_one(t, o));
  EXPECT_EQ(verts.code, md2::Code::IMPORT_OVER_LIMIT);
  EXPECT_EQ(verts.args, (std::vector<std::string>{"vertices", "3", "2"}));
  o.max_vertices = 3;
  EXPECT_TRUE(import_one(t, o).mesh.has_value());
}

TEST(ImportObj, TrianglesOverTheMd2LimitAreRefused) {
  // One face of 2^20 + 2 corners fans into 2^20 triangles (accepted); one more corner is over.
  std::string text = "v 0 0 0\nf";
  for (uint32_t i = 0; i < (1u << 20) + 3; ++i) text += " 1";
  const md2::Diagnostic d = refusal(import_one(text + "\n"));
  EXPECT_EQ(d.code, md2::Code::IMPORT_OVER_LIMIT);
  EXPECT_EQ(d.args.at(1), std::to_string((1u << 20) + 1));
  EXPECT_EQ(d.args.at(2), std::to_string(1u << 20));
}

// Blender's own OBJ animation export numbers each frame's normals anew: the faces agree on the
// position and texcoord indices and differ in the normal ones. Each frame takes its own normals.
TEST(ImportObj, FramesMayNumberTheirNormalsAnew) {
  const std::string a =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 1\nvn 0 0 1\nvn 0 1 0\n"
      "f 1/1/1 2/1/1 3/2/1\nf 2/1/2 4/2/2 3/2/2\n";
  const std::string b =  // the same faces, the normals listed the other way round
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 1\nvn 0 1 0\nvn 0 0 1\n"
      "f 1/1/2 2/1/2 3/2/2\nf 2/1/1 4/2/1 3/2/1\n";
  const md2::ImportResult r = import({a, b}, {"rs_000001.obj", "rs_000002.obj"}, with_scale(1.0f));
  ASSERT_TRUE(r.mesh.has_value()) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
  ASSERT_EQ(r.mesh->frames.size(), 2u);
  // Every vertex has the same normal in both frames: the files say the same thing.
  for (std::size_t v = 0; v < r.mesh->frames[0].normals.size(); ++v)
    EXPECT_EQ(r.mesh->frames[0].normals[v], r.mesh->frames[1].normals[v]) << v;
  // A frame that drops its normals is still another set of faces.
  const std::string no_normals = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 1\nf 1/1 2/1 3/2\nf 2/1 4/2 3/2\n";
  EXPECT_FALSE(import({a, no_normals}, {"a.obj", "b.obj"}, with_scale(1.0f)).mesh.has_value());
}
