#include "skins.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

namespace md2tool {
namespace fs = std::filesystem;

namespace {

const char* const kExtensions[] = {"pcx", "png", "tga", "jpg", "jpeg", "bmp"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// True when `p` exists as a regular file whose real location is inside `root`.
bool inside(const fs::path& root, const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return false;
  const fs::path real_root = fs::weakly_canonical(root, ec);
  if (ec) return false;
  const fs::path real = fs::weakly_canonical(p, ec);
  if (ec) return false;
  const auto [r, q] = std::mismatch(real_root.begin(), real_root.end(), real.begin(), real.end());
  return r == real_root.end();
}

bool unsafe_name(const std::string& name) { return !md2::unsafe_path_reason(name).empty(); }

// A file in `dir` whose stem equals `stem` and whose extension is an image's, ignoring case.
fs::path find_by_stem(const fs::path& dir, const std::string& stem) {
  std::error_code ec;
  std::vector<fs::path> hits;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path& p = entry.path();
    if (lower(p.stem().string()) != lower(stem)) continue;
    const std::string ext = lower(p.extension().string());
    for (const char* e : kExtensions)
      if (ext == std::string(".") + e) hits.push_back(p);
  }
  if (hits.empty()) return {};
  // Prefer the order of kExtensions (pcx first, Quake's own), then the name, for determinism.
  std::sort(hits.begin(), hits.end(), [](const fs::path& a, const fs::path& b) {
    const auto rank = [](const fs::path& p) {
      const std::string ext = lower(p.extension().string());
      for (std::size_t i = 0; i < std::size(kExtensions); ++i)
        if (ext == std::string(".") + kExtensions[i]) return i;
      return std::size(kExtensions);
    };
    return rank(a) != rank(b) ? rank(a) < rank(b) : a < b;
  });
  return hits.front();
}

md2::Diagnostic skin_diag(md2::Code c, uint64_t at, std::vector<std::string> args) {
  return {c, md2::code_info(c).severity, at, std::move(args)};
}

}  // namespace

SkinLookup find_skins_in_pak(const md2::Model& m, const md2::Header& h, const md2::PakIndex& pak,
                             const std::string& model_entry, const fs::path& archive) {
  SkinLookup out;
  const std::string dir = fs::path(model_entry).parent_path().generic_string();
  const auto beside = [&](const std::string& file) { return dir.empty() ? file : dir + "/" + file; };
  // An image entry beside the model with this stem, in the order of kExtensions.
  const auto by_stem = [&](const std::string& stem) -> const md2::PakEntry* {
    for (const char* e : kExtensions)
      if (const md2::PakEntry* hit = pak.find(beside(stem + "." + e))) return hit;
    return nullptr;
  };
  for (std::size_t i = 0; i < m.skins.size(); ++i) {
    const std::string& name = m.skins[i];
    if (name.empty()) continue;
    const uint64_t at = static_cast<uint64_t>(h.ofs_skins) + md2::kSkinNameSize * i;
    if (unsafe_name(name)) {
      out.diagnostics.push_back(skin_diag(md2::Code::SKIN_PATH_REFUSED, at, {std::to_string(i), name}));
      continue;
    }
    const md2::PakEntry* e = pak.find(name);
    if (!e) e = pak.find(beside(fs::path(name).filename().string()));
    if (!e) e = by_stem(fs::path(name).stem().string());
    if (!e) {
      out.diagnostics.push_back(skin_diag(md2::Code::SKIN_NOT_FOUND, at, {std::to_string(i), name}));
      continue;
    }
    out.skins.push_back({archive, fs::path(name).stem().string(), e});
  }
  if (out.skins.empty()) {
    for (const std::string& stem : {fs::path(model_entry).stem().string(), std::string("skin")}) {
      if (const md2::PakEntry* e = by_stem(stem)) {
        out.diagnostics.push_back(skin_diag(md2::Code::SKIN_GUESSED, md2::field::num_skins, {e->name}));
        out.skins.push_back({archive, fs::path(e->name).stem().string(), e});
        break;
      }
    }
  }
  return out;
}

SkinLookup find_skins(const md2::Model& m, const md2::Header& h, const SkinSearch& s) {
  SkinLookup out;
  const fs::path model_dir = s.model_path.has_parent_path() ? s.model_path.parent_path() : fs::path(".");
  for (std::size_t i = 0; i < m.skins.size(); ++i) {
    const std::string& name = m.skins[i];
    if (name.empty()) continue;  // ignored at decode, with its own warning
    const uint64_t at = static_cast<uint64_t>(h.ofs_skins) + md2::kSkinNameSize * i;
    const auto diag = [&](md2::Code c) {
      out.diagnostics.push_back({c, md2::code_info(c).severity, at, {std::to_string(i), name}});
    };
    if (unsafe_name(name)) {
      diag(md2::Code::SKIN_PATH_REFUSED);
      continue;
    }
    fs::path found;
    bool refused = false;
    std::vector<std::pair<fs::path, fs::path>> tries;  // (root, candidate)
    if (!s.game_dir.empty()) tries.push_back({s.game_dir, s.game_dir / name});
    tries.push_back({model_dir, model_dir / name});
    for (const auto& [root, candidate] : tries) {
      std::error_code ec;
      if (!fs::exists(candidate, ec)) continue;
      if (inside(root, candidate)) {
        found = candidate;
        break;
      }
      refused = true;  // exists, but a link leads outside the root
    }
    if (found.empty()) found = find_by_stem(model_dir, fs::path(name).stem().string());
    if (!found.empty() && !inside(model_dir, found) && !(!s.game_dir.empty() && inside(s.game_dir, found))) {
      found.clear();
      refused = true;
    }
    if (found.empty()) {
      diag(refused ? md2::Code::SKIN_PATH_REFUSED : md2::Code::SKIN_NOT_FOUND);
      continue;
    }
    out.skins.push_back({found, fs::path(name).stem().string()});
  }
  if (out.skins.empty()) {
    for (const std::string& stem : {s.model_path.stem().string(), std::string("skin")}) {
      const fs::path guess = find_by_stem(model_dir, stem);
      if (!guess.empty() && inside(model_dir, guess)) {
        out.diagnostics.push_back({md2::Code::SKIN_GUESSED, md2::code_info(md2::Code::SKIN_GUESSED).severity,
                                   md2::field::num_skins, {guess.filename().string()}});
        out.skins.push_back({guess, guess.stem().string()});
        break;
      }
    }
  }
  return out;
}

}  // namespace md2tool
