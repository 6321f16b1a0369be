#include "weapon.hpp"

#include <algorithm>
#include <ostream>

#include <CLI/CLI.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/report.hpp"
#include "inputs/inputs.hpp"
#include "inputs/load.hpp"
#include "inputs/player.hpp"
#include "options/shared.hpp"
#include "skin_images.hpp"

namespace md2tool {
namespace fs = std::filesystem;

void add_weapon_flags(CLI::App* c, WeaponArgs& o) {
  auto* none = c->add_flag("--no-weapon", o.no_weapon, "Player folders: leave the weapon out");
  c->add_option("--weapon", o.weapon,
                "Player folders: draw this w_*.md2 or a_*.md2 (e.g. w_railgun) instead of weapon.md2")
      ->excludes(none);
}

namespace {

// The model file the weapon comes from, or null (with a message when --weapon names none).
const FileRef* pick(const PlayerFolder& p, const WeaponArgs& w, const std::string& body, const Context& ctx,
                    bool& bad) {
  if (w.weapon.empty()) return p.weapon ? &*p.weapon : nullptr;
  for (const FileRef& f : p.vweps)
    if (md2::ascii_lower(f.stem()) == md2::ascii_lower(w.weapon) ||
        md2::ascii_lower(f.filename()) == md2::ascii_lower(w.weapon))
      return &f;
  std::string have;
  for (const FileRef& f : p.vweps) have += (have.empty() ? "" : ", ") + f.stem();
  report_code(ctx.err, body, CliCode::USAGE)
      << "--weapon " << w.weapon << ": the folder has " << (have.empty() ? "no w_*.md2 or a_*.md2" : have) << '\n';
  bad = true;
  return nullptr;
}

}  // namespace

bool wants_weapon(const Input& body, const WeaponArgs& w) {
  return body.player && !w.no_weapon && (!w.weapon.empty() || body.player->weapon);
}

int load_weapon(const Input& body, const md2::Model& body_model, const WeaponArgs& w, bool strict,
                const SkinArgs* skins, const Context& ctx, std::optional<Weapon>& out) {
  out.reset();
  if (!wants_weapon(body, w)) return kExitOk;
  bool bad = false;
  const FileRef* file = pick(*body.player, w, body.name, ctx, bad);
  if (!file) return bad ? kExitUsage : kExitOk;
  Weapon weapon{input_of(*file, fs::path(body.rel).replace_filename(file->stem())), {}, {}};
  weapon.loaded = load_md2(weapon.input, strict, ctx);
  report_load(ctx, weapon.input.name, weapon.loaded);
  if (!weapon.loaded.ok()) return kExitBadInput;
  const std::size_t nw = weapon.model().frames.size(), nb = body_model.frames.size();
  if (nw != nb) {
    md2::Diagnostic d{md2::Code::PLAYER_WEAPON_FRAMES,
                      md2::Severity::warning,
                      md2::field::num_frames,
                      {std::to_string(nw), std::to_string(nb)}};
    if (strict) d.severity = md2::Severity::error;
    report_diagnostics(ctx, weapon.input.name, {d});
    if (d.severity == md2::Severity::error) return kExitBadInput;
  }
  if (skins)
    if (const int s = resolve_weapon_skins(*skins, weapon.input, weapon.loaded.result, *body.player, ctx, weapon.skins);
        s != kExitOk)
      return s;
  out = std::move(weapon);
  return kExitOk;
}

}  // namespace md2tool
