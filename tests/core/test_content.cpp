// The pure rules of Quake 2 content (md2/content.hpp): names, player folders, where a skin is
// looked for, which images are skins, and how a game folder's PAKs resolve a name. No file is
// touched: each case hands the functions names, sizes and parsed PAK directories, and checks the
// indices, names and orders they give back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "md2/content.hpp"
#include "md2/core.hpp"

namespace {

using Names = std::vector<std::string>;
using Indices = std::vector<uint32_t>;

// ---------------------------------------------------------------------------------------------
// PAK directories, built through the library's own parser so that `by_name` is filled exactly as
// a real archive's is (PakIndex::find searches it, not `entries`).

void put_le32(std::vector<std::byte>& out, std::size_t at, uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) out[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xff);
}

// A directory of `names`, each entry 1 byte long at offset 12 + its index, in a file large enough.
md2::PakIndex pak_of(const Names& names) {
  std::vector<std::byte> dir(names.size() * md2::kPakRecordSize);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::size_t at = i * md2::kPakRecordSize;
    std::memcpy(dir.data() + at, names[i].data(), std::min(names[i].size(), md2::kPakNameSize - 1));
    put_le32(dir, at + md2::kPakNameSize, static_cast<uint32_t>(md2::kPakHeaderSize + i));
    put_le32(dir, at + md2::kPakNameSize + 4, 1);
  }
  const md2::PakDirectory where{md2::kPakHeaderSize + 64, dir.size()};
  md2::PakIndex pak = md2::parse_pak_directory(dir, where, where.offset + where.length);
  EXPECT_EQ(pak.entries.size(), names.size()) << "a test archive lost an entry; its names must be safe and unique";
  return pak;
}

// The player folder of the brief's example, as md2tool lists it (sorted, then a stray Male.png).
const Names kPlayerFolder = {"a_grenades.md2", "ctf_b.pcx",     "ctf_r.pcx",  "male.pcx",   "male_i.pcx", "tris.md2",
                             "w_railgun.md2",  "w_railgun.pcx", "weapon.md2", "weapon.pcx", "Male.png"};

// ---------------------------------------------------------------------------------------------
// Names.

// The engine folds only A-Z: a UTF-8 or Latin-1 byte must survive, whatever the C locale says.
TEST(Content, AsciiLowerLeavesNonAsciiBytesAlone) {
  EXPECT_EQ(md2::ascii_lower("A\xC4Z\xC3\x9C-Skin.PCX"), "a\xC4z\xC3\x9C-skin.pcx");
  EXPECT_EQ(md2::ascii_lower("\xFF\x80@[`{"), "\xFF\x80@[`{");
}

TEST(Content, GamePathTurnsBackslashesIntoSlashes) {
  EXPECT_EQ(md2::game_path("players\\doom\\doom.pcx"), "players/doom/doom.pcx");
  EXPECT_EQ(md2::game_path("models/monsters/tank/skin.pcx"), "models/monsters/tank/skin.pcx");
}

TEST(Content, PathFilenameAndStemOfADottedName) {
  EXPECT_EQ(md2::path_filename("a/b.c.pcx"), "b.c.pcx");
  EXPECT_EQ(md2::path_stem("a/b.c.pcx"), "b.c");
}

// Like std::filesystem: a name's leading dot starts no extension, so ".pcx" is all stem.
TEST(Content, PathStemKeepsALeadingDot) {
  EXPECT_EQ(md2::path_filename(".pcx"), ".pcx");
  EXPECT_EQ(md2::path_stem(".pcx"), ".pcx");
  EXPECT_EQ(md2::path_stem("players/male/.pcx"), ".pcx");
}

TEST(Content, PathStemOfDotDotIsDotDot) {
  EXPECT_EQ(md2::path_filename(".."), "..");
  EXPECT_EQ(md2::path_stem(".."), "..");
  EXPECT_EQ(md2::path_stem("a/.."), "..");
}

TEST(Content, PathFilenameAfterATrailingSlashIsEmpty) {
  EXPECT_EQ(md2::path_filename("a/b/"), "");
  EXPECT_EQ(md2::path_stem("a/b/"), "");
}

