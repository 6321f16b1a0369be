// Clips: frames grouped into animations. Frame names in real files are unreliable (pain1..pain12
// covering three animations, death101..death308 covering three), so 198-frame player models
// use the Quake 2 player table, which is what the game code itself plays (p_client.c, m_player.h).
#include <charconv>
#include <map>
#include <sstream>
#include <string>

#include "md2/core.hpp"

namespace md2 {

std::string_view frame_stem(std::string_view name) {
  std::size_t end = name.size();
  while (end > 0 && name[end - 1] >= '0' && name[end - 1] <= '9') --end;
  return name.substr(0, end);
}

bool clip_loops_by_default(std::string_view name) {
  return !(name.starts_with("death") || name.starts_with("crdeath"));
}

std::vector<Clip> clips_by_stem(const Model& model) {
  std::vector<Clip> out;
  std::map<std::string, int> uses;
  std::string current;
  for (uint32_t i = 0; i < model.frames.size(); ++i) {
    std::string stem(frame_stem(model.frames[i].name));
    if (stem.empty()) stem = "frame";  // nameless or all-digit names
    if (i > 0 && stem == current) {
      out.back().last = i;
      continue;
    }
    current = stem;
    const int n = ++uses[stem];
    Clip c;
    c.name = n == 1 ? stem : stem + "_" + std::to_string(n);
    c.first = c.last = i;
    c.loop = clip_loops_by_default(stem);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Clip> q2player_clips() {
  struct Row {
    const char* name;
    uint32_t first, last;
  };
  static constexpr Row kRows[] = {
      {"stand", 0, 39},     {"run", 40, 45},       {"attack", 46, 53},   {"pain1", 54, 57},    {"pain2", 58, 61},
      {"pain3", 62, 65},    {"jump", 66, 71},      {"flip", 72, 83},     {"salute", 84, 94},   {"taunt", 95, 111},
      {"wave", 112, 122},   {"point", 123, 134},   {"crstnd", 135, 153}, {"crwalk", 154, 159}, {"crattak", 160, 168},
      {"crpain", 169, 172}, {"crdeath", 173, 177}, {"death1", 178, 183}, {"death2", 184, 189}, {"death3", 190, 197},
  };
  std::vector<Clip> out;
  for (const Row& r : kRows) {
    Clip c;
    c.name = r.name;
    c.first = r.first;
    c.last = r.last;
    c.loop = clip_loops_by_default(r.name);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Clip> make_clips(const Model& model, ClipMode mode) {
  const auto frames = static_cast<uint32_t>(model.frames.size());
  switch (mode) {
    case ClipMode::automatic:
      if (frames == kQ2PlayerFrames) return q2player_clips();
      return clips_by_stem(model);
    case ClipMode::stem:
      return clips_by_stem(model);
    case ClipMode::q2player: {
      // Applied to a model with other frame counts, clips past its last frame are left out.
      std::vector<Clip> out;
      for (Clip& c : q2player_clips())
        if (c.last < frames) out.push_back(std::move(c));
      return out;
    }
    case ClipMode::none:
      break;
  }
  if (frames == 0) return {};
  Clip all;
  all.name = "all";
  all.first = 0;
  all.last = frames - 1;
  return {all};
}

// A clips file line's words after `name first last`: an fps (fourth word only), loop, once.
static bool clip_options(const std::vector<std::string>& words, Clip& c) {
  bool ok = true;
  for (std::size_t i = 3; i < words.size(); ++i) {
    if (words[i] == "loop")
      c.loop = true;
    else if (words[i] == "once")
      c.loop = false;
    else {
      float fps = 0;
      const auto [p, ec] = std::from_chars(words[i].data(), words[i].data() + words[i].size(), fps);
      if (ec != std::errc() || p != words[i].data() + words[i].size() || !(fps > 0.0f && fps <= 1000.0f) || i != 3)
        ok = false;
      else
        c.fps = fps;
    }
  }
  return ok;
}

ClipsFileResult parse_clips_file(std::string_view text, uint32_t num_frames) {
  ClipsFileResult out;
  std::size_t line_start = 0;
  int line_no = 0;
  const auto parse_uint = [](const std::string& s, uint32_t& v) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
  };
  while (line_start < text.size()) {
    std::size_t end = text.find('\n', line_start);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(line_start, end - line_start));
    const uint64_t at = line_start;
    line_start = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream in(line);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    if (words.empty()) continue;
    const auto syntax = [&] {
      std::string shown = line.substr(0, 60);
      while (!shown.empty() && (shown.back() == '\r' || shown.back() == ' ')) shown.pop_back();
      out.diagnostics.push_back({Code::CLIPS_SYNTAX, Severity::error, at, {std::to_string(line_no), shown}});
    };
    Clip c;
    c.name = words[0];
    if (words.size() < 3 || words.size() > 5 || !parse_uint(words[1], c.first) || !parse_uint(words[2], c.last)) {
      syntax();
      continue;
    }
    c.loop = clip_loops_by_default(c.name);
    if (!clip_options(words, c)) {
      syntax();
      continue;
    }
    if (c.first > c.last || c.last >= num_frames) {
      out.diagnostics.push_back({Code::CLIPS_RANGE,
                                 Severity::error,
                                 at,
                                 {std::to_string(line_no), c.name, std::to_string(c.first), std::to_string(c.last),
                                  std::to_string(num_frames == 0 ? 0 : num_frames - 1)}});
      continue;
    }
    out.clips.push_back(std::move(c));
  }
  return out;
}

}  // namespace md2
