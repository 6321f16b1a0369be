// The project's own sample model: a small robot made of six boxes (legs, torso, arms, head)
// with stand, run, attack and death clips, and a paletted skin drawn by the same code. It is
// 56 units tall like a Quake 2 player (z from -24 to 32) and within every engine's limits.
#include <array>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "md2/core.hpp"

namespace md2 {
namespace {

struct Box {
  glm::vec3 lo, hi;
  glm::vec3 pivot;  // the joint it swings about (y axis)
  int tile;         // skin tile for its sides
};

enum Part { kLegL, kLegR, kTorso, kArmL, kArmR, kHead, kParts };

const std::array<Box, kParts> kBoxes = {{
    {{-3, 1, -24}, {3, 6, -4}, {0, 3.5f, -4}, 3},
    {{-3, -6, -24}, {3, -1, -4}, {0, -3.5f, -4}, 3},
    {{-4, -8, -4}, {4, 8, 18}, {0, 0, 0}, 1},
    {{-2.5f, 8.5f, -2}, {2.5f, 12.5f, 17}, {0, 10.5f, 16}, 2},
    {{-2.5f, -12.5f, -2}, {2.5f, -8.5f, 17}, {0, -10.5f, 16}, 2},
    {{-5, -5, 20}, {5, 5, 32}, {0, 0, 20}, 0},
}};
constexpr int kFaceTile = 4;  // the head's front (+X, the way Quake models face)
constexpr int kTileSize = 32;
constexpr int kSkinW = 128, kSkinH = 64;

struct Pose {
  std::array<float, kParts> swing{};  // degrees about each part's pivot (y axis)
  float bob = 0;                      // body height offset
  float fall = 0;                     // degrees the whole body has fallen backwards
};

// Rotation in the x-z plane: +90 degrees turns a hanging arm (-z) to point forward (+x).
glm::vec3 pitch(glm::vec3 p, float degrees) {
  const float a = degrees * std::numbers::pi_v<float> / 180.0f;
  return {p.x * std::cos(a) - p.z * std::sin(a), p.y, p.x * std::sin(a) + p.z * std::cos(a)};
}

glm::vec3 corner(const Box& b, int i) {
  return {i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z};
}

glm::vec3 pose_point(Part part, glm::vec3 p, const Pose& pose) {
  const Box& b = kBoxes[part];
  p = pitch(p - b.pivot, pose.swing[part]) + b.pivot;
  p.z += pose.bob;
  const glm::vec3 heel(-3, 0, -24);
  return pitch(p - heel, pose.fall) + heel;
}

// The six faces of a box as corner quads, each listed counter-clockwise seen from outside.
constexpr int kQuads[6][4] = {
    {1, 3, 7, 5},  // +x (front)
    {0, 4, 6, 2},  // -x
    {2, 6, 7, 3},  // +y
    {0, 1, 5, 4},  // -y
    {4, 5, 7, 6},  // +z
    {0, 2, 3, 1},  // -z
};

std::array<Pose, 19> poses_and_names(std::array<std::string, 19>& names) {
  std::array<Pose, 19> poses{};
  int n = 0;
  const auto add = [&](std::string name, Pose p) {
    names[n] = std::move(name);
    poses[n++] = p;
  };
  for (int i = 0; i < 4; ++i) {
    Pose p;
    // Bob and swing a quarter cycle apart, so no two frames of the sample are equal.
    const float phase = static_cast<float>(i) * std::numbers::pi_v<float> / 2;
    p.bob = 0.6f * (std::cos(phase) - 1.0f);  // frame 0 stands at full height
    p.swing[kArmL] = p.swing[kArmR] = 4.0f * std::sin(phase);
    add("stand0" + std::to_string(i + 1), p);
  }
  for (int i = 0; i < 6; ++i) {
    const float phase = static_cast<float>(i) * 2 * std::numbers::pi_v<float> / 6;
    const float s = std::sin(phase);
    Pose p;
    p.swing[kLegL] = 35 * s;
    p.swing[kLegR] = -35 * s;
    p.swing[kArmL] = -30 * s;
    p.swing[kArmR] = 30 * s;
    p.bob = 1.0f + 0.5f * std::cos(phase);
    add("run0" + std::to_string(i + 1), p);
  }
  for (int i = 0; i < 4; ++i) {
    Pose p;
    const float raise[4] = {20, 60, 95, 50};
    p.swing[kArmR] = raise[i];
    add("attack0" + std::to_string(i + 1), p);
  }
  for (int i = 0; i < 5; ++i) {
    Pose p;
    const float t = static_cast<float>(i + 1) / 5;
    p.fall = 90.0f * t;
    p.swing[kArmL] = p.swing[kArmR] = 40.0f * t;
    add("death0" + std::to_string(i + 1), p);
  }
  return poses;
}

IndexedImage make_skin() {
  IndexedImage img;
  img.width = kSkinW;
  img.height = kSkinH;
  img.pixels.assign(static_cast<std::size_t>(kSkinW) * kSkinH, 0);
  // 0 black, 1 plate, 2 blue, 3 light blue, 4 grey, 5 dark grey, 6 white, 7 red, 8 yellow
  const std::array<std::array<uint8_t, 3>, 9> colours = {{{0, 0, 0},
                                                          {222, 184, 135},
                                                          {40, 80, 200},
                                                          {120, 170, 240},
                                                          {150, 150, 160},
                                                          {70, 70, 80},
                                                          {245, 245, 245},
                                                          {210, 40, 40},
                                                          {250, 210, 40}}};
  for (std::size_t i = 0; i < colours.size(); ++i) img.palette[i] = colours[i];
  const auto set = [&](int x, int y, uint8_t c) { img.pixels[static_cast<std::size_t>(y) * kSkinW + x] = c; };
  const auto tile_origin = [](int tile) { return glm::ivec2((tile % 4) * kTileSize, (tile / 4) * kTileSize); };
  const uint8_t base[5] = {1, 2, 4, 5, 1};
  for (int tile = 0; tile < 5; ++tile) {
    const glm::ivec2 o = tile_origin(tile);
    for (int y = 0; y < kTileSize; ++y)
      for (int x = 0; x < kTileSize; ++x) {
        uint8_t c = base[tile];
        if (x == 0 || y == 0 || x == kTileSize - 1 || y == kTileSize - 1) c = 0;  // seams
        if (tile == 1 && (x - 16) * (x - 16) + (y - 12) * (y - 12) < 30) c = 8;   // chest light
        if (tile == 2 && y % 8 == 0) c = 5;                                       // arm bands
        if (tile == 3 && y % 8 == 4) c = 4;                                       // leg bands
        if (tile == 4) {
          const bool eye = (y >= 8 && y < 14) && ((x >= 7 && x < 13) || (x >= 19 && x < 25));
          const bool mouth = y >= 21 && y < 24 && x >= 9 && x < 23;
          if (eye) c = 6;
          if (mouth) c = 7;
        }
        set(o.x + x, o.y + y, c);
      }
  }
  return img;
}

// The weapon: a gun held forward in the right hand, posed with the right arm frame by frame,
// as a Quake 2 player's weapon.md2 follows its body.
const Box kGun = {{-2, -11.5f, -5}, {10, -9.5f, -1}, {0, -10.5f, 16}, 0};

IndexedImage make_weapon_skin() {
  IndexedImage img;
  img.width = img.height = kTileSize;
  img.pixels.assign(static_cast<std::size_t>(kTileSize) * kTileSize, 1);
  img.palette[0] = {20, 20, 24};
  img.palette[1] = {60, 200, 90};  // a green no part of the body's skin has
  for (int x = 0; x < kTileSize; ++x) img.pixels[static_cast<std::size_t>(kTileSize / 2) * kTileSize + x] = 0;
  return img;
}

Model make_weapon(const std::array<Pose, 19>& poses, const std::array<std::string, 19>& names) {
  Model m;
  m.skinwidth = m.skinheight = kTileSize;
  m.num_xyz = 8;
  m.skins = {"players/robot/weapon.pcx"};
  m.st = {{1, kTileSize - 1}, {kTileSize - 1, kTileSize - 1}, {kTileSize - 1, 1}, {1, 1}};
  for (const int* q : kQuads) {
    m.tris.push_back({{uint16_t(q[0]), uint16_t(q[2]), uint16_t(q[1])}, {0, 2, 1}});
    m.tris.push_back({{uint16_t(q[0]), uint16_t(q[3]), uint16_t(q[2])}, {0, 3, 2}});
  }
  const glm::vec3 centre = (kGun.lo + kGun.hi) * 0.5f;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    std::vector<glm::vec3> pos(8), nrm(8);
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 c = corner(kGun, i);
      pos[i] = pose_point(kArmR, c, poses[f]);
      nrm[i] = glm::normalize(pose_point(kArmR, c + glm::normalize(c - centre), poses[f]) - pos[i]);
    }
    m.frames.push_back(quantize_frame(names[f], pos, nrm));
  }
  m.glcmds = make_glcmds(m);
  return m;
}

}  // namespace

