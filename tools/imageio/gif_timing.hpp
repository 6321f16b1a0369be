// Frame delays and looping written into a finished GIF. OpenImageIO's GIF writer (2.4) gives
// every frame the delay of the first, in whole hundredths, and always loops; md2tool needs each
// frame's own delay (30 fps is 3, 3, 4 hundredths so that a clip keeps its length) and clips
// that play once. The GIF's blocks are walked as GIF89a lays them out, bounded by the buffer.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace md2io {

// Sets the delay of frame k (its Graphic Control Extension) to delays[k]; loop false removes
// the NETSCAPE2.0 looping extension (browsers then play once). Returns an empty string, or why
// the GIF cannot be changed (truncated, a block out of place, a frame count other than delays').
std::string set_gif_timing(std::vector<uint8_t>& gif, std::span<const uint16_t> delays, bool loop);

// Per-frame delays in hundredths for `frames` frames at `fps`, rounded so that the first k
// frames last floor(100 k / fps) hundredths: the total stays exact (18 at 30 fps: 60).
std::vector<uint16_t> gif_delays(uint32_t frames, double fps);

}  // namespace md2io