// The header promises std::filesystem's split. Listed file names and skin names meet through
// these stems, so they are checked against the real thing on the names where splits go wrong.
TEST(Content, PathStemAgreesWithFilesystemStem) {
  const Names tricky = {"a/b.c.pcx", ".pcx",     "..",       ".",        "a/",        "a/b/",
                        "",          "skin",     "skin.",    "..pcx",    "...",       "a/.hide",
                        "a/..",      "a/.",      "x.tar.gz", "/",        "a//b.pcx",  "p/m/g.PCX",
                        "a.b/c",     "a.b/.c.d", ".a.",      "/abs.pcx", "a/b/c/d.e", "trailing.pcx/"};
  for (const std::string& name : tricky) {
    const std::filesystem::path p(name);
    EXPECT_EQ(md2::path_stem(name), p.stem().string()) << '"' << name << '"';
    EXPECT_EQ(md2::path_filename(name), p.filename().string()) << '"' << name << '"';
  }
}

// ---------------------------------------------------------------------------------------------
// Image formats.

TEST(Content, ImageRankPutsPcxFirstInAnyCase) {
  EXPECT_EQ(md2::image_rank("skin.pcx"), 0u);
  EXPECT_EQ(md2::image_rank("skin.PCX"), 0u);
  EXPECT_EQ(md2::image_rank("players/male/Skin.Pcx"), 0u);
}

TEST(Content, ImageRankOrdersPngSecondAndHdrLast) {
  EXPECT_EQ(md2::image_rank("skin.png"), 1u);
  EXPECT_EQ(md2::image_rank("skin.HDR"), md2::kSkinImageExtensions.size() - 1);
  EXPECT_LT(md2::image_rank("skin.tga"), md2::image_rank("skin.bmp"));
}

TEST(Content, OtherFilesAreNotImages) {
  EXPECT_EQ(md2::image_rank("readme.txt"), md2::kSkinImageExtensions.size());
  EXPECT_FALSE(md2::is_image_name("readme.txt"));
  EXPECT_FALSE(md2::is_image_name("tris.md2"));
  EXPECT_FALSE(md2::is_image_name("skin"));
  EXPECT_TRUE(md2::is_image_name("skin.webp"));
}

// ".pcx" alone has no extension (see PathStemKeepsALeadingDot), and a dotted folder lends none.
TEST(Content, ImageRankLooksOnlyAtTheFilenamesExtension) {
  EXPECT_FALSE(md2::is_image_name(".pcx"));
  EXPECT_FALSE(md2::is_image_name("skins.pcx/readme"));
  EXPECT_TRUE(md2::is_image_name("skins.d/skin.pcx"));
}

// q2pro's r_texture_formats loads png, jpg, tga replacements before the .pcx; the rest after.
TEST(Content, SkinFormatRankFollowsTheSourcePortsReplacementOrder) {
  const Names order = {"s.png", "s.jpg", "s.jpeg", "s.tga", "s.pcx", "s.bmp", "s.tif", "s.hdr", "s.txt"};
  for (std::size_t i = 1; i < order.size(); ++i)
    EXPECT_LT(md2::skin_format_rank(order[i - 1]), md2::skin_format_rank(order[i])) << order[i - 1] << " " << order[i];
  EXPECT_EQ(md2::skin_format_rank("S.PNG"), md2::skin_format_rank("s.png"));
}

// ---------------------------------------------------------------------------------------------
// Player folders.

TEST(Content, PlayerPartsAreWeaponVwepsAndAttachments) {
  EXPECT_TRUE(md2::is_player_part("weapon.md2"));
  EXPECT_TRUE(md2::is_player_part("W_Railgun.MD2"));
  EXPECT_TRUE(md2::is_player_part("a_grenades.md2"));
  EXPECT_FALSE(md2::is_player_part("tris.md2"));
  EXPECT_FALSE(md2::is_player_part("w_railgun.pcx"));
  EXPECT_FALSE(md2::is_player_part("railgun.md2"));
}

