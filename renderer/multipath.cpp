#include "renderer/multipath.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace vwc::renderer {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;
// the nearest senders: closer than this the point-to-point form 1/d^2 breaks down
constexpr float kMinDistanceM = 0.05f;

// What a block of pixels sends and receives, structure of arrays.
struct Blocks {
  int columns = 0, rows = 0;
  std::vector<float> x, y, z;     // mean surface point, camera frame
  std::vector<float> nx, ny, nz;  // mean normal, towards the camera
  std::vector<float> flux;        // summed Phi of its pixels; 0: no surface
  std::vector<float> range_m;     // |mean point|
  std::size_t Size() const { return flux.size(); }
};

// The receivers' vector irradiance, complex, per block.
struct VectorIrradiance {
  std::vector<float> re_x, re_y, re_z, im_x, im_y, im_z;
};

bool HasLight(const DepthImage& clean, const std::vector<float>& reflectivity, std::size_t i) {
  const float z_m = clean.z_m[i];
  return clean.object_id[i] != 0 && z_m > 0 && std::isfinite(z_m) &&
         !std::isnan(reflectivity[clean.object_id[i]]);
}

// The visible surface as multipath sees it: per pixel whether it sends light back, its point
// z * ray (zero where not) and its flux Phi = rho * illumination / (fx fy |ray|^3), the light
// its solid angle intercepts.
struct Surface {
  int width_px = 0, height_px = 0;
  std::vector<char> lit;
  std::vector<float> x, y, z, flux;
};

Surface SurfaceOf(const DepthImage& clean, const MultipathSetup& s,
                  const std::vector<float>& flux_per_reflectivity) {
  Surface out{clean.width_px, clean.height_px, {}, {}, {}, {}, {}};
  const std::size_t n = clean.PixelCount();
  out.lit.resize(n);
  for (auto* a : {&out.x, &out.y, &out.z, &out.flux}) a->assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    out.lit[i] = HasLight(clean, s.reflectivity, i);
    if (!out.lit[i]) continue;
    const float z_m = clean.z_m[i];
    out.x[i] = z_m * s.rays[i].x(), out.y[i] = z_m * s.rays[i].y(), out.z[i] = z_m;
    out.flux[i] = s.reflectivity[clean.object_id[i]] * flux_per_reflectivity[i];
  }
  return out;
}

// Whether pixel i takes its shift from the even pixel of its 2 x 2 cell: both see the same object.
bool SharesItsCellsShift(const DepthImage& clean, const std::vector<char>& lit, int u, int v) {
  const std::size_t i = clean.Index(u, v), sample = clean.Index(u & ~1, v & ~1);
  return sample != i && lit[sample] && clean.object_id[sample] == clean.object_id[i];
}

// The pixels that compute their own shift, in row-major order: every lit pixel that does not
// share its cell's (the even pixels, and the others where their cell's sample sees another
// object).
std::vector<std::uint32_t> ComputingPixels(const DepthImage& clean, const Surface& surface) {
  std::vector<std::uint32_t> out;
  for (int v = 0; v < clean.height_px; ++v)
    for (int u = 0; u < clean.width_px; ++u) {
      const std::size_t i = clean.Index(u, v);
      if (surface.lit[i] && !SharesItsCellsShift(clean, surface.lit, u, v))
        out.push_back(static_cast<std::uint32_t>(i));
    }
  return out;
}

// The normal at pixel i, towards the camera, from the central differences of its neighbours on
// the same object (one-sided at an edge; facing the camera where none is left).
Eigen::Vector3f NormalAt(const DepthImage& clean, const Surface& surface, std::size_t i) {
  const int w = surface.width_px, h = surface.height_px;
  const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
  const auto point = [&](std::size_t j) {
    return Eigen::Vector3f(surface.x[j], surface.y[j], surface.z[j]);
  };
  // the neighbour on the same surface, else the pixel itself
  const auto same = [&](int nu, int nv) {
    if (nu < 0 || nv < 0 || nu >= w || nv >= h) return i;
    const std::size_t j = clean.Index(nu, nv);
    return surface.lit[j] && clean.object_id[j] == clean.object_id[i] ? j : i;
  };
  const Eigen::Vector3f du = point(same(u + 1, v)) - point(same(u - 1, v));
  const Eigen::Vector3f dv = point(same(u, v + 1)) - point(same(u, v - 1));
  Eigen::Vector3f normal = du.cross(dv);
  // no neighbour on a side: face the camera
  if (!(normal.squaredNorm() > 0)) normal = -point(i);
  normal.normalize();
  return normal.dot(point(i)) > 0 ? -normal : normal;
}

