#include "import_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/context.hpp"
#include "base/report.hpp"
#include "base/verdicts.hpp"
#include "options/convert.hpp"

namespace md2tool {

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

bool targeted(const FitPlan& plan, std::string_view engine) {
  return std::find(plan.engines.begin(), plan.engines.end(), engine) != plan.engines.end();
}

}  // namespace

FitPlan fit_plan(const ConvertOptions& o) {
  FitPlan p;
  p.on = !o.no_fit;
  p.engines = o.engines;
  p.limits = md2::engine_limits(p.engines);
  if (o.max_triangles) p.limits.max_tris = std::min(p.limits.max_tris, o.max_triangles);
  if (o.max_vertices) p.limits.max_xyz = std::min(p.limits.max_xyz, o.max_vertices);
  return p;
}

std::optional<md2::Diagnostic> check_frames(const md2::ImportedMesh& mesh, const FitPlan& plan) {
  if (!plan.on || mesh.frames.size() <= plan.limits.max_frames) return std::nullopt;
  return md2::diagnostic(
      md2::Code::IMPORT_FIT_FRAMES, 0,
      {std::to_string(mesh.frames.size()), "the " + std::to_string(plan.limits.max_frames) + " that " +
                                               joined(plan.engines) + " take (q2pro's MD2_MAX_FRAMES)"});
}

namespace {

std::string counts_text(const md2::MeshCounts& c) {
  return std::to_string(c.tris) + " triangles, " + std::to_string(c.xyz) + " vertices, " + std::to_string(c.corners) +
         " corners";
}

// How fitting got there: "borders locked stopped at 5120 triangles, ...; fitted with borders free".
std::string steps_text(const std::vector<md2::FitStep>& steps) {
  std::string out;
  for (const md2::FitStep& s : steps) {
    if (!out.empty()) out += "; ";
    const std::string name(md2::to_string(s.kind));
    out += s.fitted             ? "fitted with " + name
           : s.counts.tris == 0 ? name + " left no triangle"
                                : name + " stopped at " + counts_text(s.counts);
  }
  return out;
}

// The engines whose own limits take what the last step reached: what --engines would fit.
std::string engines_that_take(const md2::MeshCounts& c) {
  std::string out;
  for (const std::string_view e : md2::engine_names()) {
    const md2::EngineLimits l = md2::engine_limits(std::vector<std::string>{std::string(e)});
    if (c.tris <= l.max_tris && c.xyz <= l.max_xyz && c.corners <= l.max_corners)
      out += (out.empty() ? "" : ", ") + std::string(e);
  }
  return out.empty() ? "no engine takes that many" : "--engines " + out + " would take it";
}

void step_stats(const std::vector<md2::FitStep>& steps, JobStats& stats) {
  for (const md2::FitStep& s : steps) {
    std::string key(md2::to_string(s.kind));
    std::replace(key.begin(), key.end(), ' ', '_');
    stats.fit.insert(stats.fit.end(), {{key + "_triangles", s.counts.tris}, {key + "_vertices", s.counts.xyz}});
    if (s.fitted) stats.fit.push_back({key + "_max_error", s.max_error});
  }
  stats.fit.push_back({"fit_steps", static_cast<double>(steps.size())});
}

}  // namespace

std::vector<md2::Diagnostic> fit_mesh(md2::ImportedMesh& mesh, const FitPlan& plan, JobStats* stats) {
  if (!plan.on) return {};
  bool fits = false;
  const md2::MeshFit f = md2::fit_mesh(mesh, plan.limits, fits);
  const md2::EngineLimits& l = plan.limits;
  if (!fits) {
    const md2::MeshCounts reached =
        f.steps.empty() || f.steps.back().counts.tris == 0 ? f.before : f.steps.back().counts;
    return {md2::diagnostic(
        md2::Code::IMPORT_OVER_LIMIT, 0,
        {"the mesh's triangles, vertices and corners (no simplification fits: " + steps_text(f.steps) + "; " +
             engines_that_take(reached) + ")",
         std::to_string(f.before.tris) + ", " + std::to_string(f.before.xyz) + ", " + std::to_string(f.before.corners),
         std::to_string(l.max_tris) + ", " + std::to_string(l.max_xyz) + ", " + std::to_string(l.max_corners)})};
  }
  if (!f.changed) return {};
  const double share = f.model_size > 0 ? 100.0 * f.max_error / f.model_size : 0.0;
  if (stats) {
    stats->fit.insert(stats->fit.end(), {{"triangles_before", f.before.tris},
                                         {"triangles_after", f.after.tris},
                                         {"vertices_before", f.before.xyz},
                                         {"vertices_after", f.after.xyz},
                                         {"max_error", f.max_error},
                                         {"max_error_share", share / 100.0}});
    step_stats(f.steps, *stats);
  }
  return {md2::diagnostic(md2::Code::IMPORT_FIT_MESH, 0,
                          {std::to_string(f.before.tris), std::to_string(f.before.xyz), std::to_string(f.after.tris),
                           std::to_string(f.after.xyz), joined(plan.engines), fixed(f.max_error, 2), fixed(share, 2),
                           steps_text(f.steps)})};
}

std::optional<md2::Diagnostic> fit_skin_size(int32_t& w, int32_t& h, const FitPlan& plan, JobStats* stats) {
  const int32_t mw = plan.limits.max_skin_width, mh = plan.limits.max_skin_height;
  if (!plan.on || (w <= mw && h <= mh)) return std::nullopt;
  const double s = std::min(static_cast<double>(mw) / w, static_cast<double>(mh) / h);
  const int32_t fw = std::max(1, static_cast<int32_t>(std::floor(w * s))),
                fh = std::max(1, static_cast<int32_t>(std::floor(h * s)));
  const md2::Diagnostic d =
      md2::diagnostic(md2::Code::IMPORT_FIT_SKIN, 0,
                      {std::to_string(w), std::to_string(h), std::to_string(fw), std::to_string(fh),
                       joined(plan.engines) + " (at most " + std::to_string(mw) + "x" + std::to_string(mh) + ")"});
  if (stats)
    stats->fit.insert(stats->fit.end(),
                      {{"skin_width_before", w}, {"skin_height_before", h}, {"skin_width", fw}, {"skin_height", fh}});
  w = fw, h = fh;
  return d;
}

std::vector<md2::Diagnostic> judge(std::span<const std::byte> bytes, bool strict, const FitPlan& plan) {
  std::vector<md2::Diagnostic> out;
  const std::vector<md2::EngineVerdict> v = md2::decode(bytes).engines;
  std::string all, target;
  for (const md2::EngineVerdict& e : v) {
    if (e.draws()) continue;  // drawn as a model: loads, or loads with a change it names
    out.push_back(md2::diagnostic(md2::Code::IMPORT_ENGINE_WARNS, 0, {verdict_engine(e), verdict_text(e)}));
    all += (all.empty() ? "" : "; ") + verdict_text(e);
    if (targeted(plan, e.engine)) target += (target.empty() ? "" : "; ") + verdict_text(e);
  }
  if (out.size() == v.size()) return {md2::diagnostic(md2::Code::IMPORT_ENGINE_REFUSES, 0, {all})};
  if (plan.on && !target.empty()) return {md2::diagnostic(md2::Code::IMPORT_ENGINE_REFUSES, 0, {target})};
  promote(out, strict);
  return out;
}

}  // namespace md2tool
