// The engine rule tables as Markdown: the generated part of docs/md2-format.md (`make docs`;
// a test fails when the checked-in page is stale).
#include <string>

#include "md2/core.hpp"

namespace md2 {
namespace {

void cell(std::string& s, std::string_view text) {
  for (char ch : text) {
    if (ch == '|') s += '\\';  // a pipe would end the table cell
    s += ch;
  }
}

}  // namespace

std::string engine_rules_markdown() {
  std::string s = "<!-- Generated from lib/src/core/engines/engine_*.cpp by `make docs`; do not edit by hand. -->\n";
  for (const EngineTableInfo& t : engine_tables()) {
    s += "\n### ";
    s += t.engine;
    if (!t.renderer.empty()) (s += " (") += std::string(t.renderer) + ")";
    s += "\n\n";
    (s += t.version) += ", `";
    (s += t.loader) +=
        "`. Rules in the order the loader applies them; the first that refuses, draws "
        "nothing or is undefined ends loading.\n\n";
    s += "| # | rule | condition | outcome | engine prints | source |\n| --- | --- | --- | --- | --- | --- |\n";
    int n = 0;
    for (const EngineRuleInfo& r : t.rules) {
      s += "| " + std::to_string(++n) + " | `";
      (s += r.rule) += "` | ";
      cell(s, r.condition);
      (s += " | ") += r.outcome;
      s += " | ";
      cell(s, r.message.empty() ? std::string_view("(nothing)") : r.message);
      s += " | `";
      (s += r.source) += "` |\n";
    }
  }
  return s;
}

}  // namespace md2