TEST(Content, PlayerFilesFindWeaponVwepsAndIcons) {
  const auto p = md2::player_files(kPlayerFolder, "tris.md2", true);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->weapon, 8u);
  EXPECT_EQ(p->vweps, (Indices{0, 6}));
  EXPECT_EQ(p->icons, (Indices{4}));
}

// A VWep's own image belongs to that weapon, weapon.pcx to weapon.md2; neither is a player skin.
TEST(Content, PlayerFilesSetWeaponImagesApart) {
  const auto p = md2::player_files(kPlayerFolder, "tris.md2", true);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->weapon_skin, 9u);
  EXPECT_EQ(p->vwep_skins, (Indices{7}));
}

// Male.png replaces male.pcx, as the source ports load it first; male.pcx is kept aside, and the
// png takes the pcx's place in the listing order.
TEST(Content, PlayerFilesKeepOneSkinPerStem) {
  const auto p = md2::player_files(kPlayerFolder, "tris.md2", true);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->skins, (Indices{1, 2, 10}));
  EXPECT_EQ(p->left_out, (Indices{3}));
}

TEST(Content, PlayerFilesNeedATrisBody) {
  EXPECT_FALSE(md2::player_files(kPlayerFolder, "weapon.md2", true).has_value());
  EXPECT_FALSE(md2::player_files(kPlayerFolder, "w_railgun.md2", true).has_value());
  EXPECT_TRUE(md2::player_files(kPlayerFolder, "TRIS.MD2", true).has_value());
}

// A monster's tris.md2 (models/monsters/tank/) is no player: nothing marks it as one.
TEST(Content, PlayerFilesOutsidePlayersNeedAWeaponOrAnIcon) {
  const Names monster = {"pain.pcx", "skin.pcx", "tris.md2"};
  EXPECT_FALSE(md2::player_files(monster, "tris.md2", false).has_value());
  const auto in_players = md2::player_files(monster, "tris.md2", true);
  ASSERT_TRUE(in_players.has_value());
  EXPECT_EQ(in_players->skins, (Indices{0, 1}));
}

TEST(Content, PlayerFilesOutsidePlayersAcceptAWeaponOrAnIcon) {
  const Names with_weapon = {"skin.pcx", "tris.md2", "weapon.md2"};
  const Names with_icon = {"skin.pcx", "skin_i.pcx", "tris.md2"};
  EXPECT_TRUE(md2::player_files(with_weapon, "tris.md2", false).has_value());
  const auto p = md2::player_files(with_icon, "tris.md2", false);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->icons, (Indices{1}));
}

// weapon.* is ranked by image_rank (pcx first), unlike the player's skins.
TEST(Content, PlayerFilesPreferWeaponPcxOverPng) {
  const Names files = {"tris.md2", "weapon.md2", "weapon.png", "weapon.pcx"};
  const auto p = md2::player_files(files, "tris.md2", true);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->weapon_skin, 3u);
  const Names reversed = {"tris.md2", "weapon.md2", "weapon.pcx", "weapon.png"};
  EXPECT_EQ(md2::player_files(reversed, "tris.md2", true)->weapon_skin, 2u);
}

// ---------------------------------------------------------------------------------------------
// A player's skin order.

const Names kSkins = {"ctf_b.pcx", "ctf_r.pcx", "grunt.pcx", "male.png"};

TEST(Content, PlayerSkinOrderPutsTheMd2sSkinFirst) {
  const Names md2_names = {"", "players/male/grunt.pcx", "players/male/ctf_r.pcx"};
  EXPECT_EQ(md2::player_skin_order(kSkins, md2_names, "male"), (Indices{2, 0, 1, 3}));
}

TEST(Content, PlayerSkinOrderReadsBackslashedMd2Names) {
  const Names md2_names = {"players\\male\\GRUNT.pcx"};
  EXPECT_EQ(md2::player_skin_order(kSkins, md2_names, "male"), (Indices{2, 0, 1, 3}));
}

TEST(Content, PlayerSkinOrderFallsBackToTheFolderName) {
  EXPECT_EQ(md2::player_skin_order(kSkins, {}, "Male"), (Indices{3, 0, 1, 2}));
  const Names unnamed = {"", ""};
  EXPECT_EQ(md2::player_skin_order(kSkins, unnamed, "male"), (Indices{3, 0, 1, 2}));
}

