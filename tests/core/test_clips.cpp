#include <gtest/gtest.h>

#include "support/helpers.hpp"

using namespace md2test;

namespace {
md2::Model with_frame_names(std::vector<std::string> names) {
  md2::Model m = tiny_model();
  const md2::Frame f = m.frames[0];
  m.frames.clear();
  for (std::string& n : names) {
    md2::Frame x = f;
    x.name = std::move(n);
    m.frames.push_back(std::move(x));
  }
  return m;
}
}  // namespace

TEST(Clips, StemStripsTrailingDigits) {
  EXPECT_EQ(md2::frame_stem("stand01"), "stand");
  EXPECT_EQ(md2::frame_stem("death308"), "death");
  EXPECT_EQ(md2::frame_stem("pain"), "pain");
  EXPECT_EQ(md2::frame_stem("123"), "");
}

TEST(Clips, SampleHasStandRunAttackDeath) {
  const auto clips = md2::clips_by_stem(md2::make_sample().model);
  ASSERT_EQ(clips.size(), 4u);
  EXPECT_EQ(clips[0], (md2::Clip{"stand", 0, 3, 10.0f, true}));
  EXPECT_EQ(clips[1], (md2::Clip{"run", 4, 9, 10.0f, true}));
  EXPECT_EQ(clips[2], (md2::Clip{"attack", 10, 13, 10.0f, true}));
  EXPECT_EQ(clips[3], (md2::Clip{"death", 14, 18, 10.0f, false}));  // death plays once
}

TEST(Clips, RepeatedStemGetsASuffixAndNamelessFramesGroup) {
  const auto clips = md2::clips_by_stem(with_frame_names({"walk1", "walk2", "jump1", "walk3", "", "7"}));
  ASSERT_EQ(clips.size(), 4u);
  EXPECT_EQ(clips[0].name, "walk");
  EXPECT_EQ(clips[1].name, "jump");
  EXPECT_EQ(clips[2].name, "walk_2");
  EXPECT_EQ(clips[2].first, 3u);
  EXPECT_EQ(clips[3].name, "frame");
  EXPECT_EQ(clips[3].first, 4u);
  EXPECT_EQ(clips[3].last, 5u);
}

TEST(Clips, Quake2PlayerPresetCoversAll198FramesInOrder) {
  const auto clips = md2::q2player_clips();
  ASSERT_EQ(clips.size(), 20u);
  uint32_t next = 0;
  for (const md2::Clip& c : clips) {
    EXPECT_EQ(c.first, next) << c.name;
    EXPECT_GE(c.last, c.first);
    next = c.last + 1;
  }
  EXPECT_EQ(next, md2::kQ2PlayerFrames);
  EXPECT_EQ(clips[3].name, "pain1");
  EXPECT_EQ(clips[3].first, 54u);
  EXPECT_EQ(clips[19].name, "death3");
  EXPECT_FALSE(clips[19].loop);
  EXPECT_FALSE(clips[16].loop);  // crdeath
  EXPECT_TRUE(clips[0].loop);
}

TEST(Clips, AutomaticPicksThePresetFor198Frames) {
  std::vector<std::string> names;
  // Names that stem grouping would merge (pain1..pain12 over three animations).
  for (int i = 0; i < 198; ++i)
    names.push_back(i >= 54 && i < 66 ? "pain" + std::to_string(i - 53) : "f" + std::to_string(i));
  const md2::Model m = with_frame_names(names);
  const auto autoc = md2::make_clips(m, md2::ClipMode::automatic);
  EXPECT_EQ(autoc, md2::q2player_clips());
  const auto stem = md2::make_clips(m, md2::ClipMode::stem);
  bool merged_pain = false;
  for (const md2::Clip& c : stem) merged_pain |= c.name == "pain" && c.first == 54 && c.last == 65;
  EXPECT_TRUE(merged_pain);
  const auto none = md2::make_clips(m, md2::ClipMode::none);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].last, 197u);
}

TEST(Clips, PresetOnAShortModelKeepsOnlyClipsThatFit) {
  const auto clips = md2::make_clips(with_frame_names({"a", "b", "c"}), md2::ClipMode::q2player);
  EXPECT_TRUE(clips.empty());
  std::vector<std::string> names(50, "x");
  const auto some = md2::make_clips(with_frame_names(names), md2::ClipMode::q2player);
  ASSERT_EQ(some.size(), 2u);  // stand 0-39, run 40-45
  EXPECT_EQ(some[1].name, "run");
}
