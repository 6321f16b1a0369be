// PCX palettes as Quake 2 reads them (the last 768 bytes, marker or not), the fallback palette
// for a PCX with none, the built-in Quake 2 palette, and palette files. The corpus cases are
// skipped with a message when ../shared/corpus is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

const fs::path kDirty = kCorpus / "netpipe__dirtyquake2";

#define SKIP_WITHOUT_CORPUS()                        \
  if (!fs::exists(kDirty / "pics" / "colormap.pcx")) \
  GTEST_SKIP() << "../shared/corpus is absent: corpus palette tests skipped (" << kDirty << ")"

// A width x 3 image whose palette differs from every other palette in these tests, with a run,
// literals and indices >= 0xC0 (two bytes each); an odd width pads each scanline by a byte.
md2::IndexedImage small_image(uint32_t width = 6) {
  md2::IndexedImage img;
  img.width = width;
  img.height = 3;
  for (uint32_t i = 0; i < width * img.height; ++i)
    img.pixels.push_back(i < 4 ? 7 : static_cast<uint8_t>(i * 37 % 256));
  for (std::size_t i = 0; i < 256; ++i)
    img.palette[i] = {static_cast<uint8_t>(i), static_cast<uint8_t>(255 - i), static_cast<uint8_t>(i * 3)};
  return img;
}

md2::Palette grey_palette() {
  md2::Palette p{};
  for (std::size_t i = 0; i < 256; ++i)
    p[i] = {static_cast<uint8_t>(i), static_cast<uint8_t>(i), static_cast<uint8_t>(i)};
  return p;
}

md2::RgbaImage with_palette(md2::IndexedImage img, const md2::Palette& p) {
  img.palette = p;
  return md2::to_rgba(img);
}

const md2::Diagnostic* note(const md2::ImageResult& r, md2::Code c) {
  for (const md2::Diagnostic& d : r.notes)
    if (d.code == c) return &d;
  return nullptr;
}

md2::Palette last_768(const Bytes& b) {
  md2::Palette p{};
  for (std::size_t i = 0; i < 768; ++i) p[i / 3][i % 3] = static_cast<uint8_t>(b[b.size() - 768 + i]);
  return p;
}

}  // namespace

TEST(PcxPalette, MarkedPaletteDecodesWithNoNote) {
  const md2::IndexedImage img = small_image();
  const md2::ImageResult r = md2::decode_pcx(md2::encode_pcx(img));
  ASSERT_TRUE(r.image.has_value());
  EXPECT_EQ(*r.image, md2::to_rgba(img));
  EXPECT_TRUE(r.notes.empty());
  EXPECT_FALSE(r.used_fallback_palette);
}

TEST(PcxPalette, UnmarkedPaletteIsTheLast768BytesWithANote) {
  const md2::IndexedImage img = small_image();
  Bytes b = md2::encode_pcx(img);
  b[b.size() - 769] = std::byte{0x00};  // marker replaced: one stray byte, then the palette
  const md2::ImageResult r = md2::decode_pcx(b);
  ASSERT_TRUE(r.image.has_value());
  EXPECT_EQ(*r.image, md2::to_rgba(img));
  const md2::Diagnostic* n = note(r, md2::Code::IMAGE_PCX_PALETTE_UNMARKED);
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->offset, b.size() - 768);
  EXPECT_FALSE(r.used_fallback_palette);
  // Marker left out altogether (image data, then the palette), as the dirtyquake2 skins are.
  b.erase(b.end() - 769);
  const md2::ImageResult s = md2::decode_pcx(b);
  ASSERT_TRUE(s.image.has_value());
  EXPECT_EQ(*s.image, md2::to_rgba(img));
  EXPECT_NE(note(s, md2::Code::IMAGE_PCX_PALETTE_UNMARKED), nullptr);
}