TEST(Content, PlayerSkinOrderKeepsTheGivenOrderWithoutAMatch) {
  const Names md2_names = {"players/female/athena.pcx"};
  EXPECT_EQ(md2::player_skin_order(kSkins, md2_names, "cyborg"), (Indices{0, 1, 2, 3}));
}

// ---------------------------------------------------------------------------------------------
// A player's weapon skin.

TEST(Content, PlayerWeaponSkinOfAVwepIsItsOwnImage) {
  const auto p = md2::player_files(kPlayerFolder, "tris.md2", true);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(md2::player_weapon_skin(*p, kPlayerFolder, "w_railgun.md2"), 7u);
  EXPECT_EQ(md2::player_weapon_skin(*p, kPlayerFolder, "W_RAILGUN.MD2"), 7u);
}

TEST(Content, PlayerWeaponSkinOfWeaponMd2IsWeaponSkin) {
  const auto p = md2::player_files(kPlayerFolder, "tris.md2", true);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(md2::player_weapon_skin(*p, kPlayerFolder, "weapon.md2"), 9u);
}

// a_grenades.md2 usually comes without an a_grenades.* image: it then wears weapon.pcx.
TEST(Content, PlayerWeaponSkinOfAVwepWithoutAnImageIsWeaponSkin) {
  const auto p = md2::player_files(kPlayerFolder, "tris.md2", true);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(md2::player_weapon_skin(*p, kPlayerFolder, "a_grenades.md2"), 9u);
}

TEST(Content, PlayerWeaponSkinIsNulloptWithoutAnyImage) {
  const Names files = {"tris.md2", "w_railgun.md2", "weapon.md2"};
  const auto p = md2::player_files(files, "tris.md2", true);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(md2::player_weapon_skin(*p, files, "weapon.md2"), std::nullopt);
  EXPECT_EQ(md2::player_weapon_skin(*p, files, "w_railgun.md2"), std::nullopt);
}

// ---------------------------------------------------------------------------------------------
// Where a skin is looked for.

TEST(Content, SkinCandidatesListTheFourPlacesInOrder) {
  const auto c = md2::skin_candidates("models/monsters/tank/skin.pcx");
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].place, md2::SkinPlace::game_folder);
  EXPECT_EQ(c[0].path, "models/monsters/tank/skin.pcx");
  EXPECT_EQ(c[1].place, md2::SkinPlace::model_folder);
  EXPECT_EQ(c[1].path, "models/monsters/tank/skin.pcx");
  EXPECT_EQ(c[2].place, md2::SkinPlace::beside_filename);
  EXPECT_EQ(c[2].path, "skin.pcx");
  EXPECT_EQ(c[3].place, md2::SkinPlace::beside_stem);
  EXPECT_EQ(c[3].path, "skin");
}

TEST(Content, SkinCandidatesReadBackslashesAsSlashes) {
  const auto c = md2::skin_candidates("players\\doom\\doom.pcx");
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].path, "players/doom/doom.pcx");
  EXPECT_EQ(c[1].path, "players/doom/doom.pcx");
  EXPECT_EQ(c[2].path, "doom.pcx");
  EXPECT_EQ(c[3].path, "doom");
}

// A hostile MD2 must not make md2tool read outside the folders it allows.
TEST(Content, SkinCandidatesRefuseUnsafeNames) {
  for (const char* name : {"../x.pcx", "/etc/passwd", "C:\\x.pcx", "models\\..\\..\\x.pcx", "\\x.pcx", ""})
    EXPECT_TRUE(md2::skin_candidates(name).empty()) << '"' << name << '"';
}

// ---------------------------------------------------------------------------------------------
// Images beside a model.

TEST(Content, ImageByStemPicksTheBestRankInAnyCase) {
  const Names files = {"Tank.PNG", "tank.md2", "TANK.tga", "tank.pcx", "tank2.pcx"};
  EXPECT_EQ(md2::image_by_stem(files, "tank"), 3u);
  EXPECT_EQ(md2::image_by_stem(files, "TaNk"), 3u);
  const Names no_pcx = {"tank.tga", "Tank.PNG"};
  EXPECT_EQ(md2::image_by_stem(no_pcx, "tank"), 1u);
}

