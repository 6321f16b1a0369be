// md2tool make-sample: writes the project's own sample model and its PCX skin, or with
// --player the same robot as a Quake 2 player folder.
#include <filesystem>
#include <ostream>

#include <CLI/CLI.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "commands.hpp"
#include "options/sample.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

using Files = std::vector<std::pair<fs::path, std::vector<std::byte>>>;

// The skin with its blue (palette entry 2) in another team colour.
md2::IndexedImage recolour(md2::IndexedImage skin, std::array<uint8_t, 3> colour) {
  skin.palette[2] = colour;
  return skin;
}

md2::IndexedImage icon(const md2::IndexedImage& skin) {
  md2::IndexedImage i = skin;
  i.width = i.height = 32;
  i.pixels.assign(32 * 32, 2);
  return i;
}

// players/robot/: tris.md2, weapon.md2, three skins, their icons and the weapon's skin.
Files player_files(const fs::path& dir, const md2::Sample& s) {
  md2::Model body = s.model;
  body.skins = {"players/robot/robot.pcx"};
  const fs::path p = dir / "players" / "robot";
  return {{p / "tris.md2", md2::encode(body)},
          {p / "weapon.md2", md2::encode(s.weapon)},
          {p / "robot.pcx", md2::encode_pcx(s.skin)},
          {p / "ctf_r.pcx", md2::encode_pcx(recolour(s.skin, {200, 40, 40}))},
          {p / "ctf_b.pcx", md2::encode_pcx(recolour(s.skin, {30, 60, 230}))},
          {p / "robot_i.pcx", md2::encode_pcx(icon(s.skin))},
          {p / "ctf_r_i.pcx", md2::encode_pcx(icon(recolour(s.skin, {200, 40, 40})))},
          {p / "ctf_b_i.pcx", md2::encode_pcx(icon(recolour(s.skin, {30, 60, 230})))},
          {p / "weapon.pcx", md2::encode_pcx(s.weapon_skin)}};
}

}  // namespace

CLI::App* register_sample(CLI::App& app, SampleOptions& o) {
  CLI::App* c = app.add_subcommand("make-sample", "Write the built-in sample model (sample.md2 + skin.pcx)");
  c->add_option("-o,--out-dir", o.out_dir, "Folder to write into (created if missing)")->capture_default_str();
  c->add_flag("--player", o.player,
              "Write it as a Quake 2 player folder instead: players/robot/ with tris.md2, weapon.md2, three skins, "
              "icons and weapon.pcx");
  return c;
}

int run_sample(const SampleOptions& o, Context& ctx) {
  const md2::Sample s = md2::make_sample();
  // The model names its skin the Quake way (models/sample/skin.pcx); the file sits beside it.
  const Files files = o.player ? player_files(o.out_dir, s)
                               : Files{{fs::path(o.out_dir) / "sample.md2", md2::encode(s.model)},
                                       {fs::path(o.out_dir) / "skin.pcx", md2::encode_pcx(s.skin)}};
  for (const auto& [path, bytes] : files) {
    std::error_code ec;
    if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    if (ec) {
      report_code(ctx.err, path.parent_path().string(), CliCode::IO_WRITE)
          << "cannot create folder: " << ec.message() << '\n';
      return kExitCannotWrite;
    }
    if (std::string e = write_file_atomic(path, bytes, ctx.max_output); !e.empty()) {
      report_code(ctx.err, path.string(), CliCode::IO_WRITE) << e << '\n';
      return kExitCannotWrite;
    }
    if (ctx.verbosity >= 0) ctx.out << "wrote " << path.string() << " (" << bytes.size() << " bytes)\n";
  }
  return kExitOk;
}

}  // namespace md2tool