// With no marker, the last pixel byte can be 12 (0x0C) and so sit where a marker would: it is
// image data, and the palette after it is still found.
TEST(PcxPalette, LastPixelTwelveWhereAMarkerWouldBe) {
  md2::IndexedImage img = small_image();
  img.pixels.back() = 12;
  Bytes b = md2::encode_pcx(img);
  ASSERT_EQ(b[b.size() - 770], std::byte{12});
  b.erase(b.end() - 769);
  ASSERT_EQ(b[b.size() - 769], std::byte{0x0C});
  const md2::ImageResult r = md2::decode_pcx(b);
  ASSERT_TRUE(r.image.has_value());
  EXPECT_EQ(*r.image, md2::to_rgba(img));
  EXPECT_NE(note(r, md2::Code::IMAGE_PCX_PALETTE_UNMARKED), nullptr);
}

TEST(PcxPalette, NoPaletteDecodesOnlyWithAFallback) {
  const md2::IndexedImage img = small_image();
  const Bytes full = md2::encode_pcx(img);
  for (std::size_t cut : {769u, 768u, 700u}) {  // marker and palette; palette; most of it
    SCOPED_TRACE(cut);
    const Bytes b(full.begin(), full.end() - static_cast<std::ptrdiff_t>(cut));
    const md2::ImageResult none = md2::decode_pcx(b);
    ASSERT_TRUE(none.error.has_value());
    EXPECT_EQ(none.error->code, md2::Code::IMAGE_PCX_NO_PALETTE);
    EXPECT_EQ(none.error->offset, full.size() - 769);  // where the image data ends
    const md2::Palette grey = grey_palette();
    const md2::ImageResult r = md2::decode_pcx(b, &grey);
    ASSERT_TRUE(r.image.has_value());
    EXPECT_EQ(*r.image, with_palette(img, grey));
    EXPECT_TRUE(r.used_fallback_palette);
    EXPECT_TRUE(r.notes.empty());
    const md2::ImageResult q = md2::decode_image(b, &md2::quake2_palette());
    ASSERT_TRUE(q.image.has_value());
    EXPECT_EQ(*q.image, with_palette(img, md2::quake2_palette()));
    EXPECT_TRUE(q.used_fallback_palette);
  }
}

// A file with its own palette decodes the same with a fallback given: it is not used.
TEST(PcxPalette, FallbackIsIgnoredWhenThePcxHasAPalette) {
  const md2::IndexedImage img = small_image();
  const md2::Palette grey = grey_palette();
  const md2::ImageResult r = md2::decode_image(md2::encode_pcx(img), &grey);
  ASSERT_TRUE(r.image.has_value());
  EXPECT_EQ(*r.image, md2::to_rgba(img));
  EXPECT_FALSE(r.used_fallback_palette);
}

// With the marker in place, pixel data that runs short is truncated: the decoder does not go on
// into the palette's bytes (which here would complete the image and leave it palette-less).
TEST(PcxPalette, TruncatedPixelDataBeforeAMarkedPalette) {
  const md2::IndexedImage img = small_image();
  const Bytes full = md2::encode_pcx(img);
  const std::size_t data = full.size() - 128 - 769;
  Bytes b(full.begin(), full.begin() + 128 + static_cast<std::ptrdiff_t>(data - 2));
  b.insert(b.end(), full.end() - 769, full.end());
  const md2::Palette grey = grey_palette();
  const md2::ImageResult r = md2::decode_pcx(b, &grey);
  ASSERT_TRUE(r.error.has_value());
  EXPECT_EQ(r.error->code, md2::Code::IMAGE_PCX_TRUNCATED);
  EXPECT_EQ(r.error->offset, b.size() - 769);
  EXPECT_EQ(r.error->args, std::vector<std::string>{"2"});
}

// With no palette at all, the data may run to the end of the file, and running out is reported
// there.
TEST(PcxPalette, TruncatedPixelDataWithNoPalette) {
  const Bytes full = md2::encode_pcx(small_image());
  const Bytes b(full.begin(), full.begin() + 128 + 3);
  const md2::Palette grey = grey_palette();
  const md2::ImageResult r = md2::decode_pcx(b, &grey);
  ASSERT_TRUE(r.error.has_value());
  EXPECT_EQ(r.error->code, md2::Code::IMAGE_PCX_TRUNCATED);
  EXPECT_EQ(r.error->offset, b.size());
}

