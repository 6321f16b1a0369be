// Quake 2's names: ASCII case-insensitive, '\' read as '/', and the image formats a skin comes in.
#include <algorithm>

#include "md2/content.hpp"

namespace md2 {

namespace {

// The extension as std::filesystem takes it: from the last '.', but not a name's leading one
// (".pcx" has none), and none for "." and "..".
std::string_view extension(std::string_view filename) {
  if (filename == "." || filename == "..") return {};
  const std::size_t dot = filename.rfind('.');
  if (dot == std::string_view::npos || dot == 0) return {};
  return filename.substr(dot);
}

}  // namespace

std::string ascii_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::string game_path(std::string_view skin_name) {
  std::string p(skin_name);
  std::replace(p.begin(), p.end(), '\\', '/');
  return p;
}

std::string_view path_filename(std::string_view path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string_view::npos ? path : path.substr(slash + 1);
}

std::string_view path_stem(std::string_view path) {
  const std::string_view name = path_filename(path);
  return name.substr(0, name.size() - extension(name).size());
}

std::size_t image_rank(std::string_view filename) {
  const std::string ext = ascii_lower(extension(path_filename(filename)));
  for (std::size_t i = 0; i < kSkinImageExtensions.size(); ++i)
    if (ext == kSkinImageExtensions[i]) return i;
  return kSkinImageExtensions.size();
}

bool is_image_name(std::string_view filename) { return image_rank(filename) < kSkinImageExtensions.size(); }

std::size_t skin_format_rank(std::string_view filename) {
  static constexpr std::string_view kPorts[] = {".png", ".jpg", ".jpeg", ".tga", ".pcx"};
  const std::string ext = ascii_lower(extension(path_filename(filename)));
  for (std::size_t i = 0; i < std::size(kPorts); ++i)
    if (ext == kPorts[i]) return i;
  return std::size(kPorts) + image_rank(filename);
}

}  // namespace md2
