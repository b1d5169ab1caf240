// PNG images as the project writes them (DESIGN.md): depth as 16-bit millimetres, labels as
// indexed (palette) PNG, ids as 16-bit grey. Encoded in memory, deterministic.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vwc::sim {

using Rgb = std::array<std::uint8_t, 3>;

std::string EncodePngGray16(int width, int height, const std::vector<std::uint16_t>& pixels);
std::string EncodePngIndexed(int width, int height, const std::vector<std::uint8_t>& indices,
                             const std::vector<Rgb>& palette);
std::string EncodePngRgb(int width, int height, const std::vector<std::uint8_t>& rgb);

// Depth in metres to 16-bit millimetres; NaN and non-positive -> 0 (no data).
std::vector<std::uint16_t> DepthToMillimetres(const std::vector<float>& z_m);

// The colours of the semantic classes in label images (index = scenes::SemanticClass value).
const std::vector<Rgb>& ClassPalette();

}  // namespace vwc::sim