TEST(Content, ImageByStemIgnoresOtherFiles) {
  const Names files = {"tank.md2", "tank.txt", "tanks.pcx"};
  EXPECT_EQ(md2::image_by_stem(files, "tank"), std::nullopt);
}

TEST(Content, GuessSkinPrefersTheModelsStem) {
  const Names files = {"faerie.pcx", "faerie2.pcx", "skin.pcx"};
  EXPECT_EQ(md2::guess_skin(files, "faerie"), 0u);
}

TEST(Content, GuessSkinTakesTheOnlyStemPrefixedImage) {
  const Names files = {"faerie.md2", "faerie2.pcx", "other.pcx", "skin.pcx"};
  EXPECT_EQ(md2::guess_skin(files, "faerie"), 1u);
  EXPECT_EQ(md2::guess_skin(files, "FAERIE"), 1u);
}

// Two candidates are a guess md2tool will not make: it falls back to skin.*, else none.
TEST(Content, GuessSkinRefusesTwoStemPrefixedImages) {
  const Names two = {"faerie2.pcx", "faerie3.pcx"};
  EXPECT_EQ(md2::guess_skin(two, "faerie"), std::nullopt);
  const Names with_skin = {"faerie2.pcx", "faerie3.pcx", "skin.pcx"};
  EXPECT_EQ(md2::guess_skin(with_skin, "faerie"), 2u);
}

// faerie_i is an icon, ogros_g_bfg a pickup skin: other parts, not the model's skin.
TEST(Content, GuessSkinSkipsAnUnderscoreContinuation) {
  const Names icon_only = {"faerie_i.pcx"};
  EXPECT_EQ(md2::guess_skin(icon_only, "faerie"), std::nullopt);
  const Names icon_and_skin = {"faerie_i.pcx", "faerie2.pcx"};
  EXPECT_EQ(md2::guess_skin(icon_and_skin, "faerie"), 1u);
}

TEST(Content, GuessSkinFallsBackToSkinPcx) {
  const Names files = {"readme.txt", "Skin.PCX"};
  EXPECT_EQ(md2::guess_skin(files, "tank"), 1u);
}

TEST(Content, GuessSkinNeverTakesAnUnrelatedImage) {
  const Names files = {"other.pcx", "tan.pcx", "tank.md2"};
  EXPECT_EQ(md2::guess_skin(files, "tank"), std::nullopt);
}

TEST(Content, UniqueVariantNameCountsFromTwo) {
  EXPECT_EQ(md2::unique_variant_name("skin", Names{}), "skin");
  EXPECT_EQ(md2::unique_variant_name("skin", Names{"pain", "skin"}), "skin_2");
  EXPECT_EQ(md2::unique_variant_name("skin", Names{"skin", "skin_2"}), "skin_3");
  EXPECT_EQ(md2::unique_variant_name("skin", Names{"skin_2"}), "skin");
}

// ---------------------------------------------------------------------------------------------
// Skins and pictures.

TEST(Content, SkinShapedAcceptsTheHeadersSizeAndLarger) {
  EXPECT_TRUE(md2::skin_shaped(256, 256, {256, 256}));
  EXPECT_TRUE(md2::skin_shaped(512, 512, {256, 256}));
  EXPECT_TRUE(md2::skin_shaped(1024, 512, {276, 138}));
}

TEST(Content, SkinShapedRefusesAnotherShape) {
  EXPECT_FALSE(md2::skin_shaped(640, 480, {256, 256}));
  EXPECT_FALSE(md2::skin_shaped(256, 512, {256, 256}));
}

// 2% either way: 203/200 and 200/203 are within it, 206/200 and 200/206 are not.
TEST(Content, SkinShapedAllowsTwoPercent) {
  EXPECT_TRUE(md2::skin_shaped(203, 200, {200, 200}));
  EXPECT_TRUE(md2::skin_shaped(200, 203, {200, 200}));
  EXPECT_FALSE(md2::skin_shaped(206, 200, {200, 200}));
  EXPECT_FALSE(md2::skin_shaped(200, 206, {200, 200}));
}

