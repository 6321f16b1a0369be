// A program outside the project that uses the installed libmd2: the sample model survives an
// encode/decode round trip; prints its frame count.
#include <md2/md2.hpp>

#include <cstdio>

int main() {
  const md2::Sample sample = md2::make_sample();
  const std::vector<std::byte> bytes = md2::encode(sample.model);
  const md2::DecodeResult decoded = md2::decode(bytes);
  if (!decoded.ok() || *decoded.model != sample.model) {
    std::fprintf(stderr, "round trip failed\n");
    return 1;
  }
  std::printf("%zu\n", decoded.model->frames.size());
  return 0;
}
