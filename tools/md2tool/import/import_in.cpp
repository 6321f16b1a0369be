// Reading the reverse direction's inputs. Every file a glTF or OBJ names is opened only when
// its path, with links resolved, lies inside the input's own folder: the library has already
// refused absolute paths, '..' and URI schemes, and this refuses a link out of the folder.
#include "import_in.hpp"

#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "base/io.hpp"
#include "inputs/gamefs.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kMaxSourceFile = uint64_t{512} << 20;  // a .glb, .bin, image or OBJ frame
constexpr std::size_t kMaxSequence = 100000;
constexpr uint64_t kMaxResources = uint64_t{1} << 30;  // all the files one glTF names, together

bool ends_with(std::string s, const char* tail) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s.size() >= std::strlen(tail) && s.compare(s.size() - std::strlen(tail), std::string::npos, tail) == 0;
}

// `rel` below `dir`, or an error when it leaves it (through a link) or cannot be read.
ReadResult read_inside(const fs::path& dir, std::string_view rel, bool& outside) {
  const fs::path root = dir.empty() ? fs::path(".") : dir, p = root / fs::path(std::string(rel));
  std::error_code ec;
  outside = fs::is_regular_file(p, ec) && !inside(root, p);
  if (outside) return {{}, "it lies outside the input's folder (" + root.string() + ") once links are resolved"};
  return read_file(p, kMaxSourceFile);
}

struct Resources {
  fs::path dir;
  std::vector<fs::path>* files;
  std::string refused_uri, refused_why;  // a link out of the folder
  uint64_t bytes = 0;                    // read so far: the same large file named 100 times is refused
};

bool read_resource(void* user, std::string_view uri, std::vector<std::byte>& bytes, std::string& error) {
  auto* f = static_cast<Resources*>(user);
  bool outside = false;
  ReadResult r = read_inside(f->dir, uri, outside);
  if (outside) f->refused_uri = uri, f->refused_why = r.error;
  if (!r.error.empty()) return error = r.error, false;
  if ((f->bytes += r.bytes.size()) > kMaxResources)
    return error = "the files this glTF names exceed 1 GiB together", false;
  f->files->push_back(f->dir / std::string(uri));
  bytes.assign(r.bytes.begin(), r.bytes.end());
  return true;
}

// x_0000.obj -> x_0001.obj (the same width), x_000009.obj -> x_000010.obj (Blender 3.5 on),
// x9.obj -> x10.obj (Blender 3.4 writes its frames unpadded, with no separator), or "" when the
// name carries no frame number (or is nothing but one).
std::string next_in_sequence(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  std::size_t i = dot;
  while (i > 0 && std::isdigit(static_cast<unsigned char>(name[i - 1]))) --i;
  if (dot == std::string::npos || i == dot || i == 0) return {};
  const std::string digits = name.substr(i, dot - i);
  if (digits.size() > 9) return {};
  std::string next = std::to_string(std::stoull(digits) + 1);
  if (next.size() < digits.size()) next.insert(0, digits.size() - next.size(), '0');
  return name.substr(0, i) + next + name.substr(dot);
}

// The first map_Kd of an .mtl, or "".
std::string map_kd(std::span<const std::byte> mtl) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(mtl.data()), mtl.size()));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key, rest;
    ls >> key;
    if (key != "map_Kd") continue;
    std::getline(ls >> std::ws, rest);
    while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ')) rest.pop_back();
    return rest;
  }
  return {};
}

ImportSource read_obj(const fs::path& file, const md2::ImportOptions& o) {
  ImportSource src;
  std::vector<std::string> texts, names;
  for (std::string name = file.filename().string(); !name.empty() && texts.size() < kMaxSequence;
       name = next_in_sequence(name)) {
    const fs::path p = file.parent_path() / name;
    std::error_code ec;
    if (!texts.empty() && !fs::is_regular_file(p, ec)) break;
    bool outside = false;  // the named file is the user's; the frames after it must lie beside it
    ReadResult r = texts.empty() ? read_file(p, kMaxSourceFile) : read_inside(file.parent_path(), name, outside);
    if (!r.error.empty()) return src.read_error = p.string() + ": " + r.error, src;
    src.bytes_in += r.bytes.size();
    src.files.push_back(p);
    texts.emplace_back(reinterpret_cast<const char*>(r.bytes.data()), r.bytes.size());
    names.push_back(name);
  }
  const std::vector<std::string_view> tv(texts.begin(), texts.end()), nv(names.begin(), names.end());
  src.result = md2::import_obj_sequence(tv, nv, o);
  if (!src.result.mesh || src.result.mesh->image_name.empty()) return src;
  md2::ImportedMesh& m = *src.result.mesh;
  const std::string mtl = m.image_name;  // the mtllib: its map_Kd is the skin
  m.image_name.clear();
  if (!md2::unsafe_path_reason(mtl).empty()) return src;
  bool outside = false;
  const ReadResult r = read_inside(file.parent_path(), mtl, outside);
  const std::string tex = r.error.empty() ? map_kd(r.bytes) : "";
  if (tex.empty() || !md2::unsafe_path_reason(tex).empty()) return src;
  const std::string rel = (fs::path(mtl).parent_path() / tex).generic_string();  // map_Kd is relative to the .mtl
  ReadResult img = read_inside(file.parent_path(), rel, outside);
  if (!img.error.empty()) return src;
  m.image.assign(img.bytes.begin(), img.bytes.end());
  m.image_name = rel;
  return src;
}

}  // namespace

bool is_import_input(const fs::path& file) {
  const std::string name = file.filename().string();
  if (ends_with(name, ".glb") || ends_with(name, ".gltf") || ends_with(name, ".obj")) return true;
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  return in.read(magic, 4) && std::memcmp(magic, "glTF", 4) == 0;
}

ImportSource read_import(const fs::path& file, const md2::ImportOptions& o) {
  if (ends_with(file.filename().string(), ".obj")) return read_obj(file, o);
  ImportSource src;
  ReadResult r = read_file(file, kMaxSourceFile);
  if (!r.error.empty()) return src.read_error = r.error, src;
  src.bytes_in = r.bytes.size();
  src.files.push_back(file);
  Resources folder{file.parent_path(), &src.files, {}, {}};
  src.result = md2::import_gltf(r.bytes, &read_resource, &folder, o);
  if (!src.result.mesh && !folder.refused_uri.empty())  // the library saw a read fail; this is why
    src.result.diagnostics = {
        {md2::Code::IMPORT_URI_REFUSED, md2::Severity::error, 0, {"file", folder.refused_uri, folder.refused_why}}};
  return src;
}

}  // namespace md2tool
