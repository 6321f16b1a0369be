// Readmes as the 1990s wrote them, as UTF-8 text: DOS and Windows line ends, DOS's end-of-file
// byte, and the two code pages of the time when the bytes are not UTF-8.
#include <cstdint>

#include "md2/content.hpp"

namespace md2 {

namespace {

// Code page 437 (the DOS console's), 0x80..0xFF: letters, then the box drawing of ASCII art.
constexpr char16_t kCp437[128] = {
    0x00C7, 0x00FC, 0x00E9, 0x00E2, 0x00E4, 0x00E0, 0x00E5, 0x00E7, 0x00EA, 0x00EB, 0x00E8, 0x00EF, 0x00EE,
    0x00EC, 0x00C4, 0x00C5, 0x00C9, 0x00E6, 0x00C6, 0x00F4, 0x00F6, 0x00F2, 0x00FB, 0x00F9, 0x00FF, 0x00D6,
    0x00DC, 0x00A2, 0x00A3, 0x00A5, 0x20A7, 0x0192, 0x00E1, 0x00ED, 0x00F3, 0x00FA, 0x00F1, 0x00D1, 0x00AA,
    0x00BA, 0x00BF, 0x2310, 0x00AC, 0x00BD, 0x00BC, 0x00A1, 0x00AB, 0x00BB, 0x2591, 0x2592, 0x2593, 0x2502,
    0x2524, 0x2561, 0x2562, 0x2556, 0x2555, 0x2563, 0x2551, 0x2557, 0x255D, 0x255C, 0x255B, 0x2510, 0x2514,
    0x2534, 0x252C, 0x251C, 0x2500, 0x253C, 0x255E, 0x255F, 0x255A, 0x2554, 0x2569, 0x2566, 0x2560, 0x2550,
    0x256C, 0x2567, 0x2568, 0x2564, 0x2565, 0x2559, 0x2558, 0x2552, 0x2553, 0x256B, 0x256A, 0x2518, 0x250C,
    0x2588, 0x2584, 0x258C, 0x2590, 0x2580, 0x03B1, 0x00DF, 0x0393, 0x03C0, 0x03A3, 0x03C3, 0x00B5, 0x03C4,
    0x03A6, 0x0398, 0x03A9, 0x03B4, 0x221E, 0x03C6, 0x03B5, 0x2229, 0x2261, 0x00B1, 0x2265, 0x2264, 0x2320,
    0x2321, 0x00F7, 0x2248, 0x00B0, 0x2219, 0x00B7, 0x221A, 0x207F, 0x00B2, 0x25A0, 0x00A0};
// Windows-1252, 0x80..0x9F (0xA0..0xFF are Latin-1's own); its five unassigned bytes as
// Windows' own conversion maps them, to the C1 code point of the same number.
constexpr char16_t kCp1252[32] = {0x20AC, 0x0081, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021,
                                  0x02C6, 0x2030, 0x0160, 0x2039, 0x0152, 0x008D, 0x017D, 0x008F,
                                  0x0090, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2013, 0x2014,
                                  0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0x009D, 0x017E, 0x0178};

uint8_t byte_at(std::span<const std::byte> b, std::size_t i) { return std::to_integer<uint8_t>(b[i]); }

bool is_utf8(std::span<const std::byte> b) {
  const std::string_view text(reinterpret_cast<const char*>(b.data()), b.size());
  for (std::size_t i = 0, n = 0; i < text.size(); i += n)
    if ((n = utf8_length(text, i)) == 0) return false;
  return true;
}

void put_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6)), out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xE0 | (c >> 12)), out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

}  // namespace

std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto b = static_cast<unsigned char>(text[i]);
  const std::size_t n = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(text[i + k]) >> 6) != 2) return 0;
  if (n == 2 && b < 0xc2) return 0;  // overlong
  return n;
}

TextEncoding readme_encoding(std::span<const std::byte> bytes) {
  if (is_utf8(bytes)) return TextEncoding::utf8;
  // Box drawing and blocks (CP437 0xB0..0xDF: the frames and logos of DOS readmes) against what
  // Windows text holds above ASCII: curly quotes, dashes and ellipses (0x85, 0x91..0x97) and
  // accented lower-case letters (0xE0..0xFF, Greek and maths in CP437).
  std::size_t dos = 0, windows = 0;
  for (const std::byte b : bytes) {
    const uint8_t c = std::to_integer<uint8_t>(b);
    if (c >= 0xB0 && c <= 0xDF) ++dos;
    if (c == 0x85 || (c >= 0x91 && c <= 0x97) || c >= 0xE0) ++windows;
  }
  return dos > windows ? TextEncoding::cp437 : TextEncoding::windows1252;
}

std::string readme_text(std::span<const std::byte> bytes) {
  const TextEncoding enc = readme_encoding(bytes);
  std::size_t i = 0;
  if (enc == TextEncoding::utf8 && bytes.size() >= 3 && byte_at(bytes, 0) == 0xEF && byte_at(bytes, 1) == 0xBB &&
      byte_at(bytes, 2) == 0xBF)
    i = 3;  // a byte order mark
  std::string out;
  out.reserve(bytes.size());
  for (; i < bytes.size(); ++i) {
    const uint8_t c = byte_at(bytes, i);
    if (c == 0x1A) break;  // DOS's end of file: what follows is not the text
    if (c == '\r') {
      if (i + 1 == bytes.size() || byte_at(bytes, i + 1) != '\n') out += '\n';  // CR alone: old Mac
      continue;
    }
    if (c < 0x80 || enc == TextEncoding::utf8)
      out += static_cast<char>(c);
    else if (enc == TextEncoding::cp437)
      put_utf8(out, kCp437[c - 0x80]);
    else
      put_utf8(out, c < 0xA0 ? kCp1252[c - 0x80] : char32_t{c});
  }
  return out;
}

}  // namespace md2