// A header that claims 16384 x 16384 over a few bytes of data fails as truncated (and the
// decoder sizes nothing by the claim before the data could fill it).
TEST(PcxPalette, HugeHeaderOverLittleData) {
  Bytes b = md2::encode_pcx(small_image());
  put_u16(b, 8, 16383);
  put_u16(b, 10, 16383);
  put_u16(b, 66, 16384);
  const md2::Palette grey = grey_palette();
  const md2::ImageResult r = md2::decode_pcx(b, &grey);
  ASSERT_TRUE(r.error.has_value());
  EXPECT_EQ(r.error->code, md2::Code::IMAGE_PCX_TRUNCATED);
}

TEST(PcxPalette, EveryPrefixGivesAnImageOrAnError) {
  const md2::Palette grey = grey_palette();
  for (uint32_t width : {6u, 5u}) {  // 5: each scanline has a padding byte
    Bytes marked = md2::encode_pcx(small_image(width));
    Bytes unmarked = marked;
    unmarked.erase(unmarked.end() - 769);
    for (const Bytes* full : {&marked, &unmarked})
      for (std::size_t n = 0; n <= full->size(); ++n) {
        const std::span<const std::byte> prefix(full->data(), n);
        for (const md2::Palette* fallback : {static_cast<const md2::Palette*>(nullptr), &grey}) {
          const md2::ImageResult r = md2::decode_pcx(prefix, fallback);
          ASSERT_NE(r.image.has_value(), r.error.has_value()) << n;
          if (r.error) {
            EXPECT_LE(r.error->offset, n);
            continue;
          }
          EXPECT_EQ(r.image->width, width);
          EXPECT_EQ(r.image->pixels.size(), std::size_t{width} * 3 * 4);
          EXPECT_TRUE(r.used_fallback_palette || n >= 128 + 768) << n;
        }
      }
  }
}

TEST(PaletteBuiltIn, IsTheQuake2Palette) {
  const md2::Palette& p = md2::quake2_palette();
  EXPECT_EQ(p[0], (std::array<uint8_t, 3>{0, 0, 0}));
  EXPECT_EQ(p[1], (std::array<uint8_t, 3>{15, 15, 15}));
  EXPECT_EQ(p[2], (std::array<uint8_t, 3>{31, 31, 31}));
  EXPECT_EQ(p[3], (std::array<uint8_t, 3>{47, 47, 47}));
  EXPECT_EQ(p[208], (std::array<uint8_t, 3>{0, 255, 0}));
  EXPECT_EQ(p[255], (std::array<uint8_t, 3>{159, 91, 83}));
}

TEST(PaletteParse, Raw768Bytes) {
  Bytes b(768);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::byte>(i * 7);
  b[0] = std::byte{0x0A};  // still raw: the size decides
  const md2::PaletteResult r = md2::parse_palette(b);
  ASSERT_TRUE(r.palette.has_value());
  EXPECT_FALSE(r.error.has_value());
  EXPECT_EQ(*r.palette, last_768(b));
}

TEST(PaletteParse, PcxIsItsLast768Bytes) {
  const md2::IndexedImage img = small_image();
  Bytes b = md2::encode_pcx(img);
  md2::PaletteResult r = md2::parse_palette(b);
  ASSERT_TRUE(r.palette.has_value());
  EXPECT_EQ(*r.palette, img.palette);
  b.erase(b.end() - 769);  // no marker: read all the same, as the engine reads colormap.pcx
  r = md2::parse_palette(b);
  ASSERT_TRUE(r.palette.has_value());
  EXPECT_EQ(*r.palette, img.palette);
}