// Sums the pixels of every block: flux, and flux-weighted point (every lit pixel) and normal
// (the pixels that computed one). Each block row's pixels are summed along contiguous runs.
Blocks MakeBlocks(const Surface& surface, int block_px, int columns, int rows,
                  const std::vector<std::uint32_t>& block_of_pixel,
                  const std::vector<std::uint32_t>& computing,
                  const std::vector<Eigen::Vector3f>& normals) {
  Blocks b;
  const int w = surface.width_px;
  b.columns = columns, b.rows = rows;
  const std::size_t count = static_cast<std::size_t>(columns) * rows;
  for (auto* a : {&b.x, &b.y, &b.z, &b.nx, &b.ny, &b.nz, &b.flux, &b.range_m}) a->assign(count, 0);
  for (int v = 0; v < surface.height_px; ++v)
    for (int bu = 0; bu < columns; ++bu) {
      // the run of row v inside block (bu, v / block_px)
      const std::size_t k = static_cast<std::size_t>(v / block_px) * columns + bu;
      const std::size_t first = static_cast<std::size_t>(v) * w + bu * block_px;
      const std::size_t last = static_cast<std::size_t>(v) * w + std::min(w, (bu + 1) * block_px);
      float flux = 0, x = 0, y = 0, z = 0;
      for (std::size_t i = first; i < last; ++i) {
        const float phi = surface.flux[i];
        flux += phi, x += phi * surface.x[i], y += phi * surface.y[i], z += phi * surface.z[i];
      }
      b.flux[k] += flux, b.x[k] += x, b.y[k] += y, b.z[k] += z;
    }
  for (std::size_t c = 0; c < computing.size(); ++c) {
    const std::size_t i = computing[c], k = block_of_pixel[i];
    const float phi = surface.flux[i];
    b.nx[k] += phi * normals[c].x(), b.ny[k] += phi * normals[c].y(),
        b.nz[k] += phi * normals[c].z();
  }
  // the weighted means
  for (std::size_t k = 0; k < count; ++k) {
    if (!(b.flux[k] > 0)) continue;
    b.x[k] /= b.flux[k], b.y[k] /= b.flux[k], b.z[k] /= b.flux[k];
    const float norm = std::sqrt(b.nx[k] * b.nx[k] + b.ny[k] * b.ny[k] + b.nz[k] * b.nz[k]);
    if (norm > 0) b.nx[k] /= norm, b.ny[k] /= norm, b.nz[k] /= norm;
    b.range_m[k] = std::sqrt(b.x[k] * b.x[k] + b.y[k] * b.y[k] + b.z[k] * b.z[k]);
  }
  return b;
}

