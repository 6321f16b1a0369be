// Player folders as they ship (issue 27): id's own hold a_grenades.md2 beside tris.md2, weapon.md2
// and the w_*.md2 VWeps; downloaded ones add stray copies ("tris (1).md2"), screenshots, readmes
// and one skin in two formats. The folder is one input, its variants are exactly its skins, and
// notes say what was left out and why.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stb_image_write.h>

#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

md2::RgbaImage solid(uint32_t w, uint32_t h, std::array<uint8_t, 3> rgb) {
  md2::RgbaImage img;
  img.width = w;
  img.height = h;
  img.pixels.resize(std::size_t{w} * h * 4);
  for (std::size_t i = 0; i < img.pixels.size(); i += 4)
    img.pixels[i] = rgb[0], img.pixels[i + 1] = rgb[1], img.pixels[i + 2] = rgb[2], img.pixels[i + 3] = 255;
  return img;
}

Bytes jpeg(const md2::RgbaImage& img) {
  Bytes out;
  const auto append = [](void* ctx, void* data, int size) {
    auto* b = static_cast<Bytes*>(ctx);
    const auto* p = static_cast<const std::byte*>(data);
    b->insert(b->end(), p, p + size);
  };
  stbi_write_jpg_to_func(append, &out, static_cast<int>(img.width), static_cast<int>(img.height), 4, img.pixels.data(),
                         95);
  return out;
}

Bytes pcx_of(uint32_t w, uint32_t h, uint8_t index) {
  md2::IndexedImage img;
  img.width = w;
  img.height = h;
  img.pixels.assign(std::size_t{w} * h, index);
  img.palette = md2::quake2_palette();
  return md2::encode_pcx(img);
}

// players/male/ as id ships it (tris, weapon, w_railgun, a_grenades, skins and icons), with what
// a downloaded folder adds: a stray copy, a 512x858 screenshot, Yohko.pcx + yohko.jpg and a readme.
fs::path write_shipped_player(const fs::path& root) {
  const md2::Sample s = md2::make_sample();
  const fs::path dir = root / "players" / "male";
  fs::create_directories(dir);
  md2::Model body = s.model;
  body.skins = {"players/male/grunt.pcx"};
  const auto sw = static_cast<uint32_t>(body.skinwidth), sh = static_cast<uint32_t>(body.skinheight);
  write_bytes(dir / "tris.md2", md2::encode(body));
  write_bytes(dir / "tris (1).md2", md2::encode(body));
  for (const char* part : {"weapon.md2", "w_railgun.md2", "a_grenades.md2"})
    write_bytes(dir / part, md2::encode(s.weapon));
  write_bytes(dir / "grunt.pcx", pcx_of(sw, sh, 200));
  write_bytes(dir / "Yohko.pcx", pcx_of(sw, sh, 100));
  write_bytes(dir / "yohko.jpg", jpeg(solid(2 * sw, 2 * sh, {40, 200, 40})));
  write_bytes(dir / "male-9.jpg", jpeg(solid(512, 858, {10, 10, 10})));
  write_bytes(dir / "grunt_i.pcx", pcx_of(32, 32, 200));
  write_bytes(dir / "yohko_i.pcx", pcx_of(32, 32, 100));
  write_bytes(dir / "weapon.pcx", pcx_of(sw, sh, 50));
  std::ofstream(dir / "readme.txt") << "Male player for Quake 2\n";
  return dir;
}

std::vector<std::string> variants(const Gltf& g) {
  std::vector<std::string> out;
  for (const auto& v : g.j["extensions"]["KHR_materials_variants"]["variants"]) out.push_back(v["name"]);
  return out;
}

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

}  // namespace

