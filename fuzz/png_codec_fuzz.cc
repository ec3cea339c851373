// vision::decode_png_rgba (the frames of a recording, which `formsim replay` reads from a user's
// file) on two kinds of input: bytes that start with the PNG signature are decoded as they are, at
// the size their header claims (when at most 256 x 256); anything else picks a small image, encodes
// it with encode_png_rgba and corrupts a few bytes of the result (so the decoder sees well-formed
// chunk streams gone wrong, not only junk). Checks: a decoded frame has exactly the size asked
// for, and an uncorrupted PNG decodes to the pixels it was made from.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "vision/png_codec.h"

namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

void check_size(const std::optional<std::vector<std::uint8_t>>& out, int w, int h) {
  if (out && out->size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace formsim::vision;
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 24 && std::memcmp(data, kSignature, 8) == 0) {
    const std::uint32_t w = be32(data + 16), h = be32(data + 20);
    const int dw = w >= 1 && w <= 256 ? static_cast<int>(w) : 8;
    const int dh = h >= 1 && h <= 256 ? static_cast<int>(h) : 8;
    check_size(decode_png_rgba(reinterpret_cast<const char*>(data), size, dw, dh), dw, dh);
    return 0;
  }

  FuzzedDataProvider in(data, size);
  const int w = in.ConsumeIntegralInRange(1, 32), h = in.ConsumeIntegralInRange(1, 32);
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  for (auto& b : px) b = in.ConsumeIntegral<std::uint8_t>();
  std::string png = encode_png_rgba(px.data(), w, h);
  const int flips = in.ConsumeIntegralInRange(0, 4);
  for (int i = 0; i < flips; ++i) {
    const std::size_t at = in.ConsumeIntegralInRange<std::size_t>(0, png.size() - 1);
    png[at] = static_cast<char>(in.ConsumeIntegral<std::uint8_t>());
  }
  const bool cut = in.ConsumeBool();
  if (cut) png.resize(in.ConsumeIntegralInRange<std::size_t>(0, png.size() - 1));
  const auto out = decode_png_rgba(png.data(), png.size(), w, h);
  check_size(out, w, h);
  if (flips == 0 && !cut && (!out || *out != px)) __builtin_trap();  // untouched: byte for byte
  return 0;
}
