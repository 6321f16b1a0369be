// The command line's file reads (tools/md2tool/base/io.cpp): whole files and ranges, read into a
// buffer that grows unwritten (md2::Bytes), and what they refuse; a file written from pieces.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <numeric>

#include "base/io.hpp"
#include "support/helpers.hpp"

namespace {

namespace fs = std::filesystem;

// Bytes 0, 1, ... 255, 0, 1, ...: each byte says where it is (mod 256).
std::vector<std::byte> counting(std::size_t n) {
  std::vector<std::byte> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::byte>(i & 0xFF);
  return b;
}

TEST(Io, AWholeFileIsReadByteForByte) {
  const fs::path dir = md2test::temp_dir();
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{4095}, std::size_t{300001}}) {
    const std::vector<std::byte> want = counting(n);
    md2test::write_bytes(dir / "f.bin", want);
    const md2tool::ReadResult r = md2tool::read_file(dir / "f.bin");
    ASSERT_TRUE(r.error.empty()) << n << ": " << r.error;
    ASSERT_EQ(r.bytes.size(), n);
    EXPECT_TRUE(std::equal(r.bytes.begin(), r.bytes.end(), want.begin())) << n;
  }
}

TEST(Io, ARangeIsItsOwnBytesAndAShortFileIsAnError) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_bytes(dir / "pak", counting(10000));
  const md2tool::ReadResult r = md2tool::read_range(dir / "pak", 5000, 300);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.bytes.size(), 300u);
  for (std::size_t i = 0; i < 300; ++i) ASSERT_EQ(r.bytes[i], static_cast<std::byte>((5000 + i) & 0xFF)) << i;
  const md2tool::ReadResult past = md2tool::read_range(dir / "pak", 9990, 20);
  EXPECT_NE(past.error.find("shorter than its directory says"), std::string::npos) << past.error;
  EXPECT_TRUE(past.bytes.empty());
  EXPECT_NE(md2tool::read_range(dir / "pak", 0, 101, 100).error.find("over the 100-byte input limit"),
            std::string::npos);
}

TEST(Io, WhatIsNotARegularFileIsRefusedWithoutBlocking) {
  const fs::path dir = md2test::temp_dir();
  EXPECT_EQ(md2tool::read_file(dir / "absent.md2").error, "cannot open: no such file");
  EXPECT_EQ(md2tool::read_file(dir).error, "cannot open: not a regular file");
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(md2tool::read_file(fifo).error, "cannot open: not a regular file");  // no writer: would block
  md2test::write_bytes(dir / "big", counting(101));
  const md2tool::ReadResult big = md2tool::read_file(dir / "big", 100);
  EXPECT_EQ(big.error, "file is 101 bytes, over the 100-byte input limit");
  EXPECT_TRUE(big.bytes.empty());
  if (::geteuid() != 0) {  // root reads any file
    fs::permissions(dir / "big", fs::perms::none);
    EXPECT_EQ(md2tool::read_file(dir / "big").error, "cannot open: Permission denied");
  }
}

// md2::Bytes: resize leaves new bytes as they come, but what is there stays, and values asked
// for are written.
TEST(Io, BytesKeepWhatTheyHoldAndTakeTheValuesGiven) {
  md2::Bytes b;
  b.push_back(std::byte{7});
  b.resize(1 << 20);
  EXPECT_EQ(b[0], std::byte{7});
  b.resize(3, std::byte{9});
  EXPECT_EQ(b[0], std::byte{7});
  b.resize(6, std::byte{9});
  EXPECT_EQ(b[5], std::byte{9});
  const std::vector<std::byte> src = counting(1000);
  b.assign(src.begin(), src.end());
  EXPECT_TRUE(std::equal(b.begin(), b.end(), src.begin(), src.end()));
  std::vector<std::array<int16_t, 4>, md2::UninitAllocator<std::array<int16_t, 4>>> q(2, {1, 2, 3, 4});
  EXPECT_EQ(q[1], (std::array<int16_t, 4>{1, 2, 3, 4}));
}

}  // namespace

// A file written from pieces (a .glb's four; more than one writev takes, empty ones among
// them) holds them in order, and no temporary file is left beside it.
TEST(Io, AFileWrittenFromPiecesHoldsThemInOrder) {
  const fs::path dir = md2test::temp_dir();
  for (const std::size_t count : {std::size_t{1}, std::size_t{4}, std::size_t{3000}}) {
    const std::vector<std::byte> all = counting(count * 7);
    std::vector<std::span<const std::byte>> pieces;
    for (std::size_t i = 0; i < count; ++i) {
      pieces.push_back(std::span(all).subspan(i * 7, 7));
      if (i % 3 == 0) pieces.emplace_back();  // nothing to write
    }
    ASSERT_EQ(md2tool::write_file_atomic(dir / "out.bin", pieces, uint64_t{1} << 30), "") << count;
    EXPECT_TRUE(md2test::read_bytes(dir / "out.bin") == all) << count;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << count;
  }
}