TEST(Content, SkinShapedWithoutAHeaderSize) {
  EXPECT_TRUE(md2::skin_shaped(640, 480, {0, 0}));
  EXPECT_TRUE(md2::skin_shaped(640, 480, {-1, 256}));
}

TEST(Content, PicturesToDropKeepAllWhenNoneIsShaped) {
  EXPECT_EQ(md2::pictures_to_drop({false, false, false}), (std::vector<bool>{false, false, false}));
  EXPECT_TRUE(md2::pictures_to_drop({}).empty());
}

TEST(Content, PicturesToDropDropTheUnshapedWhenOneIsShaped) {
  EXPECT_EQ(md2::pictures_to_drop({false, true, false, true}), (std::vector<bool>{true, false, true, false}));
}

// ---------------------------------------------------------------------------------------------
// Game folders and PAKs.

TEST(Content, PakNamesArePakStarDotPak) {
  EXPECT_TRUE(md2::is_pak_name("pak0.pak"));
  EXPECT_TRUE(md2::is_pak_name("PAK1.PAK"));
  EXPECT_TRUE(md2::is_pak_name("pak_extra.pak"));
  EXPECT_FALSE(md2::is_pak_name("pak0.pk3"));
  EXPECT_FALSE(md2::is_pak_name("mypak.pak"));
  EXPECT_FALSE(md2::is_pak_name("readme.txt"));
}

// id's FS_AddGameDirectory adds pak0..pak9 each at the head of the search path: pak9 is searched
// first, pak0 last.
TEST(Content, PakSearchOrderSearchesHigherNumbersFirst) {
  const Names files = {"pak0.pak", "pak2.pak", "readme.txt", "pak9.pak", "pak1.pak"};
  EXPECT_EQ(md2::pak_search_order(files), (Indices{3, 1, 4, 0}));
}

TEST(Content, PakSearchOrderLeavesOutOtherFiles) {
  const Names files = {"pak0.pak", "PAK1.PAK", "readme.txt", "pak10.pak", "pak9.pak"};
  Indices order = md2::pak_search_order(files);
  std::sort(order.begin(), order.end());
  EXPECT_EQ(order, (Indices{0, 1, 3, 4}));
}

// The header says "the highest-numbered first"; is_pak_name takes any case, so PAK1.PAK is pak 1.
// q2pro's pakcmp sorts numerically and case-insensitively (pak17 after pak2), which this follows.
// Names id's file system does not load (pak10, upper case) keep md2tool's byte order, documented
// in content.hpp, so that a game folder's lookups are what they were (q2pro would sort by number).
TEST(Content, PakSearchOrderIsDescendingByteOrderBeyondIdsNames) {
  const Names files = {"pak0.pak", "PAK1.PAK", "readme.txt", "pak10.pak", "pak9.pak"};
  EXPECT_EQ(md2::pak_search_order(files), (Indices{4, 3, 0, 1}));
}

// The tank's skin at entry 1 of the first and entry 2 of the second, so a hit names its archive.
md2::PakIndex first_pak() { return pak_of({"pics/colormap.pcx", "models/monsters/tank/skin.pcx"}); }
md2::PakIndex second_pak() {
  return pak_of({"readme.txt", "pics/conback.pcx", "models/monsters/tank/skin.pcx", "Maps/Base1.bsp"});
}

TEST(Content, FindInPaksTakesTheFirstArchiveGiven) {
  const md2::PakIndex first = first_pak(), second = second_pak();
  const md2::PakIndex* forward[] = {&first, &second};
  const auto a = md2::find_in_paks(forward, "models/monsters/tank/skin.pcx");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->archive, 0u);
  EXPECT_EQ(a->entry, 1u);
  const md2::PakIndex* backward[] = {&second, &first};
  const auto b = md2::find_in_paks(backward, "models/monsters/tank/skin.pcx");
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->archive, 0u);
  EXPECT_EQ(b->entry, 2u);
}

