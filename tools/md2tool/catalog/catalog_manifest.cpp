#include "catalog_manifest.hpp"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include "base/io.hpp"
#include "catalog_html.hpp"

namespace md2tool {
namespace fs = std::filesystem;

std::map<std::string, CatalogPrevious> read_manifest(const fs::path& file) {
  std::map<std::string, CatalogPrevious> out;
  const ReadResult r = read_file(file, uint64_t{256} << 20);
  if (!r.error.empty()) return out;
  const auto* text = reinterpret_cast<const char*>(r.bytes.data());
  const nlohmann::json j = nlohmann::json::parse(text, text + r.bytes.size(), nullptr, false);
  if (!j.is_object() || !j.contains("models") || !j["models"].is_array()) return out;
  for (const nlohmann::json& m : j["models"]) {
    if (!m.is_object() || !m.value("id", nlohmann::json()).is_string()) continue;
    CatalogPrevious p;
    if (m.contains("key") && m["key"].is_string()) p.key = m["key"].get<std::string>();
    if (m.contains("files") && m["files"].is_array())
      for (const nlohmann::json& f : m["files"])
        if (f.is_string()) p.files.push_back(f.get<std::string>());
    out[m["id"].get<std::string>()] = std::move(p);
  }
  return out;
}

std::string manifest_text(const std::vector<CatalogEntry>& entries) {
  nlohmann::ordered_json models = nlohmann::ordered_json::array();
  for (const CatalogEntry& e : entries) {
    if (e.id.empty()) continue;
    // The page is listed first but not part of the outputs the key covers.
    const std::vector<std::string> outputs(e.files.begin() + (e.files.empty() ? 0 : 1), e.files.end());
    models.push_back({{"id", e.id},
                      {"name", e.name},
                      {"input", e.input},
                      {"key", e.key},
                      {"severity", e.severity()},
                      {"page", e.files.empty() ? "" : e.files.front()},
                      {"files", outputs}});
  }
  nlohmann::ordered_json j = {{"generator", std::string("md2tool ") + MD2TOOL_VERSION}, {"models", models}};
  return j.dump(1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

bool model_file_name(const std::string& rel) {
  if (!rel.starts_with("m/") || rel.size() < 3 || rel[2] == '.') return false;
  return std::all_of(rel.begin() + 2, rel.end(), site_char);
}

std::size_t remove_stale(const fs::path& site, const std::map<std::string, CatalogPrevious>& previous,
                         const std::vector<CatalogEntry>& entries) {
  std::set<std::string> keep;
  for (const CatalogEntry& e : entries) keep.insert(e.files.begin(), e.files.end());
  std::size_t removed = 0;
  for (const auto& [id, p] : previous) {
    std::vector<std::string> files = p.files;
    files.push_back("m/" + id + ".html");
    for (const std::string& f : files) {
      std::error_code ec;
      if (!keep.count(f) && model_file_name(f) && fs::remove(site / f, ec)) ++removed;
    }
  }
  return removed;
}

}  // namespace md2tool
