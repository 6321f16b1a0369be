// md2tool info: header, counts, skins, clips, bounds, diagnostics and engine verdicts.
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "base/verdicts.hpp"
#include "commands.hpp"
#include "inputs/batch.hpp"
#include "inputs/gamefs.hpp"
#include "inputs/inputs.hpp"
#include "inputs/load.hpp"
#include "inputs/player.hpp"
#include "options/info.hpp"
#include "options/shared.hpp"
#include "resolve/clips.hpp"

namespace md2tool {
namespace {

using nlohmann::ordered_json;

ordered_json vec_json(glm::vec3 v) { return ordered_json::array({v.x, v.y, v.z}); }

std::string vec_text(glm::vec3 v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << '(' << v.x << ", " << v.y << ", " << v.z << ')';
  return s.str();
}

ordered_json header_json(const md2::Header& h) {
  return ordered_json{{"ident", h.ident},           {"version", h.version},       {"skinwidth", h.skinwidth},
                      {"skinheight", h.skinheight}, {"framesize", h.framesize},   {"num_skins", h.num_skins},
                      {"num_xyz", h.num_xyz},       {"num_st", h.num_st},         {"num_tris", h.num_tris},
                      {"num_glcmds", h.num_glcmds}, {"num_frames", h.num_frames}, {"ofs_skins", h.ofs_skins},
                      {"ofs_st", h.ofs_st},         {"ofs_tris", h.ofs_tris},     {"ofs_frames", h.ofs_frames},
                      {"ofs_glcmds", h.ofs_glcmds}, {"ofs_end", h.ofs_end}};
}

ordered_json report_json(const std::string& file, const md2::DecodeResult& r, const InfoOptions& o,
                         const std::string& read_error) {
  ordered_json j;
  j["schema"] = "md2tool.info/1";
  j["file"] = file;
  j["ok"] = r.ok();
  if (!read_error.empty()) {
    j["read_error"] = read_error;
    return j;
  }
  j["bytes"] = r.file_size;
  if (r.header_read) j["header"] = header_json(r.header);
  if (r.model) {
    const md2::Model& m = *r.model;
    j["skins"] = m.skins;
    j["triangles_used"] = m.tris.size();
    j["dropped_triangles"] = r.dropped_triangles;
    ordered_json clips = ordered_json::array();
    const md2::ClipMode mode = parse_clip_mode(o.clips);
    for (const md2::Clip& c : md2::make_clips(m, mode))
      clips.push_back({{"name", c.name},
                       {"first", c.first},
                       {"last", c.last},
                       {"frames", c.last - c.first + 1},
                       {"fps", c.fps},
                       {"loop", c.loop}});
    j["clip_mode"] =
        clip_mode_name(mode == md2::ClipMode::automatic
                           ? (m.frames.size() == md2::kQ2PlayerFrames ? md2::ClipMode::q2player : md2::ClipMode::stem)
                           : mode);
    j["clips"] = clips;
    const md2::Bounds b = md2::model_bounds(m);
    j["bounds"] = {{"min", vec_json(b.min)}, {"max", vec_json(b.max)}};
    if (o.frames) {
      ordered_json frames = ordered_json::array();
      for (std::size_t i = 0; i < m.frames.size(); ++i) {
        const md2::Bounds fb = md2::frame_bounds(m.frames[i]);
        frames.push_back(
            {{"index", i}, {"name", m.frames[i].name}, {"min", vec_json(fb.min)}, {"max", vec_json(fb.max)}});
      }
      j["frames"] = frames;
    }
  }
  ordered_json diags = ordered_json::array();
  for (const md2::Diagnostic& d : r.diagnostics)
    diags.push_back({{"code", md2::code_info(d.code).name},
                     {"severity", md2::to_string(d.severity)},
                     {"offset", d.offset},
                     {"message", md2::message(d)},
                     {"args", d.args}});
  j["diagnostics"] = diags;
  ordered_json engines = ordered_json::array();
  for (const md2::EngineVerdict& e : r.engines) engines.push_back(verdict_json(e));
  j["engines"] = engines;
  return j;
}

void report_text(std::ostream& os, const std::string& file, const md2::DecodeResult& r, const InfoOptions& o) {
  os << file << ": " << r.file_size << " bytes";
  if (!r.header_read) {
    os << ", not an MD2 (too short for a header)\n";
    return;
  }
  const md2::Header& h = r.header;
  os << (r.ok() ? ", MD2 version " : ", invalid MD2 (version ") << h.version << (r.ok() ? "" : ")") << '\n';
  os << "  skin size " << h.skinwidth << "x" << h.skinheight << ", framesize " << h.framesize << '\n';
  os << "  counts: skins " << h.num_skins << ", xyz " << h.num_xyz << ", st " << h.num_st << ", tris " << h.num_tris
     << ", glcmds " << h.num_glcmds << ", frames " << h.num_frames << '\n';
  os << "  offsets: skins " << h.ofs_skins << ", st " << h.ofs_st << ", tris " << h.ofs_tris << ", frames "
     << h.ofs_frames << ", glcmds " << h.ofs_glcmds << ", end " << h.ofs_end << '\n';
  if (r.model) {
    const md2::Model& m = *r.model;
    if (m.skins.empty()) os << "  skins: none named\n";
    for (std::size_t i = 0; i < m.skins.size(); ++i)
      os << "  skin " << i << ": " << (m.skins[i].empty() ? "(ignored)" : m.skins[i]) << '\n';
    if (r.dropped_triangles > 0)
      os << "  triangles: " << m.tris.size() << " used, " << r.dropped_triangles << " dropped\n";
    const auto clips = md2::make_clips(m, parse_clip_mode(o.clips));
    os << "  clips (" << clips.size() << "):\n";
    for (const md2::Clip& c : clips)
      os << "    " << std::left << std::setw(12) << c.name << std::right << std::setw(4) << c.first << " - "
         << std::setw(4) << c.last << "  " << std::setw(3) << (c.last - c.first + 1) << " frames  "
         << (c.loop ? "loop" : "once") << '\n';
    const md2::Bounds b = md2::model_bounds(m);
    os << "  bounds: " << vec_text(b.min) << " to " << vec_text(b.max) << '\n';
    if (o.frames) {
      for (std::size_t i = 0; i < m.frames.size(); ++i) {
        const md2::Bounds fb = md2::frame_bounds(m.frames[i]);
        os << "    frame " << std::setw(4) << i << " " << std::left << std::setw(16) << m.frames[i].name << std::right
           << vec_text(fb.min) << " to " << vec_text(fb.max) << '\n';
      }
    }
  }
  os << "  engines:\n";
  for (const md2::EngineVerdict& e : r.engines) os << "    " << verdict_text(e) << '\n';
}

// Where the model's skins and palette are looked up, and what a player folder holds.
struct Surroundings {
  GameDir game;
  std::shared_ptr<const PlayerFolder> player;
  std::vector<PartVerdicts> parts;  // the player's weapon and VWeps, each judged by its own bytes and skins
};

ordered_json parts_json(const std::vector<PartVerdicts>& parts) {
  ordered_json a = ordered_json::array();
  for (const PartVerdicts& p : parts) {
    ordered_json engines = ordered_json::array();
    for (const md2::EngineVerdict& e : p.engines) engines.push_back(verdict_json(e));
    a.push_back({{"file", p.file},
                 {"error", p.error.empty() ? ordered_json(nullptr) : ordered_json(p.error)},
                 {"engines", engines}});
  }
  return a;
}

ordered_json names_json(const std::vector<FileRef>& files) {
  ordered_json a = ordered_json::array();
  for (const FileRef& f : files) a.push_back(f.shown);
  return a;
}

void add_surroundings(ordered_json& j, const Surroundings& s) {
  j["game_dir"] =
      s.game.empty() ? ordered_json(nullptr) : ordered_json{{"path", s.game.shown}, {"reason", s.game.reason}};
  if (!s.player) return;
  const PlayerFolder& p = *s.player;
  j["player"] = {{"name", p.name},
                 {"weapon", p.weapon ? ordered_json(p.weapon->shown) : ordered_json(nullptr)},
                 {"weapon_skin", p.weapon_skin ? ordered_json(p.weapon_skin->shown) : ordered_json(nullptr)},
                 {"vweps", names_json(p.vweps)},
                 {"skins", names_json(p.skins)},
                 {"icons", names_json(p.icons)},
                 {"parts", parts_json(s.parts)}};
}

void surroundings_text(std::ostream& os, const Surroundings& s) {
  os << "  game folder: " << (s.game.empty() ? "none found" : s.game.shown + " (" + s.game.reason + ")") << '\n';
  if (!s.player) return;
  const PlayerFolder& p = *s.player;
  const auto list = [&](const char* what, const std::vector<FileRef>& files) {
    os << "    " << what << " (" << files.size() << "):";
    for (const FileRef& f : files) os << ' ' << f.filename();
    os << '\n';
  };
  os << "  player " << p.name << ": body tris.md2, weapon " << (p.weapon ? p.weapon->filename() : "none")
     << ", weapon skin " << (p.weapon_skin ? p.weapon_skin->filename() : "none") << '\n';
  list("skins", p.skins);
  list("icons", p.icons);
  if (!p.vweps.empty()) list("vweps", p.vweps);
  for (const PartVerdicts& part : s.parts) {
    os << "    " << part.file << " engines:" << (part.error.empty() ? "" : " not read: " + part.error) << '\n';
    for (const md2::EngineVerdict& e : part.engines) os << "      " << verdict_text(e) << '\n';
  }
}

}  // namespace

CLI::App* register_info(CLI::App& app, InfoOptions& o) {
  CLI::App* c = app.add_subcommand("info", "Inspect MD2 files: header, skins, clips, bounds, diagnostics, engines");
  c->add_option("files", o.files, "MD2 files, folders, PAK archives (every model inside), or ARCHIVE.pak:ENTRY")
      ->required();
  c->add_flag("--json", o.json,
              "One JSON object per file (one document for one file; for a batch one per line, then a summary object)");
  c->add_flag("--strict", o.strict, "Treat warnings as errors");
  c->add_flag("--frames", o.frames, "Also list every frame with its bounds");
  c->add_option("--clips", o.clips,
                "How frames are grouped into clips: auto (q2player for 198 frames, else stem), stem, q2player, none")
      ->check(CLI::IsMember(clip_mode_names()))
      ->capture_default_str();
  add_batch_flags(c, o.batch, false);
  return c;
}

int run_info(const InfoOptions& o, Context& ctx) {
  const InputList inputs = collect_inputs(o.files, o.batch, o.strict, ctx);
  // An archive is listed once, before its first model: entries, models, refused entries.
  std::map<const PakArchive*, std::size_t> models;
  std::map<const Input*, const PakArchive*> first_of;
  for (const Input& in : inputs.inputs)
    if (in.pak && models[in.pak.get()]++ == 0) first_of[&in] = in.pak.get();
  BatchOptions b = o.batch;
  b.json = o.json;
  return run_batch(inputs, b, {}, ctx, [&](const Input& in, Context& job) {
    const Loaded l = load_md2(in, o.strict, job);
    Surroundings around;
    if (l.ok()) around = {find_game_dir(in, *l.result.model, "", job), in.player, {}};
    if (l.ok() && in.player) around.parts = judge_player_parts(*in.player);
    if (o.json) {
      ordered_json j = report_json(in.name, l.result, o, l.read_error);
      if (l.ok()) add_surroundings(j, around);
      if (in.pak) {
        j["archive"] = in.pak->shown;
        j["entry"] = in.entry->name;
      }
      job.out << j.dump(inputs.batch ? -1 : 2) << '\n';
    } else {
      if (const auto it = first_of.find(&in); it != first_of.end() && job.verbosity >= 0) {
        const PakArchive& p = *it->second;
        job.out << p.shown << ": PAK archive, " << p.size << " bytes, " << p.index.entries.size() << " usable entries, "
                << models[&p] << " models";
        if (!p.index.diagnostics.empty()) job.out << ", " << p.index.diagnostics.size() << " entries refused";
        job.out << '\n';
      }
      if (l.read_error.empty() && job.verbosity >= 0) report_text(job.out, in.name, l.result, o);
      if (l.ok() && job.verbosity >= 0) surroundings_text(job.out, around);
      report_load(job, in.name, l);
    }
    return l.ok() ? kExitOk : kExitBadInput;
  });
}

}  // namespace md2tool