// V_P = sum_Q Phi_Q max(0, cos a_Q) / (pi d^2) e^{i k (r_Q + d)} (Q - P) / d, per receiver P.
// The inner loop over the senders is written for the vectoriser (plain arrays, selects); this
// file is compiled with reassociation allowed so that its sums vectorise.
VectorIrradiance ReceiveAll(const Blocks& b, float k_turns_per_m) {
  VectorIrradiance out;
  const std::size_t n = b.Size();
  for (auto* a : {&out.re_x, &out.re_y, &out.re_z, &out.im_x, &out.im_y, &out.im_z})
    a->assign(n, 0);
  const float *x = b.x.data(), *y = b.y.data(), *z = b.z.data();
  const float *nx = b.nx.data(), *ny = b.ny.data(), *nz = b.nz.data();
  const float *flux = b.flux.data(), *range_m = b.range_m.data();
  for (std::size_t p = 0; p < n; ++p) {
    if (!(flux[p] > 0)) continue;
    const float px = x[p], py = y[p], pz = z[p];
    float rx = 0, ry = 0, rz = 0, ix = 0, iy = 0, iz = 0;
    for (std::size_t q = 0; q < n; ++q) {
      // the direction from P to Q and its length
      const float dx = x[q] - px, dy = y[q] - py, dz = z[q] - pz;
      const float d2_raw = dx * dx + dy * dy + dz * dz;
      const float d2 =
          d2_raw > kMinDistanceM * kMinDistanceM ? d2_raw : kMinDistanceM * kMinDistanceM;
      const float d = std::sqrt(d2);
      // Q's Lambertian emission towards P: cos a_Q = n_Q . (P - Q) / d
      const float cos_q = -(nx[q] * dx + ny[q] * dy + nz[q] * dz) / d;
      // (P itself: d = 0, so cos a_Q = 0 and it sends nothing)
      const float sends = cos_q > 0 ? cos_q : 0.0f;
      const float weight = flux[q] * sends / (kPi * d2 * d);  // the 1 / d of (Q - P) / d too
      // the phase of the path camera -> Q -> P, in turns
      float sin_phase = 0, cos_phase = 0;
      SinCosTurns(k_turns_per_m * (range_m[q] + d), sin_phase, cos_phase);
      const float w_cos = weight * cos_phase, w_sin = weight * sin_phase;
      rx += w_cos * dx, ry += w_cos * dy, rz += w_cos * dz;
      ix += w_sin * dx, iy += w_sin * dy, iz += w_sin * dz;
    }
    out.re_x[p] = rx, out.re_y[p] = ry, out.re_z[p] = rz;
    out.im_x[p] = ix, out.im_y[p] = iy, out.im_z[p] = iz;
  }
  return out;
}

// The receivers' field along image row v, per block column: interpolated between the two block
// rows around it, the blocks without a surface left out (their weight 0). Seven values per block
// column: the six components of V and the weight.
constexpr int kFieldValues = 7;
void FieldRow(const Blocks& b, const VectorIrradiance& V, int block_px, int v,
              std::vector<float>& row) {
  const float fv = (v + 0.5f) / block_px - 0.5f;
  const int v0 = static_cast<int>(FloorSmall(fv));
  const float tv = fv - v0;
  row.assign(static_cast<std::size_t>(b.columns) * kFieldValues, 0.0f);
  for (int dv = 0; dv < 2; ++dv) {
    const int bv = std::clamp(v0 + dv, 0, b.rows - 1);
    const float w_row = dv ? tv : 1 - tv;
    for (int bu = 0; bu < b.columns; ++bu) {
      const std::size_t k = static_cast<std::size_t>(bv) * b.columns + bu;
      const float w = b.flux[k] > 0 ? w_row : 0.0f;
      float* out = &row[static_cast<std::size_t>(bu) * kFieldValues];
      out[0] += w * V.re_x[k], out[1] += w * V.re_y[k], out[2] += w * V.re_z[k];
      out[3] += w * V.im_x[k], out[4] += w * V.im_y[k], out[5] += w * V.im_z[k];
      out[6] += w;
    }
  }
}

}  // namespace

Multipath::Multipath(MultipathSetup setup) : s_(std::move(setup)) {
  const std::size_t n = static_cast<std::size_t>(s_.width_px) * s_.height_px;
  if (s_.block_px < 1 || s_.width_px < 1 || s_.height_px < 1)
    throw std::invalid_argument("Multipath: the image and block_px must be at least 1 pixel");
  if (s_.rays.size() != n || s_.illumination.size() != n)
    throw std::invalid_argument("Multipath: one ray and one illumination value per pixel");
  // per pixel: Phi / rho, and its block
  block_columns_ = (s_.width_px + s_.block_px - 1) / s_.block_px;
  block_rows_ = (s_.height_px + s_.block_px - 1) / s_.block_px;
  const double flux_scale = 1.0 / (s_.fx_px * s_.fy_px);
  flux_per_reflectivity_.resize(n);
  block_of_pixel_.resize(n);
  for (int v = 0; v < s_.height_px; ++v)
    for (int u = 0; u < s_.width_px; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * s_.width_px + u;
      flux_per_reflectivity_[i] =
          static_cast<float>(s_.illumination[i] * flux_scale / std::pow(s_.rays[i].norm(), 3));
      block_of_pixel_[i] =
          static_cast<std::uint32_t>((v / s_.block_px) * block_columns_ + u / s_.block_px);
    }
}

