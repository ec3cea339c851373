#pragma once
// Lossless frames for recordings (record/recording.h): 8-bit RGBA pixels to PNG and back, the
// same bytes out as in.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace formsim::vision {

// `rgba`: height_px rows of width_px * 4 bytes, tightly packed. Throws formsim::Error if the
// encoder fails.
std::string encode_png_rgba(const std::uint8_t* rgba, int width_px, int height_px);

// The tightly packed pixels of a PNG of 8-bit RGBA of exactly width_px x height_px; nothing for
// anything else. The size is checked in the PNG's header before anything is decoded.
std::optional<std::vector<std::uint8_t>> decode_png_rgba(const char* png, std::size_t size,
                                                         int width_px, int height_px);

}  // namespace formsim::vision
