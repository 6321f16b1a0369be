// Where the source ports look for a model's skins, and which images are skins at all.
#include <algorithm>
#include <cmath>

#include "md2/content.hpp"
#include "md2/core.hpp"

namespace md2 {

namespace {

// An image named for the model with something added (faerie2 for faerie). A '_' after the
// stem marks another part (ogros_g_bfg is a weapon's pickup skin, gekk_i an icon), not a skin.
bool stem_prefixed(std::string_view image_stem, std::string_view stem) {
  const std::string s = ascii_lower(image_stem), m = ascii_lower(stem);
  return s.size() > m.size() && s.starts_with(m) && s[m.size()] != '_';
}

}  // namespace

std::vector<SkinCandidate> skin_candidates(std::string_view skin_name) {
  const std::string p = game_path(skin_name);
  if (!unsafe_path_reason(p).empty()) return {};
  return {{SkinPlace::game_folder, p},
          {SkinPlace::model_folder, p},
          {SkinPlace::beside_filename, std::string(path_filename(p))},
          {SkinPlace::beside_stem, std::string(path_stem(p))}};
}

std::optional<uint32_t> image_by_stem(std::span<const std::string> filenames, std::string_view stem) {
  std::optional<uint32_t> best;
  const std::string want = ascii_lower(stem);
  for (uint32_t i = 0; i < filenames.size(); ++i)
    if (is_image_name(filenames[i]) && ascii_lower(path_stem(filenames[i])) == want &&
        (!best || image_rank(filenames[i]) < image_rank(filenames[*best])))
      best = i;
  return best;
}

std::optional<uint32_t> guess_skin(std::span<const std::string> filenames, std::string_view model_stem) {
  if (const auto f = image_by_stem(filenames, model_stem)) return f;
  std::optional<uint32_t> only;
  int count = 0;
  for (uint32_t i = 0; i < filenames.size(); ++i)
    if (is_image_name(filenames[i]) && stem_prefixed(path_stem(filenames[i]), model_stem)) only = i, ++count;
  if (count == 1) return only;
  return image_by_stem(filenames, "skin");
}

std::string unique_variant_name(std::string_view stem, std::span<const std::string> taken) {
  std::string name(stem);
  for (int n = 2; std::find(taken.begin(), taken.end(), name) != taken.end(); ++n)
    name = std::string(stem) + "_" + std::to_string(n);
  return name;
}

bool skin_shaped(uint32_t width, uint32_t height, std::array<int32_t, 2> skin_size) {
  const auto [sw, sh] = skin_size;
  if (sw <= 0 || sh <= 0) return true;
  const double want = static_cast<double>(sw) / sh, have = static_cast<double>(width) / height;
  return std::fabs(have / want - 1.0) <= 0.02;
}

uint32_t stem_skin_choice(std::span<const std::string> filenames, std::span<const std::array<uint32_t, 2>> sizes,
                          std::array<int32_t, 2> skin_size) {
  std::vector<uint32_t> order(std::min(filenames.size(), sizes.size()));
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return skin_format_rank(filenames[a]) < skin_format_rank(filenames[b]);
  });
  for (const uint32_t i : order)
    if (skin_shaped(sizes[i][0], sizes[i][1], skin_size)) return i;
  return order.empty() ? 0 : order.front();
}

std::vector<bool> pictures_to_drop(const std::vector<bool>& shaped) {
  const bool any = std::find(shaped.begin(), shaped.end(), true) != shaped.end();
  std::vector<bool> drop(shaped.size());
  for (std::size_t i = 0; i < shaped.size(); ++i) drop[i] = any && !shaped[i];
  return drop;
}

}  // namespace md2
