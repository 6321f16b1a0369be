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

}  // namespace md2io