Sample make_sample() {
  Sample out;
  Model& m = out.model;
  m.skinwidth = kSkinW;
  m.skinheight = kSkinH;
  m.num_xyz = 8 * kParts;
  m.skins = {"models/sample/skin.pcx"};

  // st: the four corners of each tile (inset by a texel so filtering stays inside).
  for (int tile = 0; tile < 5; ++tile) {
    const int x0 = (tile % 4) * kTileSize + 1, y0 = (tile / 4) * kTileSize + 1;
    const int x1 = x0 + kTileSize - 2, y1 = y0 + kTileSize - 2;
    // Quad corner order (counter-clockwise from outside) -> image corners, v down the image.
    m.st.push_back({static_cast<int16_t>(x0), static_cast<int16_t>(y1)});
    m.st.push_back({static_cast<int16_t>(x1), static_cast<int16_t>(y1)});
    m.st.push_back({static_cast<int16_t>(x1), static_cast<int16_t>(y0)});
    m.st.push_back({static_cast<int16_t>(x0), static_cast<int16_t>(y0)});
  }

  for (int part = 0; part < kParts; ++part) {
    const Box& b = kBoxes[part];
    for (int face = 0; face < 6; ++face) {
      const int tile = (part == kHead && face == 0) ? kFaceTile : b.tile;
      const int* q = kQuads[face];
      const auto xyz = [&](int k) { return static_cast<uint16_t>(8 * part + q[k]); };
      const auto st = [&](int k) { return static_cast<uint16_t>(4 * tile + k); };
      // Quake 2 draws triangles clockwise seen from outside: (0, 2, 1) and (0, 3, 2).
      m.tris.push_back({{xyz(0), xyz(2), xyz(1)}, {st(0), st(2), st(1)}});
      m.tris.push_back({{xyz(0), xyz(3), xyz(2)}, {st(0), st(3), st(2)}});
    }
  }

  std::array<std::string, 19> names;
  const auto poses = poses_and_names(names);
  for (std::size_t f = 0; f < poses.size(); ++f) {
    std::vector<glm::vec3> pos(m.num_xyz), nrm(m.num_xyz);
    for (int part = 0; part < kParts; ++part) {
      const Box& b = kBoxes[part];
      const glm::vec3 centre = (b.lo + b.hi) * 0.5f;
      for (int i = 0; i < 8; ++i) {
        const glm::vec3 c = corner(b, i);
        pos[8 * part + i] = pose_point(static_cast<Part>(part), c, poses[f]);
        // Corner normal: the diagonal away from the centre, posed like the box.
        const glm::vec3 tip = pose_point(static_cast<Part>(part), c + glm::normalize(c - centre), poses[f]);
        nrm[8 * part + i] = glm::normalize(tip - pos[8 * part + i]);
      }
    }
    m.frames.push_back(quantize_frame(names[f], pos, nrm));
  }
  m.glcmds = make_glcmds(m);
  out.skin = make_skin();
  out.weapon = make_weapon(poses, names);
  out.weapon_skin = make_weapon_skin();
  return out;
}

}  // namespace md2
