// Quake 2 content as it ships: player folders (body, weapon, every skin as a variant), skins
// found the way the engine finds them (backslashes, repeated names, stem-prefixed images), the
// game folder, and the palette of PCX skins that carry none.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

using Rgb = std::array<uint8_t, 3>;

// An 8x8 image of one colour (palette entry 1).
md2::IndexedImage flat(Rgb colour) {
  md2::IndexedImage img;
  img.width = img.height = 8;
  img.pixels.assign(64, 1);
  img.palette[1] = colour;
  return img;
}

// A PCX; without its palette, the file ends with the image data (no marker, no 768 bytes).
Bytes pcx(const md2::IndexedImage& img, bool palette = true) {
  Bytes b = md2::encode_pcx(img);
  if (!palette) b.resize(b.size() - 769);
  return b;
}

constexpr Rgb kRed{220, 30, 30}, kBlue{30, 40, 220}, kGreen{30, 210, 60};

struct Player {
  fs::path dir;
  md2::Model body, weapon;
};

// players/hero/: tris.md2 naming its skin with Windows separators, weapon.md2, three skins
// (ctf_b has no palette), two icons and weapon.pcx.
Player write_player(const fs::path& root, int weapon_frames = -1,
                    const std::string& skin = "players\\hero\\ctf_r.pcx") {
  const md2::Sample s = md2::make_sample();
  Player p{root / "players" / "hero", s.model, s.weapon};
  fs::create_directories(p.dir);
  p.body.skins = {skin};
  if (weapon_frames > 0) p.weapon.frames.resize(static_cast<std::size_t>(weapon_frames));
  write_bytes(p.dir / "tris.md2", md2::encode(p.body));
  write_bytes(p.dir / "weapon.md2", md2::encode(p.weapon));
  write_bytes(p.dir / "hero.pcx", pcx(flat(kRed)));
  write_bytes(p.dir / "ctf_r.pcx", pcx(flat({250, 120, 120})));
  write_bytes(p.dir / "ctf_b.pcx", pcx(flat(kBlue), false));
  write_bytes(p.dir / "hero_i.pcx", pcx(flat(kRed)));
  write_bytes(p.dir / "ctf_b_i.pcx", pcx(flat(kBlue)));
  write_bytes(p.dir / "weapon.pcx", pcx(flat(kGreen)));
  return p;
}

Rgb image_pixel(const Gltf& g, int image) {
  const md2::RgbaImage img = glb_image(g, image);
  if (img.pixels.empty()) return {};
  return {img.pixels[0], img.pixels[1], img.pixels[2]};
}

// The colour of a material's base texture.
Rgb material_colour(const Gltf& g, int material) {
  const int tex = g.j["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"]["index"];
  return image_pixel(g, g.j["textures"][tex]["source"]);
}

std::vector<std::string> variant_names(const Gltf& g) {
  std::vector<std::string> names;
  for (const auto& v : g.j["extensions"]["KHR_materials_variants"]["variants"]) names.push_back(v["name"]);
  return names;
}

// Checks that, at every key of every animation, the node's mesh shows `frame_at(clip, key)` of
// `model`: positions read back from the file (base + the one target weighted 1) against the
// MD2's own decoded positions. Output vertices are matched to MD2 vertices by the base frame.
void expect_node_follows(const Gltf& g, int node, const md2::Model& model, const std::vector<md2::Clip>& clips,
                         const std::function<uint32_t(const md2::Clip&, std::size_t)>& frame_at) {
  const auto& prim = g.j["meshes"][g.j["nodes"][node]["mesh"].get<int>()]["primitives"][0];
  const std::vector<double> base = g.read(prim["attributes"]["POSITION"]);
  const std::size_t nv = base.size() / 3;
  std::vector<uint32_t> xyz(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    double best = 1e30;
    for (uint32_t i = 0; i < model.num_xyz; ++i) {
      const glm::vec3 q = md2::gltf_position(model.frames[0], i, 1.0f / 32.0f);
      const double d = std::abs(q.x - base[3 * v]) + std::abs(q.y - base[3 * v + 1]) + std::abs(q.z - base[3 * v + 2]);
      if (d < best) best = d, xyz[v] = i;
    }
    ASSERT_LT(best, 1e-5) << "vertex " << v;
  }
  ASSERT_EQ(g.j["animations"].size(), clips.size());
  std::size_t keys_checked = 0;
  for (std::size_t a = 0; a < clips.size(); ++a) {
    const auto& anim = g.j["animations"][a];
    const nlohmann::json* channel = nullptr;
    for (const auto& c : anim["channels"])
      if (c["target"]["node"] == node && c["target"]["path"] == "weights") channel = &c;
    ASSERT_TRUE(channel) << "animation " << a << " has no weights channel for node " << node;
    const auto& sampler = anim["samplers"][(*channel)["sampler"].get<int>()];
    const std::vector<double> times = g.read(sampler["input"]), weights = g.read(sampler["output"]);
    const std::size_t targets = prim["targets"].size();
    for (std::size_t k = 0; k < times.size(); ++k) {
      std::vector<double> pos = base;
      for (std::size_t t = 0; t < targets; ++t)
        if (weights[k * targets + t] == 1.0) {
          const std::vector<double> d = g.read(prim["targets"][t]["POSITION"]);
          for (std::size_t i = 0; i < pos.size(); ++i) pos[i] += d[i];
        }
      const md2::Frame& f = model.frames[frame_at(clips[a], k)];
      for (std::size_t v = 0; v < nv; ++v) {
        const glm::vec3 q = md2::gltf_position(f, xyz[v], 1.0f / 32.0f);
        ASSERT_NEAR(pos[3 * v], q.x, 1e-5);
        ASSERT_NEAR(pos[3 * v + 1], q.y, 1e-5);
        ASSERT_NEAR(pos[3 * v + 2], q.z, 1e-5);
      }
      ++keys_checked;
    }
  }
  EXPECT_GT(keys_checked, clips.size());
}

