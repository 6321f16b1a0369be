// Benchmark (not a test): time each library stage on one MD2 file, in-process.
//   build/bench/md2-bench-stages FILE.md2 [runs]
// Prints the median wall time of each stage over the runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "md2/md2.hpp"

namespace {
double median_ms(int runs, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE.md2 [runs]\n", argv[0]);
    return 1;
  }
  const int runs = argc > 2 ? std::stoi(argv[2]) : 21;
  std::ifstream in(argv[1], std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::byte> bytes(s.size());
  std::copy(s.begin(), s.end(), reinterpret_cast<char*>(bytes.data()));
  md2::DecodeResult r = md2::decode(bytes);
  if (!r.ok()) {
    std::fprintf(stderr, "%s does not decode\n", argv[1]);
    return 2;
  }
  const md2::Model& m = *r.model;
  const auto clips = md2::make_clips(m, md2::ClipMode::automatic);
  std::size_t sink = 0;
  std::printf("%s: %zu bytes, %zu frames, %u xyz, %zu tris\n", argv[1], bytes.size(), m.frames.size(), m.num_xyz, m.tris.size());
  std::printf("  decode      %8.3f ms\n", median_ms(runs, [&] { sink += md2::decode(bytes).diagnostics.size(); }));
  std::printf("  expand      %8.3f ms\n", median_ms(runs, [&] { sink += md2::expand(m).xyz.size(); }));
  std::printf("  write_gltf  %8.3f ms\n", median_ms(runs, [&] { sink += md2::write_gltf(m, clips, {}, {}).bin.size(); }));
  std::printf("  encode      %8.3f ms\n", median_ms(runs, [&] { sink += md2::encode(m).size(); }));
  const md2::RgbaImage img = md2::to_rgba(md2::make_sample().skin);
  std::printf("  encode_png  %8.3f ms (128x64 sample skin)\n", median_ms(runs, [&] { sink += md2::encode_png(img).size(); }));
  return sink == 0 ? 3 : 0;
}
