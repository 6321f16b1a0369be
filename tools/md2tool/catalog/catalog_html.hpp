// catalog's text helpers: everything a page shows from a file (skin and frame names, paths
// inside a PAK, readme text) is untrusted, so it reaches HTML only through html_escape, and
// file names in the site only through site_name.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace md2tool {

// & < > " ' as entities, so the text is inert inside an element or a quoted attribute; bytes
// that are not valid UTF-8 and control characters (but tab and newline) become U+FFFD.
std::string html_escape(std::string_view text);
inline std::string esc(std::string_view text) { return html_escape(text); }

// FNV-1a over bytes, 64 bits: a change detector for the incremental re-run (the manifest
// compares the hashes of what a model's outputs are made from), not a defence.
class Hash64 {
 public:
  Hash64& add(std::span<const std::byte> bytes);
  Hash64& add(std::string_view text);  // the text and its length, so ("ab","c") != ("a","bc")
  uint64_t value() const { return h_; }
  std::string hex() const;  // 16 lowercase hex digits

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

// The characters site_name keeps and model_file_name accepts: [A-Za-z0-9._-].
constexpr bool site_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
}

// A file name for the site from an input's name: [A-Za-z0-9._-] kept, every other byte '_',
// no leading '.', the last 60 characters of a longer name, then '-' and 8 hex digits of the name's hash, so two
// names that sanitise alike stay apart. Never empty, never holds '/', never "." or "..".
std::string site_name(std::string_view name);
// The same with the hash of `key`: the name shown (players/male) and the input it stands for
// (/q2/players/male/tris.md2), so two inputs shown alike stay apart.
std::string site_name(std::string_view name, std::string_view key);

// A path relative to the site as a URL in an attribute: each segment percent-encoded
// (site_name's output needs none, but it keeps any path safe).
std::string url_path(std::string_view relative);

}  // namespace md2tool
