#include "renderer/depth_image.h"

#include <limits>

namespace vwc::renderer {

DepthImage::DepthImage(int width, int height)
    : width_px(width),
      height_px(height),
      z_m(static_cast<std::size_t>(width) * height, std::numeric_limits<float>::quiet_NaN()),
      cos_incidence(static_cast<std::size_t>(width) * height, 0.0f),
      object_id(static_cast<std::size_t>(width) * height, 0) {}

}  // namespace vwc::renderer