TEST(PlayerFolders, AShippedFolderConvertsAsOneInputWhoseVariantsAreItsSkins) {
  const fs::path root = temp_dir(), dir = write_shipped_player(root);
  const CliResult r = run_cli({"convert", dir.string(), "-o", (root / "male.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(root / "male.glb"));
  // The skin the MD2 names first, then the others; yohko once, from the jpg the ports show.
  EXPECT_EQ(variants(g), (std::vector<std::string>{"grunt", "yohko"})) << r.err;
  EXPECT_EQ(g.j["nodes"].size(), 2u) << "body and weapon";
  EXPECT_TRUE(has(r.err, "tris (1).md2: note[PLAYER_MODEL_SKIPPED]")) << r.err;
  EXPECT_TRUE(has(r.err, "male-9.jpg: note[PLAYER_IMAGE_SKIPPED]: 512x858 is not the shape")) << r.err;
  EXPECT_TRUE(has(r.err,
                  "Yohko.pcx: note[PLAYER_IMAGE_SKIPPED]: another file of the skin Yohko: the source ports "
                  "show yohko.jpg"))
      << r.err;
  EXPECT_FALSE(has(r.err, "a_grenades.md2: note")) << "an attachment is the player's: " << r.err;
  EXPECT_FALSE(has(r.err, "readme")) << r.err;
  // -q: the notes are not printed.
  const CliResult quiet = run_cli({"convert", "-q", dir.string(), "-o", (root / "q.glb").string()});
  EXPECT_EQ(quiet.code, 0);
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
}

// Issue 39's yohko: the skin's stem holds Yohko.pcx (the skin's shape) and yohko.jpg, a 270x350
// portrait that the ports' order puts first. The picture must not take the skin's place and then
// be dropped as a picture: the variant is the PCX, and both notes say so.
TEST(PlayerFolders, APictureNamedLikeASkinDoesNotDisplaceIt) {
  const fs::path root = temp_dir(), dir = write_shipped_player(root);
  write_bytes(dir / "yohko.jpg", jpeg(solid(270, 350, {40, 200, 40})));
  const CliResult r = run_cli({"convert", dir.string(), "-o", (root / "male.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(root / "male.glb"));
  EXPECT_EQ(variants(g), (std::vector<std::string>{"grunt", "yohko"})) << r.err;
  const md2::Model body = *md2::decode(read_bytes(dir / "tris.md2")).model;
  const auto sw = static_cast<uint32_t>(body.skinwidth), sh = static_cast<uint32_t>(body.skinheight);
  const std::vector<uint8_t> pcx_colour = md2::decode_image(pcx_of(sw, sh, 100)).image->pixels;
  bool pcx_found = false, jpg_found = false;
  for (const auto& img : g.j["images"]) {
    const auto& view = g.j["bufferViews"][img["bufferView"].get<int>()];
    const std::byte* at = g.view_data(img["bufferView"], 0);
    const md2::ImageResult d = md2::decode_image({at, view["byteLength"].get<std::size_t>()});
    ASSERT_TRUE(d.image);
    pcx_found |=
        d.image->width == sw && std::equal(pcx_colour.begin(), pcx_colour.begin() + 4, d.image->pixels.begin());
    jpg_found |= d.image->width == 270;
  }
  EXPECT_TRUE(pcx_found) << "the yohko variant is Yohko.pcx";
  EXPECT_FALSE(jpg_found) << "the picture is no variant";
  EXPECT_TRUE(has(r.err, "yohko.jpg: note[PLAYER_IMAGE_SKIPPED]: 270x350 is not the shape of the model's " +
                             std::to_string(sw) + "x" + std::to_string(sh) +
                             " skin: a picture named like the skin yohko, whose skin is Yohko.pcx"))
      << r.err;
  EXPECT_FALSE(has(r.err, "the source ports show yohko.jpg")) << r.err;
  EXPECT_FALSE(has(r.err, "Yohko.pcx: note")) << "the skin itself gets no note: " << r.err;
}

TEST(PlayerFolders, EveryCommandTakesTheFolderAsOneInput) {
  const fs::path root = temp_dir(), dir = write_shipped_player(root);
  const CliResult info = run_cli({"info", "--json", dir.string()});
  ASSERT_EQ(info.code, 0) << info.err;
  std::istringstream lines(info.out);
  std::string first, last;
  std::getline(lines, first);
  for (std::string l; std::getline(lines, l);) last = l;
  EXPECT_EQ(nlohmann::json::parse(last)["summary"]["inputs"], 1) << info.out;
  const CliResult bake = run_cli({"bake-frames", dir.string(), "--clip", "run", "-o", (root / "bake.md2").string()});
  EXPECT_EQ(bake.code, 0) << bake.err;
  EXPECT_TRUE(fs::exists(root / "bake.md2"));
}

// Render* tests load Mesa in-process (the sanitizer run checks them without leak checking).
TEST(RenderPlayerFolders, RenderThumbnailTakesTheFolderAsOneInput) {
  const fs::path root = temp_dir(), dir = write_shipped_player(root);
  const CliResult render = run_cli({"render-thumbnail", dir.string(), "--size", "32", "-o", (root / "t.png").string()});
  if (render.code == 3) GTEST_SKIP() << "no OpenGL context: " << render.err;
  EXPECT_EQ(render.code, 0) << render.err;
  EXPECT_TRUE(fs::exists(root / "t.png"));
}

TEST(PlayerFolders, ABatchConvertsTheFolderOnceAndAStrayOnlyWhenNamed) {
  const fs::path root = temp_dir();
  write_shipped_player(root / "baseq2");
  const CliResult r = run_cli({"convert", "-r", (root / "baseq2").string(), "--out-dir", (root / "out").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> outputs;
  for (const auto& e : fs::recursive_directory_iterator(root / "out"))
    if (e.is_regular_file()) outputs.push_back(fs::relative(e.path(), root / "out").generic_string());
  EXPECT_EQ(outputs, (std::vector<std::string>{"players/male/tris.glb"}));
  const fs::path stray = root / "baseq2/players/male/tris (1).md2";
  const CliResult named = run_cli({"convert", stray.string(), "-o", (root / "stray.glb").string()});
  EXPECT_EQ(named.code, 0) << named.err;
  EXPECT_TRUE(fs::exists(root / "stray.glb"));
}

TEST(PlayerFolders, TheWeaponFlagPicksAnAttachment) {
  const fs::path root = temp_dir(), dir = write_shipped_player(root);
  const CliResult r = run_cli({"convert", dir.string(), "--weapon", "a_grenades", "-o", (root / "g.glb").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  const CliResult bad = run_cli({"convert", dir.string(), "--weapon", "nosuch", "-o", (root / "n.glb").string()});
  EXPECT_EQ(bad.code, 1);
  EXPECT_TRUE(has(bad.err, "a_grenades")) << bad.err;
}

// Each cell of the variants sheet carries its variant's name: the label's pixels are what
// draw_label draws for that name, and differ from the other name's.
TEST(RenderPlayerFolders, TheVariantsSheetLabelsEachCellWithItsName) {
  const fs::path root = temp_dir(), dir = write_shipped_player(root);
  const CliResult r = run_cli(
      {"render-thumbnail", dir.string(), "--sheet", "--variants", "--size", "96", "-o", (root / "sheet.png").string()});
  if (r.code == 3) GTEST_SKIP() << "no OpenGL context: " << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::RgbaImage sheet = *md2::decode_image(read_bytes(root / "sheet.png")).image;
  ASSERT_EQ(sheet.width, 192u);  // two variants side by side
  const auto label_matches = [&](uint32_t cell_x, const std::string& name) {
    md2::RgbaImage ref;
    ref.width = ref.height = 96;
    ref.pixels.assign(96 * 96 * 4, 0);
    md2::draw_label(ref, 0, 0, name);
    std::size_t ink = 0;
    for (uint32_t y = 0; y < 96; ++y)
      for (uint32_t x = 0; x < 96; ++x) {
        const std::size_t i = (std::size_t{y} * 96 + x) * 4;
        if (ref.pixels[i + 3] == 0) continue;  // outside the label
        const std::size_t j = (std::size_t{y + 2} * sheet.width + cell_x + 2 + x) * 4;
        // The sheet is written as PNG with alpha: compare the colour where the label is opaque ink.
        if (ref.pixels[i] == 255) {
          ++ink;
          if (sheet.pixels[j] != 255 || sheet.pixels[j + 1] != 255 || sheet.pixels[j + 2] != 255) return false;
        } else if (sheet.pixels[j] > 40) {
          return false;  // the box is dark
        }
      }
    return ink > 20;
  };
  EXPECT_TRUE(label_matches(0, "grunt"));
  EXPECT_TRUE(label_matches(96, "yohko"));
  EXPECT_FALSE(label_matches(0, "yohko")) << "the labels are the names, not one picture";
}

// info of a player folder judges the body as the engines draw a player, with a skin of its
// folder, so no skins of its own is no fault; the same bytes alone draw nothing in the
// software renderers. The weapon is judged by its own skins.
TEST(PlayerFolders, InfoJudgesTheBodyAsAPlayerAndTheWeaponByItsOwnSkins) {
  const fs::path root = temp_dir(), dir = write_shipped_player(root);
  md2::Model bare = md2::make_sample().model;
  bare.skins.clear();
  write_bytes(dir / "tris.md2", md2::encode(bare));
  write_bytes(dir / "weapon.md2", md2::encode(bare));
  write_bytes(root / "alone.md2", md2::encode(bare));
  const auto outcomes = [](const nlohmann::json& engines) {
    std::vector<std::string> out;
    for (const auto& e : engines) out.push_back(e["engine"].get<std::string>() + "=" + e["outcome"].get<std::string>());
    return out;
  };
  const CliResult player = run_cli({"info", "--json", dir.string()});
  ASSERT_EQ(player.code, 0) << player.err;
  const nlohmann::json j = nlohmann::json::parse(player.out.substr(0, player.out.find('\n')));  // then the summary
  for (const std::string& o : outcomes(j["engines"])) EXPECT_TRUE(o.ends_with("=loads")) << o;
  ASSERT_FALSE(j["player"]["parts"].empty()) << j.dump(1);
  const nlohmann::json& weapon = j["player"]["parts"][0];
  EXPECT_TRUE(weapon["file"].get<std::string>().ends_with("weapon.md2"));
  const std::vector<std::string> w = outcomes(weapon["engines"]);
  EXPECT_EQ(std::count(w.begin(), w.end(), "quake2=draws_nothing"), 1) << ::testing::PrintToString(w);
  const CliResult alone = run_cli({"info", "--json", (root / "alone.md2").string()});
  const std::vector<std::string> a = outcomes(nlohmann::json::parse(alone.out)["engines"]);
  EXPECT_EQ(std::count(a.begin(), a.end(), "quake2=draws_nothing"), 1) << ::testing::PrintToString(a);
}
