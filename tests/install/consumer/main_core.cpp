// A decode-only program outside the project that uses the installed libmd2-core (the core
// alone: no image, glTF or GL library): the sample's bytes decode, every engine loads them;
// prints the frame count.
#include <md2/core.hpp>

#include <cstdio>

int main() {
  const std::vector<std::byte> bytes = md2::encode(md2::make_sample().model);
  const md2::DecodeResult decoded = md2::decode(bytes);
  if (!decoded.ok()) return 1;
  for (const md2::EngineVerdict& e : decoded.engines)
    if (e.outcome != md2::EngineOutcome::loads) return 1;
  std::printf("%zu\n", decoded.model->frames.size());
  return 0;
}
