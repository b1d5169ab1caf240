// What a renderer sees along each pixel's ray, before the sensor's noise: clean linear depth,
// the cosine of the incidence angle and the object hit. Native sensor orientation, row-major,
// with the lens distortion of the profile applied (pixel (u, v) looks along PixelRay(K, (u, v))).
#pragma once

#include <cstdint>
#include <vector>

namespace vwc::renderer {

struct DepthImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> z_m;            // depth along the optical axis; NaN where nothing is hit
  std::vector<float> cos_incidence;  // |cos| of the angle between ray and surface normal
  std::vector<std::uint16_t> object_id;  // SceneObject::id, 0 where nothing is hit

  DepthImage() = default;
  DepthImage(int width, int height);
  std::size_t Index(int u, int v) const { return static_cast<std::size_t>(v) * width_px + u; }
  std::size_t PixelCount() const { return z_m.size(); }
};

}  // namespace vwc::renderer
