#include "clips.hpp"

#include <ostream>
#include <utility>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "base/report.hpp"

namespace md2tool {

namespace {

constexpr uint64_t kMaxClipsFile = uint64_t{1} << 20;

}  // namespace

const char* clip_mode_name(md2::ClipMode m) {
  switch (m) {
    case md2::ClipMode::automatic:
      return "auto";
    case md2::ClipMode::stem:
      return "stem";
    case md2::ClipMode::q2player:
      return "q2player";
    case md2::ClipMode::none:
      return "none";
  }
  return "auto";
}

std::vector<std::string> clip_mode_names() { return {"auto", "stem", "q2player", "none"}; }

md2::ClipMode parse_clip_mode(const std::string& name) {
  for (md2::ClipMode m : {md2::ClipMode::automatic, md2::ClipMode::stem, md2::ClipMode::q2player, md2::ClipMode::none})
    if (name == clip_mode_name(m)) return m;
  return md2::ClipMode::automatic;
}

bool is_clip_mode(const std::string& s) {
  for (const std::string& m : clip_mode_names())
    if (s == m) return true;
  return false;
}

bool resolve_clips(const std::string& clips, float fps, const md2::Model& m, const Context& ctx,
                   std::vector<md2::Clip>& out) {
  if (is_clip_mode(clips)) {
    out = md2::make_clips(m, parse_clip_mode(clips));
    for (md2::Clip& c : out) c.fps = fps;
    return true;
  }
  ReadResult in = read_file(clips, kMaxClipsFile);
  if (!in.error.empty()) {
    report_code(ctx.err, clips, CliCode::IO_READ) << in.error << '\n';
    return false;
  }
  const std::string text(reinterpret_cast<const char*>(in.bytes.data()), in.bytes.size());
  md2::ClipsFileResult parsed = md2::parse_clips_file(text, static_cast<uint32_t>(m.frames.size()));
  report_diagnostics(ctx, clips, parsed.diagnostics);
  if (has_error(parsed.diagnostics)) return false;
  out = std::move(parsed.clips);
  return true;
}

}  // namespace md2tool
