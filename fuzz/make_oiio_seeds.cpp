// Seeds for fuzz_oiio: tiny images in the formats only OpenImageIO reads here, written by
// OpenImageIO itself, each behind the byte that picks its reader (fuzz_oiio.cpp's hints).
#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<char> image_bytes(const fs::path& tmp, OIIO::TypeDesc type, int channels) {
  std::vector<float> px(4 * 3 * channels);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = float(i % 7) / 6.0f;
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) return {};
  OIIO::ImageSpec spec(4, 3, channels, type);
  if (!out->open(tmp.string(), spec) || !out->write_image(OIIO::TypeDesc::FLOAT, px.data()) || !out->close()) return {};
  std::ifstream in(tmp, std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), {});
  fs::remove(tmp);
  return b;
}

}  // namespace

void write_oiio_seeds(const fs::path& dir) {
  fs::create_directories(dir);
  struct Seed {
    const char* ext;
    char hint;
    OIIO::TypeDesc type;
    int channels;
  };
  const Seed seeds[] = {{"tif", 0, OIIO::TypeDesc::UINT16, 4}, {"exr", 4, OIIO::TypeDesc::HALF, 4},
                        {"webp", 3, OIIO::TypeDesc::UINT8, 4}, {"hdr", 5, OIIO::TypeDesc::FLOAT, 3},
                        {"gif", 6, OIIO::TypeDesc::UINT8, 4},  {"tif", 0, OIIO::TypeDesc::UINT8, 1}};
  int n = 0;
  for (const Seed& s : seeds) {
    std::vector<char> b = image_bytes(dir / (std::string("tmp.") + s.ext), s.type, s.channels);
    if (b.empty()) continue;
    b.insert(b.begin(), s.hint);
    std::ofstream(dir / ("seed" + std::to_string(n++) + "." + s.ext), std::ios::binary)
        .write(b.data(), static_cast<std::streamsize>(b.size()));
  }
}
