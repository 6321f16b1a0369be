// The facts the engine rules look at, gathered once from the raw bytes. Every read is bounded
// by the file (Reader), and a section is only walked when it lies in the file, so a file that
// would make an engine read outside it is judged without md2tool doing the same.
#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "core/common/reader.hpp"
#include "engine_rules.hpp"

namespace md2::detail {
namespace {

Extent extent(int32_t ofs, int64_t count, int64_t item) { return {ofs, ofs + count * item}; }

void gather_tris(const Reader& r, EngineFacts& f) {
  const Header& h = f.h;
  if (h.num_tris < 0 || !extent(h.ofs_tris, h.num_tris, kTriangleSize).inside(f.size)) return;
  const bool st_known = h.num_st >= 0 && extent(h.ofs_st, h.num_st, kStSize).inside(f.size);
  std::unordered_set<uint64_t> corners;
  for (int32_t i = 0; i < h.num_tris; ++i) {
    const uint64_t at = static_cast<uint64_t>(h.ofs_tris) + kTriangleSize * static_cast<uint64_t>(i);
    bool good = true, xyz_past = false, st_past = false;
    uint16_t xyz[3], st[3];
    for (int k = 0; k < 3; ++k) {
      xyz[k] = r.at<uint16_t>(at + 2 * k);
      st[k] = r.at<uint16_t>(at + 6 + 2 * k);
      good = good && xyz[k] < f.u(h.num_xyz) && st[k] < f.u(h.num_st);
      xyz_past = xyz_past || xyz[k] >= f.u(h.num_xyz);
      st_past = st_past || st[k] >= f.u(h.num_st);
    }
    f.tris_xyz_past_num_xyz += xyz_past;
    f.tris_st_past_num_st += st_past;
    if (!good) {
      ++f.bad_tris;
      continue;
    }
    ++f.good_tris;
    for (int k = 0; k < 3 && st_known; ++k) {
      const uint64_t st_at = static_cast<uint64_t>(h.ofs_st) + kStSize * st[k];
      corners.insert(uint64_t{xyz[k]} << 32 | uint64_t{r.at<uint32_t>(st_at)});
    }
  }
  f.unique_corners = static_cast<uint32_t>(corners.size());
  f.tris_known = true;
}

void gather_glcmds(const Reader& r, EngineFacts& f) {
  const Header& h = f.h;
  if (h.num_glcmds < 0 || !extent(h.ofs_glcmds, h.num_glcmds, 4).inside(f.size)) return;
  f.glcmds_known = true;
  const auto at = [&](int64_t i) { return static_cast<uint64_t>(h.ofs_glcmds) + 4 * static_cast<uint64_t>(i); };
  int64_t i = 0;
  while (i < h.num_glcmds) {
    const int32_t count = r.at<int32_t>(at(i));
    if (count == 0) {
      f.glcmds_empty = i == 0;
      f.glcmds_terminated = true;
      return;
    }
    const int64_t verts = count < 0 ? -static_cast<int64_t>(count) : count;
    f.glcmd_max_count = std::max(f.glcmd_max_count, verts);
    f.glcmd_count_one = f.glcmd_count_one || verts == 1;
    for (int64_t k = 0; k < verts; ++k) {
      if (i + 3 + 3 * k >= h.num_glcmds) return;  // the walk leaves the list: not terminated
      const int32_t xyz = r.at<int32_t>(at(i + 3 + 3 * k));
      f.glcmd_negative_index = f.glcmd_negative_index || xyz < 0;
      f.glcmd_max_index = std::max<int64_t>(f.glcmd_max_index, xyz);
    }
    f.glcmd_vertices += static_cast<uint32_t>(verts);
    i += 1 + 3 * verts;
  }
}

void gather_frames(const Reader& r, EngineFacts& f) {
  const Header& h = f.h;
  const int64_t need = static_cast<int64_t>(kFrameHeaderSize) + int64_t{4} * h.num_xyz;
  if (h.num_frames < 0 || h.num_xyz < 0 || h.framesize < need ||
      !extent(h.ofs_frames, h.num_frames, h.framesize).inside(f.size))
    return;
  f.frames_known = true;
  for (int32_t i = 0; i < h.num_frames; ++i) {
    const uint64_t at =
        static_cast<uint64_t>(h.ofs_frames) + static_cast<uint64_t>(h.framesize) * static_cast<uint64_t>(i);
    for (int k = 0; k < 6; ++k) f.frames_finite = f.frames_finite && std::isfinite(r.at<float>(at + 4 * k));
    for (int32_t v = 0; v < h.num_xyz; ++v)
      f.bad_normals += r.at<uint8_t>(at + kFrameHeaderSize + 4 * static_cast<uint64_t>(v) + 3) >= kNumNormals;
  }
}

void gather_st(const Reader& r, EngineFacts& f) {
  const Header& h = f.h;
  if (h.num_st < 0 || !extent(h.ofs_st, h.num_st, kStSize).inside(f.size)) return;
  f.st_known = true;
  for (int32_t i = 0; i < h.num_st; ++i) {
    const uint64_t at = static_cast<uint64_t>(h.ofs_st) + kStSize * static_cast<uint64_t>(i);
    const int16_t s = r.at<int16_t>(at), t = r.at<int16_t>(at + 2);
    f.st_outside_skin += s < 0 || s > h.skinwidth || t < 0 || t > h.skinheight;
  }
}

// The byte at x of the hunk block id's and Yamagi's loaders fill: the file's byte where a
// section (or the header) was copied to the same offset, zero elsewhere (fresh hunk pages).
uint8_t hunk_byte(const Reader& r, const Header& h, int64_t x) {
  const auto in = [x](const Extent& e) { return x >= e.begin && x < e.end; };
  bool copied = x < static_cast<int64_t>(kHeaderSize) || in(st_extent(h)) || in(tris_extent(h)) ||
                in(skins_extent(h, h.num_skins)) || (h.num_glcmds > 0 && in(glcmds_extent(h)));
  const int64_t rel = x - h.ofs_frames, copied_frame = 40 + int64_t{4} * h.num_xyz;
  if (!copied && h.framesize > 0 && h.num_frames > 0 && rel >= 0) {
    const int64_t last = std::min<int64_t>(rel / h.framesize, h.num_frames - 1);  // the latest frame to start by x
    copied = rel - last * h.framesize < copied_frame;
  }
  return copied && x < static_cast<int64_t>(r.size()) ? r.at<uint8_t>(static_cast<uint64_t>(x)) : 0;
}

void gather_skins(const Reader& r, EngineFacts& f) {
  const Header& h = f.h;
  if (h.num_skins < 0 || !extent(h.ofs_skins, h.num_skins, kSkinNameSize).inside(f.size)) return;
  f.skins_known = true;
  for (int32_t i = 0; i < h.num_skins && f.first_unterminated_skin < 0; ++i) {
    const uint64_t at = static_cast<uint64_t>(h.ofs_skins) + kSkinNameSize * static_cast<uint64_t>(i);
    bool nul = false;
    for (std::size_t k = 0; k < kSkinNameSize && !nul; ++k) nul = r.at<uint8_t>(at + k) == 0;
    if (!nul) f.first_unterminated_skin = i;
  }
  if (f.first_unterminated_skin < 0) return;
  // strlen runs on through the hunk block (ofs_end rounded up to 32) to the first NUL.
  const int64_t block = hunk_block(h);
  int64_t x = h.ofs_skins + int64_t{64} * (f.first_unterminated_skin + 1);
  while (x < block && hunk_byte(r, h, x) != 0) ++x;
  f.skin_name_past_block = x >= block;
}

}  // namespace

Extent st_extent(const Header& h) { return extent(h.ofs_st, h.num_st, kStSize); }
Extent tris_extent(const Header& h) { return extent(h.ofs_tris, h.num_tris, kTriangleSize); }
Extent glcmds_extent(const Header& h) { return extent(h.ofs_glcmds, h.num_glcmds, 4); }
Extent skins_extent(const Header& h, int64_t num_skins) { return extent(h.ofs_skins, num_skins, kSkinNameSize); }
Extent frames_extent(const Header& h) {
  const int64_t last = (int64_t{h.num_frames} - 1) * h.framesize;
  const int64_t copied = static_cast<int64_t>(kFrameHeaderSize) + int64_t{4} * h.num_xyz;
  return {h.ofs_frames + std::min<int64_t>(0, last), h.ofs_frames + std::max<int64_t>(0, last) + copied};
}
std::string shown(const Extent& e) {
  std::string s = "[";  // appended, not "[" + ...: GCC 12 warns (-Wrestrict) on that inlined insert
  s += num(e.begin);
  s += ", ";
  s += num(e.end);
  s += ")";
  return s;
}

int64_t hunk_block(const Header& h) { return (int64_t{h.ofs_end} + 31) / 32 * 32; }

std::optional<std::string> copy_outside(const EngineFacts& f, const Extent& e, const char* what) {
  // An empty section (num_skins 0 at an ofs_skins past the end) is a memcpy of no bytes: nothing
  // is read or written wherever its offset points, and the loaders, compiled as they are, go on.
  if (e.begin == e.end) return std::nullopt;
  if (!within(e, static_cast<int64_t>(f.size)))
    return std::string("reads its ") + what + " " + shown(e) + " outside the " + num(static_cast<int64_t>(f.size)) +
           "-byte file";
  if (!within(e, hunk_block(f.h)))
    return std::string("writes its ") + what + " " + shown(e) + " outside its " + num(hunk_block(f.h)) +
           "-byte hunk block";
  return std::nullopt;
}

std::optional<std::string> when(bool applies, std::string reason) {
  if (!applies) return std::nullopt;
  return reason;
}

EngineFacts gather_engine_facts(std::span<const std::byte> bytes) {
  EngineFacts f;
  f.bytes = bytes;
  f.size = bytes.size();
  const Reader r(bytes);
  int32_t* fields[] = {&f.h.ident,   &f.h.version,  &f.h.skinwidth,  &f.h.skinheight, &f.h.framesize,  &f.h.num_skins,
                       &f.h.num_xyz, &f.h.num_st,   &f.h.num_tris,   &f.h.num_glcmds, &f.h.num_frames, &f.h.ofs_skins,
                       &f.h.ofs_st,  &f.h.ofs_tris, &f.h.ofs_frames, &f.h.ofs_glcmds, &f.h.ofs_end};
  for (std::size_t i = 0; i < std::size(fields); ++i)
    if (r.has(4 * i, 4)) *fields[i] = r.at<int32_t>(4 * i);
  if (f.size < kHeaderSize) return f;
  gather_tris(r, f);
  gather_st(r, f);
  gather_glcmds(r, f);
  gather_frames(r, f);
  gather_skins(r, f);
  return f;
}

}  // namespace md2::detail
