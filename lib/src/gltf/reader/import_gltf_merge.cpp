// --merge-animations: glTF animations that are one move played together as one clip. Blender
// writes one animation per action (the armature's "walk" and the face's shape keys'
// "walk.001", or "Armature|walk" and "Face|walk" by object), and an MD2 clip is one frame
// range, so the parts of a move must be sampled at the same times to show it.
#include <algorithm>
#include <cctype>

#include "import_gltf_internal.hpp"

namespace md2::gltfin {
namespace {

// The first group's key, or the common stem of every name when all share it.
std::string group_name(const std::vector<Animation>& members, AnimationMerge mode) {
  const std::string stem = animation_stem(members.front().name);
  if (mode == AnimationMerge::stem) return stem;
  for (const Animation& a : members)
    if (animation_stem(a.name) != stem) return members.front().name;
  return stem;
}

Animation join(std::vector<Animation>& members, AnimationMerge mode) {
  Animation out;
  out.name = group_name(members, mode);
  out.start = members.front().start, out.duration = members.front().duration;
  for (Animation& a : members) {
    out.start = std::min(out.start, a.start);
    out.duration = std::max(out.duration, a.duration);
    for (Channel& c : a.channels) out.channels.push_back(std::move(c));
  }
  return out;
}

std::string names_of(const std::vector<Animation>& members) {
  std::string s;
  for (const Animation& a : members) s += (s.empty() ? "" : ", ") + a.name;
  return s;
}

}  // namespace

std::string animation_stem(const std::string& name) {
  const std::size_t bar = name.rfind('|');
  std::string s = bar == std::string::npos ? name : name.substr(bar + 1);
  const std::size_t dot = s.rfind('.');
  if (dot != std::string::npos && dot + 1 < s.size() &&
      std::all_of(s.begin() + static_cast<std::ptrdiff_t>(dot) + 1, s.end(),
                  [](unsigned char c) { return std::isdigit(c) != 0; }))
    s.resize(dot);
  return s.empty() ? name : s;
}

std::vector<Animation> group_animations(std::vector<Animation> anims, AnimationMerge mode,
                                        std::vector<Diagnostic>& merged) {
  if (mode == AnimationMerge::none || anims.size() < 2) return anims;
  std::vector<std::vector<Animation>> groups;  // in order of each group's first member
  std::vector<std::string> keys;
  for (Animation& a : anims) {
    const std::string key = mode == AnimationMerge::all ? std::string() : animation_stem(a.name);
    const auto at = static_cast<std::size_t>(std::find(keys.begin(), keys.end(), key) - keys.begin());
    if (at == keys.size()) keys.push_back(key), groups.emplace_back();
    groups[at].push_back(std::move(a));
  }
  std::vector<Animation> out;
  for (std::vector<Animation>& g : groups) {
    if (g.size() > 1)
      merged.push_back(
          diagnostic(Code::IMPORT_ANIMATIONS_MERGED, 0, {std::to_string(g.size()), group_name(g, mode), names_of(g)}));
    out.push_back(g.size() > 1 ? join(g, mode) : std::move(g.front()));
  }
  return out;
}

}  // namespace md2::gltfin
