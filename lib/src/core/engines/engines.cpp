// What each engine's own loader does with a file: the rule tables (engine_quake2.cpp,
// engine_yamagi.cpp, engine_q2pro.cpp) evaluated in their loader's order over facts gathered
// once from the raw bytes. Renderers of one engine that agree are reported as one verdict.
#include <algorithm>
#include <string>

#include "core/common/internal.hpp"
#include "engine_rules.hpp"

namespace md2 {
namespace detail {
namespace {

bool ends_loading(EngineOutcome o) {
  return o == EngineOutcome::refuses || o == EngineOutcome::undefined || o == EngineOutcome::draws_nothing;
}

}  // namespace

EngineVerdict evaluate(const EngineTable& t, const EngineFacts& f) {
  EngineVerdict v{t.engine, t.renderer, EngineOutcome::loads, true, {}, t.loader, {}};
  for (const EngineRule& rule : t.rules) {
    std::optional<std::string> reason = rule.check(f);
    if (!reason) continue;
    v.findings.push_back({rule.id, rule.outcome, std::move(*reason), rule.source});
    if (ends_loading(rule.outcome)) break;
  }
  for (const EngineFinding& e : v.findings) {
    if (ends_loading(e.outcome)) {
      v.outcome = e.outcome, v.reason = e.reason, v.source = e.source;
      break;
    }
    if (e.outcome != EngineOutcome::loads_changed) continue;
    if (v.outcome == EngineOutcome::loads) v.source = e.source;
    v.outcome = EngineOutcome::loads_changed;
    v.reason += (v.reason.empty() ? "" : "; ") + e.reason;
  }
  if (v.outcome == EngineOutcome::loads)  // what it tolerates (bad fields it never reads)
    for (const EngineFinding& e : v.findings) v.reason += (v.reason.empty() ? "" : "; ") + e.reason;
  v.loads = v.outcome == EngineOutcome::loads || v.outcome == EngineOutcome::loads_changed ||
            v.outcome == EngineOutcome::draws_nothing;
  return v;
}

namespace {

bool same(const EngineVerdict& a, const EngineVerdict& b) { return a.outcome == b.outcome && a.reason == b.reason; }

// One verdict per engine when its renderers agree, else one per renderer.
void add_engine(std::vector<EngineVerdict>& out, std::span<const EngineTable> tables, const EngineFacts& f) {
  std::vector<EngineVerdict> each;
  for (const EngineTable& t : tables) each.push_back(evaluate(t, f));
  bool agree = true;
  for (const EngineVerdict& v : each) agree = agree && same(v, each.front());
  if (agree) {
    each.front().renderer = {};
    out.push_back(std::move(each.front()));
    return;
  }
  for (EngineVerdict& v : each) out.push_back(std::move(v));
}

std::span<const EngineTable> (*const kEngines[])() = {quake2_tables, yamagi_tables, q2pro_tables};

}  // namespace

std::vector<EngineRule> join(std::initializer_list<std::span<const EngineRule>> parts) {
  std::vector<EngineRule> out;
  for (std::span<const EngineRule> p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace detail

std::string_view to_string(EngineOutcome o) {
  switch (o) {
    case EngineOutcome::loads:
      return "loads";
    case EngineOutcome::loads_changed:
      return "loads_changed";
    case EngineOutcome::draws_nothing:
      return "draws_nothing";
    case EngineOutcome::refuses:
      return "refuses";
    case EngineOutcome::undefined:
      return "undefined";
  }
  return "?";
}

std::vector<EngineVerdict> judge_engines(std::span<const std::byte> bytes, const EngineScene& scene) {
  detail::EngineFacts facts = detail::gather_engine_facts(bytes);
  facts.entity_skin = scene.entity_skin;
  std::vector<EngineVerdict> out;
  for (auto tables : detail::kEngines) detail::add_engine(out, tables(), facts);
  return out;
}

std::span<const std::string_view> engine_names() {
  static constexpr std::string_view kNames[] = {"quake2", "yamagi", "q2pro"};
  return kNames;
}

EngineLimits engine_limits(std::span<const std::string> engines) {
  EngineLimits out;
  for (const std::string& name : engines) {
    const EngineLimits l = name == "quake2"   ? detail::quake2_limits()
                           : name == "yamagi" ? detail::yamagi_limits()
                           : name == "q2pro"  ? detail::q2pro_limits()
                                              : EngineLimits{};
    out.max_xyz = std::min(out.max_xyz, l.max_xyz);
    out.max_tris = std::min(out.max_tris, l.max_tris);
    out.max_corners = std::min(out.max_corners, l.max_corners);
    out.max_frames = std::min(out.max_frames, l.max_frames);
    out.max_skin_width = std::min(out.max_skin_width, l.max_skin_width);
    out.max_skin_height = std::min(out.max_skin_height, l.max_skin_height);
    out.max_file = std::min(out.max_file, l.max_file);
  }
  return out;
}

std::vector<EngineTableInfo> engine_tables() {
  std::vector<EngineTableInfo> out;
  for (auto tables : detail::kEngines) {
    for (const detail::EngineTable& t : tables()) {
      EngineTableInfo info{t.engine, t.renderer, t.version, t.loader, {}};
      for (const detail::EngineRule& r : t.rules)
        info.rules.push_back({r.id, r.source, r.condition, to_string(r.outcome), r.message});
      out.push_back(std::move(info));
    }
  }
  return out;
}

}  // namespace md2
