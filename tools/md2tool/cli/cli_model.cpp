// Walks the App that run() parses into CliDoc: names, value placeholder, description, captured
// default, and what the validators say (IsMember's values, ExistingFile, ExistingDirectory,
// Range). This is the only file of the generators that sees CLI11.
#include <algorithm>
#include <set>
#include <stdexcept>
#include <string_view>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "clidocs.hpp"
#include "resolve/clips.hpp"

namespace md2tool {
namespace {

// Where no validator says what a value is. A name here that no command has is an error, so a
// renamed flag cannot leave the table behind.
struct KindByName {
  const char* name;
  ValueKind kind;
};
constexpr KindByName kKindsByName[] = {
    {"--skin", ValueKind::image},         // ExistingFile, but a skin is an image
    {"--palette", ValueKind::palette},    // ExistingFile, but a palette is .pcx/.pal/.lmp
    {"--out-dir", ValueKind::directory},  // created if missing, so no ExistingDirectory
    {"--output", ValueKind::file},       {"--clips", ValueKind::clips},  // a clip mode or a clips file: no IsMember
    {"--files-from", ValueKind::file},                                   // a list file, or - for standard input
};

// The placeholder the man pages show for a value the table above names.
std::string placeholder_of(ValueKind k, const std::string& type) {
  switch (k) {
    case ValueKind::directory:
      return "DIR";
    case ValueKind::image:
    case ValueKind::palette:
      return "FILE";
    case ValueKind::file:
      return type == "TEXT" ? "FILE" : type;
    default:
      return type;
  }
}

// The validators of an option in order. CLI11 2.1 offers them only by index, and says there
// is none left by throwing.
std::vector<CLI::Validator*> validators_of(CLI::Option* opt) {
  std::vector<CLI::Validator*> out;
  for (int i = 0;; ++i) {
    try {
      out.push_back(opt->get_validator(i));
    } catch (const CLI::OptionNotFound&) {
      return out;
    }
  }
}

// IsMember describes itself as "{a,b,c}" (detail::generate_set), values joined by ',' with
// nothing escaped: our values are plain words, so a ',' inside one is a programming error.
std::vector<std::string> set_values(std::string_view desc) {
  std::vector<std::string> out;
  desc = desc.substr(1, desc.size() - 2);
  while (!desc.empty()) {
    const std::size_t comma = desc.find(',');
    out.emplace_back(desc.substr(0, comma));
    if (comma == std::string_view::npos) break;
    desc.remove_prefix(comma + 1);
  }
  return out;
}

// get_type_name() is the type's name followed by ":" + each validator's description.
std::string base_type(const CLI::Option* opt, const std::vector<std::string>& descs) {
  std::string t = opt->get_type_name();
  for (auto d = descs.rbegin(); d != descs.rend(); ++d) {
    const std::string suffix = ":" + *d;
    if (t.size() >= suffix.size() && t.compare(t.size() - suffix.size(), suffix.size(), suffix) == 0)
      t.resize(t.size() - suffix.size());
  }
  return t;
}

std::vector<std::string> long_names(const std::set<CLI::Option*>& opts) {
  std::vector<std::string> out;
  for (const CLI::Option* o : opts) out.push_back(o->get_name());
  std::sort(out.begin(), out.end());
  return out;
}

void read_validators(CLI::Option* opt, OptionDoc& d) {
  std::vector<std::string> descs;
  for (CLI::Validator* v : validators_of(opt)) {
    const std::string desc = v->get_description();
    if (desc.empty()) continue;
    descs.push_back(desc);
    if (desc.size() >= 2 && desc.front() == '{' && desc.back() == '}') {
      d.choices = set_values(desc);
      d.kind = ValueKind::choice;
    } else if (desc == "FILE") {  // CLI::ExistingFile
      d.placeholder = "FILE";
      d.kind = ValueKind::file;
    } else if (desc == "DIR") {  // CLI::ExistingDirectory
      d.placeholder = "DIR";
      d.kind = ValueKind::directory;
    } else if (const std::size_t in = desc.find(" in ["); in != std::string::npos) {  // CLI::Range
      d.range = desc.substr(in + 4);
    }
  }
  if (d.placeholder.empty()) d.placeholder = base_type(opt, descs);
}

OptionDoc describe(CLI::Option* opt) {
  OptionDoc d;
  for (const std::string& s : opt->get_snames()) d.names.push_back("-" + s);
  for (const std::string& l : opt->get_lnames()) d.names.push_back("--" + l);
  if (d.names.empty()) d.positional = opt->get_name(true);
  d.description = opt->get_description();
  d.default_value = opt->get_default_str();
  d.needs = long_names(opt->get_needs());
  d.excludes = long_names(opt->get_excludes());
  d.required = opt->get_required();
  const bool flag = opt->get_items_expected_max() == 0;
  d.repeatable =
      flag ? opt->get_multi_option_policy() == CLI::MultiOptionPolicy::TakeAll : opt->get_items_expected_max() > 1;
  if (flag) return d;
  d.kind = ValueKind::text;
  read_validators(opt, d);
  if (!d.positional.empty()) d.kind = ValueKind::model;  // every command's positional is its inputs
  return d;
}

std::vector<OptionDoc> describe_options(CLI::App& app) {
  std::vector<OptionDoc> out;
  for (CLI::Option* opt : app.get_options()) out.push_back(describe(opt));
  // The positional last, as the synopsis has it.
  std::stable_partition(out.begin(), out.end(), [](const OptionDoc& d) { return d.positional.empty(); });
  return out;
}

bool has_name(const OptionDoc& d, std::string_view name) {
  return std::find(d.names.begin(), d.names.end(), name) != d.names.end();
}

// The table above refines what the validators said; every entry must match some flag.
void apply_kinds_by_name(CliDoc& cli) {
  for (const KindByName& k : kKindsByName) {
    bool found = false;
    for (CommandDoc& c : cli.commands)
      for (OptionDoc& d : c.options)
        if (has_name(d, k.name) && d.kind != ValueKind::none) {
          d.kind = k.kind;
          d.placeholder = placeholder_of(k.kind, d.placeholder);
          if (k.kind == ValueKind::clips) d.choices = clip_mode_names();
          found = true;
        }
    if (!found) throw std::logic_error(std::string("cli_model: no command has a value flag ") + k.name);
  }
}

}  // namespace

CliDoc describe_cli() {
  AllOptions o;
  const std::unique_ptr<CLI::App> app = make_app(o);
  CliDoc cli;
  cli.program = app->get_name();
  cli.description = app->get_description();
  cli.version = MD2TOOL_VERSION;
  cli.globals = describe_options(*app);
  for (CLI::App* sub : app->get_subcommands(std::function<bool(CLI::App*)>{}))
    cli.commands.push_back({sub->get_name(), sub->get_description(), describe_options(*sub)});
  apply_kinds_by_name(cli);
  return cli;
}

}  // namespace md2tool
