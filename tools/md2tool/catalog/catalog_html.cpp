#include "catalog_html.hpp"

#include <cstdio>

#include "md2/core.hpp"

namespace md2tool {
namespace {

const char* entity(char c) {
  switch (c) {
    case '&':
      return "&amp;";
    case '<':
      return "&lt;";
    case '>':
      return "&gt;";
    case '"':
      return "&quot;";
    case '\'':
      return "&#39;";
    default:
      return nullptr;
  }
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const std::size_t n = md2::utf8_length(text, i);
    if (n == 0 || (n == 1 && static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      out += "\xef\xbf\xbd";  // U+FFFD
      ++i;
    } else if (const char* e = entity(c)) {
      out += e, ++i;
    } else {
      out.append(text.substr(i, n)), i += n;
    }
  }
  return out;
}

Hash64& Hash64::add(std::span<const std::byte> bytes) {
  for (const std::byte b : bytes) h_ = (h_ ^ static_cast<uint8_t>(b)) * 0x100000001b3ull;
  return *this;
}

Hash64& Hash64::add(std::string_view text) {
  add(std::as_bytes(std::span(text.data(), text.size())));
  const std::string len = "#" + std::to_string(text.size());
  return add(std::as_bytes(std::span(len.data(), len.size())));
}

std::string Hash64::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

std::string site_name(std::string_view name) { return site_name(name, name); }

std::string site_name(std::string_view name, std::string_view key) {
  // The end of a path tells models apart (players/male/tris.md2): a long name keeps its tail.
  const std::string_view tail = name.size() > 60 ? name.substr(name.size() - 60) : name;
  std::string out;
  for (const char c : tail) out += site_char(c) ? c : '_';
  if (out.empty() || out[0] == '.') out.insert(out.begin(), '_');
  return out + "-" + Hash64().add(key).hex().substr(0, 8);
}

std::string url_path(std::string_view relative) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const char c : relative) {
    const auto u = static_cast<unsigned char>(c);
    if (site_char(c) || c == '/')
      out += c;
    else
      out += '%', out += hex[u >> 4], out += hex[u & 15];
  }
  return out;
}

}  // namespace md2tool