TEST(Content, FindInPaksGivesTheEntryOfALaterArchive) {
  const md2::PakIndex first = first_pak(), second = second_pak();
  const md2::PakIndex* archives[] = {&first, &second};
  const auto hit = md2::find_in_paks(archives, "pics/conback.pcx");
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->archive, 1u);
  EXPECT_EQ(hit->entry, 1u);
  EXPECT_EQ(second.entries[hit->entry].name, "pics/conback.pcx");
}

TEST(Content, FindInPaksIgnoresCase) {
  const md2::PakIndex first = first_pak(), second = second_pak();
  const md2::PakIndex* archives[] = {&first, &second};
  const auto hit = md2::find_in_paks(archives, "MODELS/Monsters/TANK/Skin.PCX");
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->archive, 0u);
  EXPECT_EQ(hit->entry, 1u);
  const auto stored_upper = md2::find_in_paks(archives, "maps/base1.bsp");
  ASSERT_TRUE(stored_upper.has_value());
  EXPECT_EQ(stored_upper->archive, 1u);
  EXPECT_EQ(stored_upper->entry, 3u);
}

TEST(Content, FindInPaksIsNulloptForAnAbsentName) {
  const md2::PakIndex first = first_pak(), second = second_pak();
  const md2::PakIndex* archives[] = {&first, &second};
  EXPECT_EQ(md2::find_in_paks(archives, "models/monsters/gunner/skin.pcx"), std::nullopt);
  EXPECT_EQ(md2::find_in_paks(std::span<const md2::PakIndex* const>{}, "pics/colormap.pcx"), std::nullopt);
}

// The parser never stores an unsafe name, so this archive is filled by hand the way pak.cpp fills
// it (by_name: lower-cased name -> entry, sorted): find_in_paks must refuse the path itself, not
// rely on the archive lacking it.
TEST(Content, FindInPaksRefusesAnUnsafePath) {
  md2::PakIndex hostile;
  hostile.entries = {{"../evil.pcx", 12, 1, 0}, {"/etc/passwd", 13, 1, 64}};
  hostile.by_name = {{"../evil.pcx", 0}, {"/etc/passwd", 1}};
  std::sort(hostile.by_name.begin(), hostile.by_name.end());
  ASSERT_NE(hostile.find("../evil.pcx"), nullptr);  // the archive really holds it
  const md2::PakIndex* archives[] = {&hostile};
  EXPECT_EQ(md2::find_in_paks(archives, "../evil.pcx"), std::nullopt);
  EXPECT_EQ(md2::find_in_paks(archives, "/etc/passwd"), std::nullopt);
}

// ---------------------------------------------------------------------------------------------
// Game folders named by a skin.

const Names kAmmoFolder = {"home", "q", "baseq2", "models", "items", "ammo"};

TEST(Content, SkinNameLevelsCountTheMatchingFolders) {
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "models/items/ammo/skin.pcx"), 3u);
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "ammo/skin.pcx"), 1u);
}

TEST(Content, SkinNameLevelsIgnoreCase) {
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "MODELS/Items/AMMO/skin.pcx"), 3u);
  const Names upper = {"home", "q", "BASEQ2", "Models", "ITEMS", "Ammo"};
  EXPECT_EQ(md2::skin_name_levels(upper, "models/items/ammo/skin.pcx"), 3u);
}

TEST(Content, SkinNameLevelsReadBackslashes) {
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "models\\items\\ammo\\skin.pcx"), 3u);
}

TEST(Content, SkinNameLevelsAreZeroWithoutFolders) { EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "skin.pcx"), 0u); }

TEST(Content, SkinNameLevelsAreZeroForAMismatchingTail) {
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "models/weapons/ammo/skin.pcx"), 0u);
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "models/items/skin.pcx"), 0u);
}

TEST(Content, SkinNameLevelsAreZeroForANameLongerThanTheFolder) {
  const Names short_folder = {"items", "ammo"};
  EXPECT_EQ(md2::skin_name_levels(short_folder, "models/items/ammo/skin.pcx"), 0u);
}

