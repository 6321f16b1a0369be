// Engine verdicts as text and JSON.
#include "verdicts.hpp"

namespace md2tool {

std::string_view outcome_words(md2::EngineOutcome o) {
  switch (o) {
    case md2::EngineOutcome::loads:
      return "loads";
    case md2::EngineOutcome::loads_changed:
      return "loads, changed";
    case md2::EngineOutcome::draws_nothing:
      return "draws nothing";
    case md2::EngineOutcome::refuses:
      return "refuses";
    case md2::EngineOutcome::undefined:
      return "undefined (a crash or garbage)";
  }
  return "?";
}

std::string verdict_engine(const md2::EngineVerdict& e) {
  std::string s(e.engine);
  if (!e.renderer.empty()) s += " (" + std::string(e.renderer) + ")";
  return s;
}

std::string verdict_text(const md2::EngineVerdict& e) {
  std::string s = verdict_engine(e) + ": " + std::string(outcome_words(e.outcome));
  if (e.reason.empty()) return s;
  if (e.outcome == md2::EngineOutcome::loads) return s + " (" + e.reason + ")";
  return s + ": " + e.reason + " [" + std::string(e.source) + "]";
}

nlohmann::ordered_json verdict_json(const md2::EngineVerdict& e) {
  nlohmann::ordered_json findings = nlohmann::ordered_json::array();
  for (const md2::EngineFinding& f : e.findings)
    findings.push_back(
        {{"rule", f.rule}, {"outcome", md2::to_string(f.outcome)}, {"reason", f.reason}, {"source", f.source}});
  return {{"engine", e.engine},
          {"renderer", e.renderer.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(e.renderer)},
          {"loads", e.loads},
          {"outcome", md2::to_string(e.outcome)},
          {"reason", e.reason},
          {"source", e.source},
          {"findings", findings}};
}

}  // namespace md2tool