TEST(PaletteParse, OtherSizesAreRefused) {
  const auto refused = [](const Bytes& b, const std::string& why) {
    const md2::PaletteResult r = md2::parse_palette(b);
    ASSERT_TRUE(r.error.has_value());
    EXPECT_FALSE(r.palette.has_value());
    EXPECT_EQ(r.error->code, md2::Code::PALETTE_BAD);
    EXPECT_EQ(r.error->severity, md2::Severity::error);
    EXPECT_EQ(r.error->offset, 0u);
    ASSERT_EQ(r.error->args.size(), 1u);
    EXPECT_NE(r.error->args[0].find(why), std::string::npos) << r.error->args[0];
  };
  refused(Bytes{}, "0 bytes");
  refused(Bytes(767), "767 bytes");
  refused(Bytes(1000), "1000 bytes");
  Bytes short_pcx(896);
  short_pcx[0] = std::byte{0x0A};
  refused(short_pcx, "PCX of 896 bytes");
}

TEST(CorpusPalette, BuiltInEqualsTheColormap) {
  SKIP_WITHOUT_CORPUS();
  const Bytes b = read_bytes(kDirty / "pics" / "colormap.pcx");
  const md2::PaletteResult r = md2::parse_palette(b);
  ASSERT_TRUE(r.palette.has_value());
  EXPECT_EQ(*r.palette, md2::quake2_palette());
  const md2::ImageResult img = md2::decode_pcx(b);
  ASSERT_TRUE(img.image.has_value());
  EXPECT_TRUE(img.notes.empty());  // colormap.pcx has its marker
}

// The dirtyquake2 skins end their image data and then the palette, with no 0x0C between: each
// decodes with its own palette and a note. Cut to their image data, they decode only with a
// fallback; a grey ramp as the fallback gives back the indices, which check the colours.
TEST(CorpusPalette, UnmarkedSkinsDecodeWithTheirOwnPalette) {
  SKIP_WITHOUT_CORPUS();
  const md2::Palette colormap = last_768(read_bytes(kDirty / "pics" / "colormap.pcx"));
  const md2::Palette grey = grey_palette();
  const std::vector<fs::path> skins = {"models/items/ammo/bullets/mgclip/skin.pcx",
                                       "models/items/ammo/bullets/mgclip/skin2.pcx",
                                       "models/lag/blood/fire.pcx",
                                       "models/lag/blood/green.pcx",
                                       "models/lag/blood/lavender.pcx",
                                       "models/lag/blood/red.pcx",
                                       "models/lag/blood/yellow.pcx"};
  for (const fs::path& skin : skins) {
    SCOPED_TRACE(skin.string());
    const Bytes b = read_bytes(kDirty / skin);
    const md2::Palette own = last_768(b);
    const md2::ImageResult r = md2::decode_pcx(b);
    ASSERT_TRUE(r.image.has_value()) << (r.error ? md2::code_info(r.error->code).name : "");
    const bool marked = b[b.size() - 769] == std::byte{0x0C};
    EXPECT_EQ(note(r, md2::Code::IMAGE_PCX_PALETTE_UNMARKED) != nullptr, !marked);

    const Bytes cut(b.begin(), b.end() - 768);
    ASSERT_EQ(md2::decode_pcx(cut).error->code, md2::Code::IMAGE_PCX_NO_PALETTE);
    const md2::ImageResult indices = md2::decode_pcx(cut, &grey);
    ASSERT_TRUE(indices.image.has_value());
    EXPECT_TRUE(indices.used_fallback_palette);
    for (std::size_t p = 0; p < r.image->pixels.size() / 4; ++p) {
      const auto& c = own[indices.image->pixels[4 * p]];
      ASSERT_EQ(r.image->pixels[4 * p], c[0]) << p;
      ASSERT_EQ(r.image->pixels[4 * p + 1], c[1]) << p;
      ASSERT_EQ(r.image->pixels[4 * p + 2], c[2]) << p;
    }
    const md2::ImageResult with_colormap = md2::decode_pcx(cut, &colormap);
    ASSERT_TRUE(with_colormap.image.has_value());
    EXPECT_EQ(*with_colormap.image == *r.image, own == colormap);
  }
}