// A hostile name must not choose an arbitrary ancestor as a root to read from.
TEST(Content, SkinNameLevelsAreZeroForAnUnsafeName) {
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "../ammo/skin.pcx"), 0u);
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "/models/items/ammo/skin.pcx"), 0u);
  EXPECT_EQ(md2::skin_name_levels(kAmmoFolder, "models/items/../ammo/skin.pcx"), 0u);
}

}  // namespace

namespace {

using Sizes = std::vector<std::array<uint32_t, 2>>;

// Issue 39's yohko: a 270x350 portrait named like the 256x256 skin, first in the ports' order.
TEST(Content, StemSkinChoiceSkipsAPictureNamedLikeTheSkin) {
  const Names names = {"yohko.jpg", "Yohko.pcx"};
  EXPECT_EQ(md2::stem_skin_choice(names, Sizes{{270, 350}, {256, 256}}, {256, 256}), 1u);
  const Names swapped = {"Yohko.pcx", "yohko.jpg"};
  EXPECT_EQ(md2::stem_skin_choice(swapped, Sizes{{256, 256}, {270, 350}}, {256, 256}), 0u);
}

TEST(Content, StemSkinChoiceKeepsThePortsOrderAmongSkins) {
  const Names names = {"Yohko.pcx", "yohko.tga", "yohko.jpg"};
  EXPECT_EQ(md2::stem_skin_choice(names, Sizes{{256, 256}, {512, 512}, {1024, 1024}}, {256, 256}), 2u);
  // None has the skin's shape: the ports' first all the same (pictures_to_drop decides later).
  EXPECT_EQ(md2::stem_skin_choice(names, Sizes{{10, 20}, {30, 20}, {50, 20}}, {256, 256}), 2u);
  EXPECT_EQ(md2::stem_skin_choice({}, {}, {256, 256}), 0u);
}

}  // namespace

namespace {

md2::Bytes bytes_of(std::string_view s) {
  const auto* p = reinterpret_cast<const std::byte*>(s.data());
  return md2::Bytes(p, p + s.size());
}

TEST(Content, ReadmeLineEndsBecomeNewlines) {
  const md2::Bytes b = bytes_of("Model: Tank\r\nAuthor: id\r\nold\rmac\n");
  EXPECT_EQ(md2::readme_encoding(b), md2::TextEncoding::utf8);
  EXPECT_EQ(md2::readme_text(b), "Model: Tank\nAuthor: id\nold\nmac\n");
}

TEST(Content, ReadmeInCodePage437KeepsItsFrame) {
  const md2::Bytes b = bytes_of("\xC9\xCD\xBB\r\n\xBA \x82t\x82 \xBA\r\n\xC8\xCD\xBC\r\n");
  EXPECT_EQ(md2::readme_encoding(b), md2::TextEncoding::cp437);
  EXPECT_EQ(md2::readme_text(b), "\u2554\u2550\u2557\n\u2551 \u00e9t\u00e9 \u2551\n\u255a\u2550\u255d\n");
}

TEST(Content, ReadmeInWindows1252KeepsItsQuotesAndAccents) {
  const md2::Bytes b = bytes_of("It\x92s \x93great\x94 \x96 caf\xE9\x85\r\n");
  EXPECT_EQ(md2::readme_encoding(b), md2::TextEncoding::windows1252);
  EXPECT_EQ(md2::readme_text(b), "It\u2019s \u201cgreat\u201d \u2013 caf\u00e9\u2026\n");
}

TEST(Content, ReadmeInUtf8LosesOnlyItsByteOrderMarkAndWhatFollowsDosEndOfFile) {
  const md2::Bytes b = bytes_of(
      "\xEF\xBB\xBF"
      "caf\xC3\xA9 \xE2\x94\x80\r\nend\r\n\x1A\x1A junk");
  EXPECT_EQ(md2::readme_encoding(b), md2::TextEncoding::utf8);
  EXPECT_EQ(md2::readme_text(b), "caf\u00e9 \u2500\nend\n");
  // An overlong encoding is not UTF-8: read as a code page instead, never as broken UTF-8.
  EXPECT_NE(md2::readme_encoding(bytes_of("\xC0\xAF")), md2::TextEncoding::utf8);
}

}  // namespace