std::vector<float> Multipath::RangeShiftM(const DepthImage& clean) const {
  const MultipathSetup& s = s_;
  std::vector<float> shift_m(clean.PixelCount(), 0.0f);
  // the surface, the pixels that compute their own shift and their normals
  const Surface surface = SurfaceOf(clean, s, flux_per_reflectivity_);
  const std::vector<std::uint32_t> computing = ComputingPixels(clean, surface);
  std::vector<Eigen::Vector3f> normals(computing.size());
  for (std::size_t c = 0; c < computing.size(); ++c)
    normals[c] = NormalAt(clean, surface, computing[c]);
  // the blocks, and what every block receives
  const Blocks blocks = MakeBlocks(surface, s.block_px, block_columns_, block_rows_,
                                   block_of_pixel_, computing, normals);
  const float k_turns_per_m = static_cast<float>(s.modulation_frequency_hz / kSpeedOfLight_m_s);
  const VectorIrradiance V = ReceiveAll(blocks, k_turns_per_m);
  // per computing pixel: q = (n . V) e^{-i k r} / E_dir, shift = arg(1 + q) / (2 k)
  std::vector<float> field;
  int field_row = -1;
  for (std::size_t c = 0; c < computing.size(); ++c) {
    const std::size_t i = computing[c];
    const int u = static_cast<int>(i % clean.width_px), v = static_cast<int>(i / clean.width_px);
    if (v != field_row) FieldRow(blocks, V, s.block_px, v, field), field_row = v;
    // the field between the two block columns around u
    const float fu = (u + 0.5f) / s.block_px - 0.5f;
    const int u0 = static_cast<int>(FloorSmall(fu));
    const float tu = fu - u0;
    const float* a =
        &field[static_cast<std::size_t>(std::clamp(u0, 0, blocks.columns - 1)) * kFieldValues];
    const float* b =
        &field[static_cast<std::size_t>(std::clamp(u0 + 1, 0, blocks.columns - 1)) * kFieldValues];
    float f[kFieldValues];
    for (int j = 0; j < kFieldValues; ++j) f[j] = (1 - tu) * a[j] + tu * b[j];
    if (!(f[6] > 0)) continue;
    // E_dir = illumination cos(theta) / r^2, and n . V over it
    const float range_m = std::sqrt(surface.x[i] * surface.x[i] + surface.y[i] * surface.y[i] +
                                    surface.z[i] * surface.z[i]);
    const float cos_theta = std::clamp(clean.cos_incidence[i], 0.0f, 1.0f);
    const float e_dir = s.illumination[i] * cos_theta / (range_m * range_m) * f[6];
    if (!(e_dir > 0)) continue;
    const Eigen::Vector3f& n = normals[c];
    const float e_re = (n.x() * f[0] + n.y() * f[1] + n.z() * f[2]) / e_dir;
    const float e_im = (n.x() * f[3] + n.y() * f[4] + n.z() * f[5]) / e_dir;
    float sin_r = 0, cos_r = 0;
    SinCosTurns(-k_turns_per_m * range_m, sin_r, cos_r);
    const float q_re = e_re * cos_r - e_im * sin_r, q_im = e_re * sin_r + e_im * cos_r;
    // the phase of 1 + q over the round trip's 2 k
    shift_m[i] = Atan2(q_im, 1 + q_re) / (4 * kPi * k_turns_per_m);
  }
  // the other pixels take the shift of their cell's even pixel
  for (int v = 0; v < clean.height_px; ++v)
    for (int u = 0; u < clean.width_px; ++u)
      if (SharesItsCellsShift(clean, surface.lit, u, v))
        shift_m[clean.Index(u, v)] = shift_m[clean.Index(u & ~1, v & ~1)];
  return shift_m;
}

}  // namespace vwc::renderer