uint32_t body_frame(const md2::Clip& c, std::size_t key) {
  return c.first + static_cast<uint32_t>(key % (c.last - c.first + 1));
}

}  // namespace

TEST(Player, FolderConvertsToOneGltfWithItsWeaponInStepAndEverySkinAsAVariant) {
  const fs::path dir = temp_dir();
  const Player p = write_player(dir);
  const fs::path out = dir / "hero.glb";
  const CliResult r = run_cli({"convert", p.dir.string(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("SKIN_NOT_FOUND"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("IMAGE_PCX_FALLBACK_PALETTE"), std::string::npos) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(out));
  ASSERT_EQ(g.j["meshes"].size(), 2u);
  ASSERT_EQ(g.j["nodes"].size(), 2u);
  EXPECT_EQ(g.j["scenes"][0]["nodes"], nlohmann::json::array({0, 1}));
  EXPECT_EQ(g.j["nodes"][0]["name"], "hero");
  EXPECT_EQ(g.j["nodes"][1]["name"], "weapon");
  // The one the MD2 names (players\hero\ctf_r.pcx) first, then the others by name; no icon,
  // not the weapon's skin.
  EXPECT_EQ(variant_names(g), (std::vector<std::string>{"ctf_r", "ctf_b", "hero"}));
  EXPECT_EQ(material_colour(g, 0), (Rgb{250, 120, 120}));
  EXPECT_EQ(material_colour(g, 2), kRed);
  // ctf_b.pcx has no palette and no game folder is near: the built-in Quake 2 palette.
  EXPECT_EQ(material_colour(g, 1), md2::quake2_palette()[1]);
  const int weapon_material = g.j["meshes"][1]["primitives"][0]["material"];
  EXPECT_EQ(material_colour(g, weapon_material), kGreen);
  EXPECT_EQ(g.j["images"].size(), 4u);
  const std::vector<md2::Clip> clips = md2::make_clips(p.body, md2::ClipMode::automatic);
  expect_node_follows(g, 0, p.body, clips, body_frame);
  expect_node_follows(g, 1, p.weapon, clips, body_frame);
}

TEST(Player, TrisMd2NamedAloneBringsItsFolderAndNoWeaponLeavesItOut) {
  const fs::path dir = temp_dir();
  // A stale name (another player's skin) is not what the engine uses: no warning for it, and
  // the skin named like the folder is the default.
  const Player p = write_player(dir, -1, "players/male/500 wire croped.pcx");
  const CliResult a = run_cli({"convert", (p.dir / "tris.md2").string(), "-o", (dir / "a.glb").string()});
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.err.find("SKIN_NOT_FOUND"), std::string::npos) << a.err;
  EXPECT_EQ(Gltf::from_glb(read_bytes(dir / "a.glb")).j["meshes"].size(), 2u);
  EXPECT_EQ(variant_names(Gltf::from_glb(read_bytes(dir / "a.glb"))),
            (std::vector<std::string>{"hero", "ctf_b", "ctf_r"}));
  const CliResult r = run_cli({"convert", p.dir.string(), "--no-weapon", "-o", (dir / "b.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "b.glb"));
  EXPECT_EQ(g.j["meshes"].size(), 1u);
  EXPECT_EQ(variant_names(g).size(), 3u);
}

TEST(Player, AWeaponWithFewerFramesWarnsAndHoldsItsLast) {
  const fs::path dir = temp_dir();
  const Player p = write_player(dir, 6);
  const CliResult r = run_cli({"convert", p.dir.string(), "-o", (dir / "x.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning[PLAYER_WEAPON_FRAMES]: the weapon has 6 frames and the body 19"), std::string::npos)
      << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "x.glb"));
  const std::vector<md2::Clip> clips = md2::make_clips(p.body, md2::ClipMode::automatic);
  expect_node_follows(g, 1, p.weapon, clips,
                      [](const md2::Clip& c, std::size_t k) { return std::min<uint32_t>(body_frame(c, k), 5); });
  EXPECT_EQ(run_cli({"convert", "--strict", p.dir.string(), "-o", (dir / "y.glb").string()}).code, 2);
  EXPECT_FALSE(fs::exists(dir / "y.glb"));
}

TEST(Player, BatchesConvertTheFolderOnceAndKeepTheMirroredName) {
  const fs::path dir = temp_dir();
  write_player(dir / "in");
  const CliResult r = run_cli({"convert", "-r", (dir / "in").string(), "--out-dir", (dir / "out").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(file_tree(dir / "out"), (std::vector<std::string>{"players/hero/tris.glb"}));
  EXPECT_EQ(Gltf::from_glb(read_bytes(dir / "out/players/hero/tris.glb")).j["meshes"].size(), 2u);
}

TEST(Player, InsideAPakByFolderAddress) {
  const fs::path dir = temp_dir();
  const Player p = write_player(dir / "src");
  std::vector<PakFile> files;
  for (const auto& e : fs::directory_iterator(p.dir))
    files.push_back({"players/hero/" + e.path().filename().string(), read_bytes(e.path())});
  std::sort(files.begin(), files.end(), [](const PakFile& a, const PakFile& b) { return a.name < b.name; });
  write_bytes(dir / "pak0.pak", make_pak(files));
  const CliResult r =
      run_cli({"convert", (dir / "pak0.pak").string() + ":players/hero/", "--out-dir", (dir / "out").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(file_tree(dir / "out"), (std::vector<std::string>{"players/hero/tris.glb"}));
  const Gltf g = Gltf::from_glb(read_bytes(dir / "out/players/hero/tris.glb"));
  EXPECT_EQ(g.j["meshes"].size(), 2u);
  EXPECT_EQ(variant_names(g), (std::vector<std::string>{"ctf_r", "ctf_b", "hero"}));
}

TEST(Player, InfoListsBodyWeaponSkinsAndIcons) {
  const fs::path dir = temp_dir();
  const Player p = write_player(dir);
  const CliResult t = run_cli({"info", (p.dir / "tris.md2").string()});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("player hero: body tris.md2, weapon weapon.md2, weapon skin weapon.pcx"), std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("skins (3): ctf_b.pcx ctf_r.pcx hero.pcx"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("icons (2): ctf_b_i.pcx hero_i.pcx"), std::string::npos) << t.out;
  const CliResult j = run_cli({"info", "--json", (p.dir / "tris.md2").string()});
  ASSERT_EQ(j.code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["player"]["name"], "hero");
  EXPECT_EQ(doc["player"]["skins"].size(), 3u);
  EXPECT_EQ(doc["player"]["icons"].size(), 2u);
  EXPECT_TRUE(doc["player"]["weapon"].get<std::string>().ends_with("weapon.md2"));
}

TEST(Skins, BackslashNamesRepeatedNamesAndGuesses) {
  const fs::path dir = temp_dir();
  md2::Model m = md2::make_sample().model;
  // players\doom\doom.pcx is never split by a '/'-only lookup; doom.pcx sits beside the model.
  m.skins = {"players\\doom\\doom.pcx", "es/nathan corey/desktop/doom.pcx", "players\\doom\\doom.pcx"};
  fs::create_directories(dir / "doom");
  write_bytes(dir / "doom/doom.md2", md2::encode(m));
  write_bytes(dir / "doom/doom.pcx", pcx(flat(kRed)));
  const CliResult r = run_cli({"convert", (dir / "doom/doom.md2").string(), "-o", (dir / "doom.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("SKIN_NOT_FOUND"), std::string::npos) << r.err;
  // Three names, one image: one material, two notes.
  const Gltf g = Gltf::from_glb(read_bytes(dir / "doom.glb"));
  EXPECT_EQ(g.j["materials"].size(), 1u);
  EXPECT_FALSE(g.j.contains("extensions"));
  std::size_t dups = 0;
  for (std::size_t at = r.err.find("SKIN_DUPLICATE"); at != std::string::npos;
       at = r.err.find("SKIN_DUPLICATE", at + 1))
    ++dups;
  EXPECT_EQ(dups, 2u) << r.err;

  // No name: the one image that starts with the model's stem (faerie2 beside faerie), never
  // an unrelated one (dolphin_f beside horse).
  m.skins.clear();
  fs::create_directories(dir / "g");
  write_bytes(dir / "g/faerie.md2", md2::encode(m));
  write_bytes(dir / "g/horse.md2", md2::encode(m));
  write_bytes(dir / "g/faerie2.pcx", pcx(flat(kBlue)));
  write_bytes(dir / "g/dolphin_f.pcx", pcx(flat(kGreen)));
  const CliResult f = run_cli({"convert", (dir / "g/faerie.md2").string(), "-o", (dir / "f.glb").string()});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.err.find("note[SKIN_GUESSED]: no named skin was found; using faerie2.pcx"), std::string::npos) << f.err;
  EXPECT_EQ(material_colour(Gltf::from_glb(read_bytes(dir / "f.glb")), 0), kBlue);
  const CliResult h = run_cli({"convert", (dir / "g/horse.md2").string(), "-o", (dir / "h.glb").string()});
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_NE(h.err.find("warning[SKIN_NONE]"), std::string::npos) << h.err;
  EXPECT_FALSE(Gltf::from_glb(read_bytes(dir / "h.glb")).j.contains("images"));
}

TEST(GameDir, PaletteLessSkinTakesTheGameFoldersColormapOrTheBuiltInPalette) {
  const fs::path dir = temp_dir();
  md2::Model m = md2::make_sample().model;
  m.skins = {"models/items/box/skin.pcx"};
  md2::IndexedImage colormap = flat({1, 2, 3});
  colormap.palette[1] = {90, 60, 30};
  // In a game folder's layout: pics/colormap.pcx gives the colours.
  fs::create_directories(dir / "game/pics");
  fs::create_directories(dir / "game/models/items/box");
  write_bytes(dir / "game/pics/colormap.pcx", md2::encode_pcx(colormap));
  write_bytes(dir / "game/models/items/box/tris.md2", md2::encode(m));
  write_bytes(dir / "game/models/items/box/skin.pcx", pcx(flat(kRed), false));
  const CliResult r =
      run_cli({"convert", "-v", (dir / "game/models/items/box/tris.md2").string(), "-o", (dir / "a.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("(skin names match the model's path, and it holds pics/ or pak*.pak)"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("colormap.pcx"), std::string::npos) << r.err;
  EXPECT_EQ(material_colour(Gltf::from_glb(read_bytes(dir / "a.glb")), 0), (Rgb{90, 60, 30}));
  const auto info =
      nlohmann::json::parse(run_cli({"info", "--json", (dir / "game/models/items/box/tris.md2").string()}).out);
  EXPECT_EQ(info["game_dir"]["reason"], "skin names match the model's path, and it holds pics/ or pak*.pak");
  // --palette wins over the colormap.
  Bytes raw(768, std::byte{0});
  raw[3] = std::byte{7}, raw[4] = std::byte{8}, raw[5] = std::byte{9};
  write_bytes(dir / "my.pal", raw);
  ASSERT_EQ(run_cli({"convert", (dir / "game/models/items/box/tris.md2").string(), "--palette",
                     (dir / "my.pal").string(), "-o", (dir / "p.glb").string()})
                .code,
            0);
  EXPECT_EQ(material_colour(Gltf::from_glb(read_bytes(dir / "p.glb")), 0), (Rgb{7, 8, 9}));
  // Alone: the built-in palette.
  fs::create_directories(dir / "alone");
  write_bytes(dir / "alone/tris.md2", md2::encode(m));
  write_bytes(dir / "alone/skin.pcx", pcx(flat(kRed), false));
  const CliResult b = run_cli({"convert", (dir / "alone/tris.md2").string(), "-o", (dir / "b.glb").string()});
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(b.err.find("decoded with the built-in Quake 2 palette"), std::string::npos) << b.err;
  EXPECT_EQ(material_colour(Gltf::from_glb(read_bytes(dir / "b.glb")), 0), md2::quake2_palette()[1]);
}

TEST(GameDir, APakInTheGameFolderHoldsTheColormap) {
  const fs::path dir = temp_dir();
  md2::Model m = md2::make_sample().model;
  m.skins = {"skin.pcx"};
  md2::IndexedImage colormap = flat({1, 2, 3});
  colormap.palette[1] = {11, 22, 33};
  fs::create_directories(dir / "baseq2/models/thing");
  write_bytes(dir / "baseq2/pak0.pak", make_pak({{"pics/colormap.pcx", md2::encode_pcx(colormap)}}));
  write_bytes(dir / "baseq2/models/thing/tris.md2", md2::encode(m));
  write_bytes(dir / "baseq2/models/thing/skin.pcx", pcx(flat(kRed), false));
  const CliResult r =
      run_cli({"convert", "-v", (dir / "baseq2/models/thing/tris.md2").string(), "-o", (dir / "a.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("(holds pics/ or pak*.pak)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pak0.pak:pics/colormap.pcx"), std::string::npos) << r.err;
  EXPECT_EQ(material_colour(Gltf::from_glb(read_bytes(dir / "a.glb")), 0), (Rgb{11, 22, 33}));
}

namespace {

// Pixels whose green clearly dominates: the sample weapon's skin, which the body's lacks.
std::size_t green_pixels(const md2::RgbaImage& img) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 4)
    n += img.pixels[i + 1] > img.pixels[i] + 40 && img.pixels[i + 1] > img.pixels[i + 2] + 40;
  return n;
}

md2::RgbaImage read_png(const fs::path& p) {
  md2::ImageResult r = md2::decode_image(read_bytes(p));
  return r.image ? *r.image : md2::RgbaImage{};
}

}  // namespace

TEST(RenderPlayer, TheWeaponIsDrawnWithTheBodyAndTheVariantsSheetHasACellPerSkin) {
  const fs::path dir = temp_dir();
  ASSERT_EQ(run_cli({"make-sample", "--player", "-q", "-o", dir.string()}).code, 0);
  const fs::path robot = dir / "players/robot";
  write_bytes(dir / "flat.pcx", pcx(flat({200, 60, 60})));  // the body in one colour, no green
  const CliResult r = run_cli({"render-thumbnail", robot.string(), "--skin", (dir / "flat.pcx").string(), "--yaw",
                               "-60", "-o", (dir / "with.png").string()});
  if (r.code == 3) GTEST_SKIP() << "no OpenGL context: " << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_cli({"render-thumbnail", robot.string(), "--skin", (dir / "flat.pcx").string(), "--yaw", "-60",
                     "--no-weapon", "-o", (dir / "without.png").string()})
                .code,
            0);
  const std::size_t with = green_pixels(read_png(dir / "with.png")),
                    without = green_pixels(read_png(dir / "without.png"));
  EXPECT_GT(with, 100u);
  EXPECT_EQ(without, 0u);

  const CliResult s = run_cli({"render-thumbnail", robot.string(), "--sheet", "--variants", "--size", "64", "-o",
                               (dir / "variants.png").string()});
  ASSERT_EQ(s.code, 0) << s.err;
  const md2::RgbaImage sheet = read_png(dir / "variants.png");
  EXPECT_EQ(sheet.width, 128u);  // three skins: two columns, two rows
  EXPECT_EQ(sheet.height, 128u);
  const CliResult v =
      run_cli({"render-thumbnail", robot.string(), "--variant", "nosuch", "-o", (dir / "v.png").string()});
  EXPECT_EQ(v.code, 1);
  EXPECT_NE(v.err.find("the skins are robot, ctf_b, ctf_r"), std::string::npos) << v.err;
}

namespace {

#define NEED_CORPUS() \
  if (!fs::exists(kCorpus / "MANIFEST.tsv")) GTEST_SKIP() << "../shared/corpus is absent: corpus skin tests skipped"

const fs::path kNetpipe = kCorpus / "netpipe__dirtyquake2";
const char* const kMgclip = "models/items/ammo/bullets/mgclip";

struct Converted {
  CliResult cli;
  Gltf gltf;
};
Converted convert(const fs::path& model, const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"convert", "-v", model.string(), "-o", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  Converted c{run_cli(args), {}};
  if (c.cli.code == 0) c.gltf = Gltf::from_glb(read_bytes(out));
  return c;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(CorpusSkins, PcxPalettesWithoutTheMarkerAreTheFilesOwn) {
  NEED_CORPUS();
  const fs::path dir = temp_dir();
  for (const auto& [model, skins] :
       {std::pair{kNetpipe / kMgclip / "tris.md2", 2u}, std::pair{kNetpipe / "models/lag/blood/bpool.md2", 5u}}) {
    const Converted c = convert(model, dir / "x.glb");
    ASSERT_EQ(c.cli.code, 0) << c.cli.err;
    EXPECT_EQ(c.cli.err.find("IMAGE_PCX_NO_PALETTE"), std::string::npos) << c.cli.err;
    EXPECT_EQ(c.cli.err.find("IMAGE_PCX_FALLBACK_PALETTE"), std::string::npos) << c.cli.err;
    EXPECT_EQ(c.cli.err.find("SKIN_NONE"), std::string::npos) << c.cli.err;
    EXPECT_EQ(c.gltf.j["materials"].size(), skins) << model;
  }
}

TEST(CorpusSkins, CutPalettesComeFromTheGameFoldersColormapOrTheBuiltInOne) {
  NEED_CORPUS();
  const fs::path dir = temp_dir();
  const Converted own = convert(kNetpipe / kMgclip / "tris.md2", dir / "own.glb");
  ASSERT_EQ(own.cli.code, 0) << own.cli.err;
  const auto cut_copy = [&](const fs::path& to) {
    fs::create_directories(to);
    fs::copy_file(kNetpipe / kMgclip / "tris.md2", to / "tris.md2");
    for (const char* skin : {"skin.pcx", "skin2.pcx"}) {
      Bytes b = read_bytes(kNetpipe / kMgclip / skin);
      b.resize(b.size() - 768);
      write_bytes(to / skin, b);
    }
  };
  // In the game folder's layout, beside a copy of its pics/colormap.pcx.
  cut_copy(dir / "game" / kMgclip);
  fs::create_directories(dir / "game/pics");
  fs::copy_file(kNetpipe / "pics/colormap.pcx", dir / "game/pics/colormap.pcx");
  const Converted game = convert(dir / "game" / kMgclip / "tris.md2", dir / "game.glb");
  ASSERT_EQ(game.cli.code, 0) << game.cli.err;
  EXPECT_EQ(count(game.cli.err, "decoded with the palette of " + (dir / "game/pics/colormap.pcx").string()), 2u)
      << game.cli.err;
  // Alone: the built-in Quake 2 palette.
  cut_copy(dir / "alone");
  const Converted alone = convert(dir / "alone/tris.md2", dir / "alone.glb");
  ASSERT_EQ(alone.cli.code, 0) << alone.cli.err;
  EXPECT_EQ(count(alone.cli.err, "decoded with the built-in Quake 2 palette"), 2u) << alone.cli.err;
  // The game's colormap is the standard palette, so all three decode to the same pixels when
  // the files' own palettes are it too.
  const Bytes pal = read_bytes(kNetpipe / kMgclip / "skin.pcx");
  const Bytes map = read_bytes(kNetpipe / "pics/colormap.pcx");
  const bool own_is_standard = std::equal(pal.end() - 768, pal.end(), map.end() - 768);
  EXPECT_EQ(glb_image(game.gltf, 0), glb_image(alone.gltf, 0));
  if (own_is_standard) {
    EXPECT_EQ(glb_image(own.gltf, 0), glb_image(game.gltf, 0));
  }
}

TEST(CorpusSkins, GekksFolderGivesOneVariantPerSkinImageAndNoIcon) {
  NEED_CORPUS();
  const fs::path dir = temp_dir();
  const Converted c = convert(kCorpus / "adickin__Md2-Viewer/models-3/gekk", dir / "gekk.glb");
  ASSERT_EQ(c.cli.code, 0) << c.cli.err;
  EXPECT_EQ(variant_names(c.gltf), (std::vector<std::string>{"gekk", "gekpain1", "gekpain2"}));
  EXPECT_EQ(c.gltf.j["meshes"].size(), 1u);  // no weapon.md2 in that folder
}

TEST(CorpusSkins, NoModelIsTexturedFromAnImageThatIsNotItsOwn) {
  NEED_CORPUS();
  const fs::path dir = temp_dir();
  const fs::path nonbsd = kCorpus / "assimp__assimp/test/models-nonbsd/MD2";
  for (const char* m : {"horse.md2", "flag.md2"}) {
    const Converted c = convert(nonbsd / m, dir / "x.glb");
    ASSERT_EQ(c.cli.code, 0) << c.cli.err;
    EXPECT_NE(c.cli.err.find("warning[SKIN_NONE]"), std::string::npos) << m << c.cli.err;
    EXPECT_FALSE(c.gltf.j.contains("images")) << m;
  }
  const Converted d = convert(nonbsd / "dolphin.md2", dir / "d.glb");
  ASSERT_EQ(d.cli.code, 0) << d.cli.err;
  EXPECT_EQ(d.gltf.j["images"].size(), 1u);
  const Converted f = convert(kCorpus / "assimp__assimp/test/models/MD2/faerie.md2", dir / "f.glb");
  ASSERT_EQ(f.cli.code, 0) << f.cli.err;
  EXPECT_NE(f.cli.err.find("using faerie2.bmp beside the model"), std::string::npos) << f.cli.err;
  const Converted o = convert(kCorpus / "adickin__Md2-Viewer/models-4/ogros/ogros.MD2", dir / "o.glb");
  ASSERT_EQ(o.cli.code, 0) << o.cli.err;
  EXPECT_FALSE(o.gltf.j.contains("images")) << "ogros_g_bfg.bmp is a weapon's skin, not the ogre's";
}

TEST(Player, BakeFramesBakesTheWeaponBesideTheBody) {
  const fs::path dir = temp_dir();
  const Player p = write_player(dir);
  // MD2: weapon_baked.md2 beside the body's, frame for frame.
  ASSERT_EQ(run_cli({"bake-frames", p.dir.string(), "--rate", "30", "-o", (dir / "md2/tris_baked.md2").string()}).code,
            0);
  const md2::DecodeResult body = md2::decode(read_bytes(dir / "md2/tris_baked.md2"));
  const md2::DecodeResult weapon = md2::decode(read_bytes(dir / "md2/weapon_baked.md2"));
  ASSERT_TRUE(body.ok() && weapon.ok());
  EXPECT_EQ(body.model->frames.size(), weapon.model->frames.size());
  EXPECT_EQ(weapon.model->num_xyz, p.weapon.num_xyz);
  // glTF: both meshes in one flipbook.
  ASSERT_EQ(run_cli({"bake-frames", p.dir.string(), "--rate", "30", "-o", (dir / "flip.glb").string()}).code, 0);
  EXPECT_EQ(Gltf::from_glb(read_bytes(dir / "flip.glb")).j["meshes"].size(), 2u);
  // OBJ: <stem>_weapon_<clip>_NNNN.obj beside <stem>_<clip>_NNNN.obj.
  ASSERT_EQ(
      run_cli({"bake-frames", p.dir.string(), "--rate", "30", "--clip", "stand", "--out-dir", (dir / "obj").string()})
          .code,
      0);
  const std::vector<std::string> files = file_tree(dir / "obj");
  const auto has = [&](const std::string& f) { return std::find(files.begin(), files.end(), f) != files.end(); };
  // (A folder's model is named by its path below that folder: tris.)
  EXPECT_TRUE(has("tris_stand_0000.obj"));
  EXPECT_TRUE(has("tris_weapon_stand_0000.obj"));
  EXPECT_TRUE(has("tris_weapon.mtl"));
  EXPECT_TRUE(has("tris_weapon_skin.png"));
}

TEST(Player, VWepModelsAreListedAndWeaponPicksOne) {
  const fs::path dir = temp_dir();
  const Player p = write_player(dir);
  md2::Model rail = p.weapon;
  for (md2::Frame& f : rail.frames) f.translate.x += 40.0f;  // somewhere else than weapon.md2
  write_bytes(p.dir / "w_railgun.md2", md2::encode(rail));
  write_bytes(p.dir / "w_railgun.pcx", pcx(flat(kBlue)));
  const auto doc = nlohmann::json::parse(run_cli({"info", "--json", (p.dir / "tris.md2").string()}).out);
  ASSERT_EQ(doc["player"]["vweps"].size(), 1u);
  EXPECT_EQ(doc["player"]["skins"].size(), 3u);  // w_railgun.pcx is the VWep's, not a player skin
  const CliResult r = run_cli({"convert", p.dir.string(), "--weapon", "w_railgun", "-o", (dir / "r.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "r.glb"));
  const std::vector<md2::Clip> clips = md2::make_clips(p.body, md2::ClipMode::automatic);
  expect_node_follows(g, 1, rail, clips, body_frame);
  const int rail_material = g.j["meshes"][1]["primitives"][0]["material"];
  EXPECT_EQ(material_colour(g, rail_material), kBlue) << "a VWep wears its own image";
  const CliResult bad = run_cli({"convert", p.dir.string(), "--weapon", "w_bfg", "-o", (dir / "b.glb").string()});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--weapon w_bfg: the folder has w_railgun"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "b.glb"));
  // The batch converts the folder once: neither weapon model on its own.
  ASSERT_EQ(run_cli({"convert", "-r", dir.string(), "--out-dir", (dir / "out").string()}).code, 0);
  EXPECT_EQ(file_tree(dir / "out"), (std::vector<std::string>{"players/hero/tris.glb"}));
}

TEST(Skins, ASkinNameCannotMakeAnAncestorAGameFolder) {
  // A hostile name whose folders end the model's path would make the folder above them a root
  // to read any image from; without game data there it is not a game folder.
  const fs::path dir = temp_dir();
  fs::create_directories(dir / "home/downloads/evil");
  fs::create_directories(dir / "home/Pictures");
  md2::Model m = md2::make_sample().model;
  m.skins = {"downloads/evil/x.pcx", "Pictures/secret.pcx"};
  write_bytes(dir / "home/downloads/evil/evil.md2", md2::encode(m));
  write_bytes(dir / "home/Pictures/secret.pcx", pcx(flat(kRed)));
  const CliResult r =
      run_cli({"convert", "-v", (dir / "home/downloads/evil/evil.md2").string(), "-o", (dir / "e.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("game folder none found"), std::string::npos) << r.err;
  EXPECT_FALSE(Gltf::from_glb(read_bytes(dir / "e.glb")).j.contains("images")) << r.err;
}

TEST(Skins, TwoNamesOfOneFileGiveOneVariant) {
  const fs::path dir = temp_dir();
  md2::Model m = md2::make_sample().model;
  m.skins = {"models/x/skin.pcx", "skin.pcx"};
  fs::create_directories(dir / "game/pics");
  fs::create_directories(dir / "game/models/x");
  write_bytes(dir / "game/models/x/tris.md2", md2::encode(m));
  write_bytes(dir / "game/models/x/skin.pcx", pcx(flat(kRed)));
  const CliResult r = run_cli({"convert", (dir / "game/models/x/tris.md2").string(), "-o", (dir / "x.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Gltf::from_glb(read_bytes(dir / "x.glb")).j["materials"].size(), 1u);
  EXPECT_NE(r.err.find("note[SKIN_DUPLICATE]: skin 1 (skin.pcx)"), std::string::npos) << r.err;
}

TEST(GameDir, ABadPaletteIsReportedOnceAndStrictFailsOnIt) {
  const fs::path dir = temp_dir();
  md2::Model m = md2::make_sample().model;
  m.skins = {"a.pcx", "b.pcx"};
  fs::create_directories(dir / "game/pics");
  fs::create_directories(dir / "game/models/x");
  write_bytes(dir / "game/pics/colormap.pcx", Bytes(100, std::byte{1}));  // not a palette
  write_bytes(dir / "game/models/x/tris.md2", md2::encode(m));
  write_bytes(dir / "game/models/x/a.pcx", pcx(flat(kRed), false));
  write_bytes(dir / "game/models/x/b.pcx", pcx(flat(kBlue), false));
  const std::string model = (dir / "game/models/x/tris.md2").string();
  const CliResult r = run_cli({"convert", model, "-o", (dir / "x.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count(r.err, "warning[PALETTE_BAD]"), 1u) << r.err;
  EXPECT_EQ(count(r.err, "decoded with the built-in Quake 2 palette"), 2u) << r.err;
  EXPECT_EQ(run_cli({"convert", "-q", "--strict", model, "-o", (dir / "y.glb").string()}).code, 2);
  EXPECT_FALSE(fs::exists(dir / "y.glb"));
  // A --palette that is not one fails the input.
  write_bytes(dir / "bad.pal", Bytes(10, std::byte{0}));
  const CliResult b =
      run_cli({"convert", model, "--palette", (dir / "bad.pal").string(), "-o", (dir / "z.glb").string()});
  EXPECT_EQ(b.code, 2) << b.err;
  EXPECT_NE(b.err.find("error[PALETTE_BAD]"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(dir / "z.glb"));
}

TEST(Player, BakingToTheWeaponsNameKeepsBoth) {
  const fs::path dir = temp_dir();
  const Player p = write_player(dir);
  ASSERT_EQ(run_cli({"bake-frames", p.dir.string(), "-o", (dir / "out/weapon_baked.md2").string()}).code, 0);
  EXPECT_TRUE(md2::decode(read_bytes(dir / "out/weapon_baked.md2")).ok());
  EXPECT_EQ(md2::decode(read_bytes(dir / "out/weapon_baked.md2")).model->num_xyz, p.body.num_xyz);
  EXPECT_EQ(md2::decode(read_bytes(dir / "out/weapon_baked_weapon.md2")).model->num_xyz, p.weapon.num_xyz);
}
