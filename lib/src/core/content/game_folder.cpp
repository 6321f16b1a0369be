// How a Quake 2 game folder and its PAK archives resolve a name.
#include <algorithm>

#include "md2/content.hpp"
#include "md2/core.hpp"

namespace md2 {

namespace {

// A path's folders, lower-cased, without empty and "." components.
std::vector<std::string> components(std::span<const std::string> parts) {
  std::vector<std::string> out;
  for (const std::string& c : parts)
    if (!c.empty() && c != "/" && c != ".") out.push_back(ascii_lower(c));
  return out;
}

std::vector<std::string> split(std::string_view path) {
  std::vector<std::string> out;
  for (std::size_t at = 0; at <= path.size();) {
    const std::size_t slash = std::min(path.find('/', at), path.size());
    out.emplace_back(path.substr(at, slash - at));
    at = slash + 1;
  }
  return out;
}

}  // namespace

bool is_pak_name(std::string_view filename) {
  const std::string n = ascii_lower(filename);
  return n.starts_with("pak") && n.ends_with(".pak");
}

std::vector<uint32_t> pak_search_order(std::span<const std::string> filenames) {
  std::vector<uint32_t> out;
  for (uint32_t i = 0; i < filenames.size(); ++i)
    if (is_pak_name(filenames[i])) out.push_back(i);
  std::sort(out.begin(), out.end(), [&](uint32_t a, uint32_t b) { return filenames[b] < filenames[a]; });
  return out;
}

std::optional<PakHit> find_in_paks(std::span<const PakIndex* const> archives, std::string_view game_path) {
  if (!unsafe_path_reason(game_path).empty()) return std::nullopt;
  for (uint32_t a = 0; a < archives.size(); ++a)
    if (const PakEntry* e = archives[a]->find(game_path))
      return PakHit{a, static_cast<uint32_t>(e - archives[a]->entries.data())};
  return std::nullopt;
}

std::size_t skin_name_levels(std::span<const std::string> model_folder, std::string_view skin_name) {
  const std::string p = game_path(skin_name);
  if (!unsafe_path_reason(p).empty()) return 0;
  const std::size_t slash = p.rfind('/');
  if (slash == std::string::npos) return 0;
  const std::vector<std::string> want = components(split(std::string_view(p).substr(0, slash)));
  const std::vector<std::string> have = components(model_folder);
  if (want.empty() || want.size() > have.size()) return 0;
  if (!std::equal(want.begin(), want.end(), have.end() - static_cast<std::ptrdiff_t>(want.size()))) return 0;
  return want.size();
}

}  // namespace md2
