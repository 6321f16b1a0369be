// Quake 2 PAK archives: header and directory checks. Every count and offset comes from an
// untrusted file, so each is checked in 64 bits against the file size before it is used.
#include <algorithm>
#include <cctype>
#include <string>

#include "core/common/reader.hpp"
#include "md2/core.hpp"

namespace md2 {
namespace {

using detail::Reader;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Shown in a message: control characters as \xNN.
std::string printable(std::string_view s) {
  std::string out;
  for (unsigned char c : s) {
    if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

// The bytes at [at, at + width) up to the first NUL; width + 1 characters when there is none
// (so the caller can tell), the caller having checked that the bytes are there.
std::string name_at(const Reader& in, uint64_t at, std::size_t width) {
  std::string out;
  for (std::size_t i = 0; i < width; ++i) {
    const char c = static_cast<char>(in.at<uint8_t>(at + i));
    if (c == '\0') return out;
    out += c;
  }
  out += '?';
  return out;
}

}  // namespace

std::string_view unsafe_path_reason(std::string_view name) {
  if (name.empty()) return "the name is empty";
  if (name[0] == '/' || name[0] == '\\') return "the path is absolute";
  if (name.size() > 1 && name[1] == ':') return "the path starts with a drive letter";
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f) return "the name holds a control character";
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find_first_of("/\\", start);
    if (end == std::string_view::npos) end = name.size();
    if (name.substr(start, end - start) == "..") return "a '..' component leaves the folder";
    start = end + 1;
  }
  return {};
}

PakHeaderResult parse_pak_header(std::span<const std::byte> head, uint64_t file_size) {
  PakHeaderResult r;
  const Reader in(head);
  if (!in.has(0, kPakHeaderSize) || file_size < kPakHeaderSize) {
    r.error = diagnostic(Code::PAK_TRUNCATED_HEADER, 0, {std::to_string(std::min<uint64_t>(file_size, head.size()))});
    return r;
  }
  std::string ident(4, '\0');
  for (std::size_t i = 0; i < 4; ++i) ident[i] = static_cast<char>(in.at<uint8_t>(i));
  if (ident != "PACK") {
    r.error = diagnostic(Code::PAK_BAD_IDENT, 0, {'"' + printable(ident) + '"'});
    return r;
  }
  const int32_t offset = in.at<int32_t>(4), length = in.at<int32_t>(8);
  const bool fits = offset >= 0 && length >= 0 && length % static_cast<int32_t>(kPakRecordSize) == 0 &&
                    static_cast<uint64_t>(offset) + static_cast<uint64_t>(length) <= file_size &&
                    (length == 0 || static_cast<uint64_t>(offset) >= kPakHeaderSize);
  if (!fits) {
    r.error = diagnostic(Code::PAK_DIRECTORY_OUT_OF_RANGE, 4,
                         {std::to_string(offset), std::to_string(length), std::to_string(file_size)});
    return r;
  }
  r.directory = PakDirectory{static_cast<uint64_t>(offset), static_cast<uint64_t>(length)};
  return r;
}

PakIndex parse_pak_directory(std::span<const std::byte> directory, const PakDirectory& where, uint64_t file_size) {
  PakIndex out;
  const Reader in(directory);
  const uint64_t n = std::min<uint64_t>(where.length, directory.size()) / kPakRecordSize;
  for (uint64_t i = 0; i < n; ++i) {
    const uint64_t at = i * kPakRecordSize, record = where.offset + at;
    const std::string index = std::to_string(i);
    const std::string raw = name_at(in, at, kPakNameSize);
    if (raw.size() > kPakNameSize) {
      out.diagnostics.push_back(
          diagnostic(Code::PAK_ENTRY_NAME_REFUSED, record,
                     {index, printable(raw.substr(0, kPakNameSize)), "the name has no terminator"}));
      continue;
    }
    if (const std::string_view why = unsafe_path_reason(raw); !why.empty()) {
      out.diagnostics.push_back(
          diagnostic(Code::PAK_ENTRY_NAME_REFUSED, record, {index, printable(raw), std::string(why)}));
      continue;
    }
    const int32_t offset = in.at<int32_t>(at + kPakNameSize), length = in.at<int32_t>(at + kPakNameSize + 4);
    if (offset < 0 || length < 0 || static_cast<uint64_t>(offset) + static_cast<uint64_t>(length) > file_size) {
      out.diagnostics.push_back(
          diagnostic(Code::PAK_ENTRY_OUT_OF_RANGE, record,
                     {index, raw, std::to_string(offset), std::to_string(length), std::to_string(file_size)}));
      continue;
    }
    out.entries.push_back({raw, static_cast<uint64_t>(offset), static_cast<uint64_t>(length), record});
  }
  // Index by lower-cased name; the first of a repeated name wins (Quake 2 searches in order).
  std::vector<std::pair<std::string, std::size_t>> named;
  for (std::size_t i = 0; i < out.entries.size(); ++i) named.emplace_back(lower(out.entries[i].name), i);
  std::stable_sort(named.begin(), named.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<bool> drop(out.entries.size(), false);
  for (std::size_t k = 1; k < named.size(); ++k) {
    if (named[k].first != named[k - 1].first) continue;
    std::size_t first = k - 1;
    while (first > 0 && named[first - 1].first == named[k].first) --first;
    const PakEntry& e = out.entries[named[k].second];
    const uint64_t first_index = (out.entries[named[first].second].record - where.offset) / kPakRecordSize;
    out.diagnostics.push_back(
        diagnostic(Code::PAK_ENTRY_DUPLICATE, e.record,
                   {std::to_string((e.record - where.offset) / kPakRecordSize), e.name, std::to_string(first_index)}));
    drop[named[k].second] = true;
  }
  std::vector<PakEntry> kept;
  std::vector<std::size_t> new_index(out.entries.size());
  for (std::size_t i = 0; i < out.entries.size(); ++i) {
    new_index[i] = kept.size();
    if (!drop[i]) kept.push_back(std::move(out.entries[i]));
  }
  out.entries = std::move(kept);
  for (const auto& [name, i] : named)
    if (!drop[i]) out.by_name.emplace_back(name, new_index[i]);
  std::sort(out.diagnostics.begin(), out.diagnostics.end(),
            [](const Diagnostic& a, const Diagnostic& b) { return a.offset < b.offset; });
  return out;
}

const PakEntry* PakIndex::find(std::string_view name) const {
  const std::string key = lower(name);
  const auto it = std::lower_bound(by_name.begin(), by_name.end(), key,
                                   [](const auto& e, const std::string& k) { return e.first < k; });
  return it != by_name.end() && it->first == key ? &entries[it->second] : nullptr;
}

}  // namespace md2
