// Micro-benchmarks (Google Benchmark) of each library stage, in-process, on the project's
// sample and, when MD2_BENCH_FILE names one, on that MD2 file too; MD2_BENCH_SKIN names an
// image (PCX, BMP, TGA, PNG...) whose decode and PNG encode are timed as a convert does them.
//   build/bench/md2-bench-stages [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "md2/md2.hpp"

namespace {

struct Input {
  std::string name;
  std::vector<std::byte> bytes;
  md2::Model model;
  std::vector<md2::Clip> clips;
};

std::vector<std::byte> read_bytes(const char* path) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::byte> b(text.size());
  std::copy(text.begin(), text.end(), reinterpret_cast<char*>(b.data()));
  return b;
}

std::vector<Input>& inputs() {
  static std::vector<Input> all = [] {
    std::vector<Input> v;
    const md2::Sample s = md2::make_sample();
    v.push_back({"sample", md2::encode(s.model), s.model, md2::make_clips(s.model, md2::ClipMode::automatic)});
    if (const char* path = std::getenv("MD2_BENCH_FILE")) {
      std::vector<std::byte> b = read_bytes(path);
      md2::DecodeResult r = md2::decode(b);
      if (r.ok()) v.push_back({"file", std::move(b), *r.model, md2::make_clips(*r.model, md2::ClipMode::automatic)});
    }
    return v;
  }();
  return all;
}

// The skin file's decode, and its PNG encode as a convert embeds it: a PCX as indices
// straight to a palette PNG, any other image through RGBA.
void register_skin(const std::vector<std::byte>& bytes) {
  if (md2::is_pcx(bytes)) {
    const md2::IndexedResult indexed = md2::decode_pcx_indexed(bytes);
    if (!indexed.image) return;
    benchmark::RegisterBenchmark("decode_pcx_indexed/file_skin", [bytes](benchmark::State& st) {
      for (auto _ : st) benchmark::DoNotOptimize(md2::decode_pcx_indexed(bytes));
    });
    benchmark::RegisterBenchmark("encode_palette_png/file_skin", [img = *indexed.image](benchmark::State& st) {
      for (auto _ : st) benchmark::DoNotOptimize(md2::encode_palette_png(img));
    });
    return;
  }
  const md2::ImageResult decoded = md2::decode_image(bytes);
  if (!decoded.image) return;
  benchmark::RegisterBenchmark("decode_image/file_skin", [bytes](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(md2::decode_image(bytes));
  });
  benchmark::RegisterBenchmark("encode_png/file_skin", [img = *decoded.image](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(md2::encode_png(img));
  });
}

void register_all() {
  const md2::RgbaImage skin = md2::to_rgba(md2::make_sample().skin);
  const std::vector<std::byte> skin_pcx = md2::encode_pcx(md2::make_sample().skin);
  const std::vector<std::byte> skin_png = md2::encode_png(skin);
  for (std::size_t i = 0; i < inputs().size(); ++i) {
    const std::string n = inputs()[i].name;
    benchmark::RegisterBenchmark(("decode/" + n).c_str(), [i](benchmark::State& st) {
      for (auto _ : st) benchmark::DoNotOptimize(md2::decode(inputs()[i].bytes));
      st.SetBytesProcessed(static_cast<int64_t>(st.iterations() * inputs()[i].bytes.size()));
    });
    benchmark::RegisterBenchmark(("expand/" + n).c_str(), [i](benchmark::State& st) {
      for (auto _ : st) benchmark::DoNotOptimize(md2::expand(inputs()[i].model));
    });
    benchmark::RegisterBenchmark(("bake_frame/" + n).c_str(), [i](benchmark::State& st) {
      const md2::Model& m = inputs()[i].model;
      const uint32_t b = m.frames.size() > 1 ? 1 : 0;
      for (auto _ : st) benchmark::DoNotOptimize(md2::bake_frame(m, {0, b, 0.5f}));
    });
    benchmark::RegisterBenchmark(("write_gltf/" + n).c_str(), [i](benchmark::State& st) {
      for (auto _ : st) benchmark::DoNotOptimize(md2::write_gltf(inputs()[i].model, inputs()[i].clips, {}, {}));
    });
    for (const unsigned threads : {1u, 2u})  // the animation compressed, as --compress meshopt writes it
      benchmark::RegisterBenchmark(
          ("write_gltf_meshopt_j" + std::to_string(threads) + "/" + n).c_str(), [i, threads](benchmark::State& st) {
            md2::GltfOptions o;
            o.compression = md2::GltfCompression::meshopt;
            o.threads = threads;
            for (auto _ : st) benchmark::DoNotOptimize(md2::write_gltf(inputs()[i].model, inputs()[i].clips, {}, o));
          });
    benchmark::RegisterBenchmark(("encode_md2/" + n).c_str(), [i](benchmark::State& st) {
      for (auto _ : st) benchmark::DoNotOptimize(md2::encode(inputs()[i].model));
    });
  }
  benchmark::RegisterBenchmark("decode_pcx/sample_skin", [skin_pcx](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(md2::decode_image(skin_pcx));
  });
  benchmark::RegisterBenchmark("decode_png/sample_skin", [skin_png](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(md2::decode_image(skin_png));
  });
  benchmark::RegisterBenchmark("encode_png/sample_skin", [skin](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(md2::encode_png(skin));
  });
  if (const char* path = std::getenv("MD2_BENCH_SKIN")) register_skin(read_bytes(path));
  benchmark::RegisterBenchmark("render/sample_256", [skin](benchmark::State& st) {
    std::string why;
    auto r = md2::Renderer::create(why);
    if (!r) {
      st.SkipWithError(("no GL: " + why).c_str());
      return;
    }
    const md2::Model& m = inputs()[0].model;
    const md2::FloatFrame f = md2::decode_frame(m.frames[0]);
    const md2::Bounds b = md2::frame_bounds(m.frames[0]);
    for (auto _ : st) benchmark::DoNotOptimize(r->render(m, f, b, &skin, {}));
  });
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
