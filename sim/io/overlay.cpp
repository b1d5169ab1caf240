#include "sim/io/overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "sim/io/png_io.h"

namespace vwc::sim {

namespace {

// Brightness falls with depth so that the shape stays readable (1 at 0.2 m, 0.35 at 5 m).
double Shade(float z_m) { return std::clamp(1.0 - 0.13 * (z_m - 0.2), 0.35, 1.0); }

// An OpenCV BGR image as an RGB PNG (libpng, sim/io/png_io.h: no OpenCV codecs to load).
std::string EncodeBgr(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const std::vector<std::uint8_t> bytes(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
  return EncodePngRgb(rgb.cols, rgb.rows, bytes);
}

std::string Encode(const cv::Mat& bgr, int scale) {
  cv::Mat big;
  cv::resize(bgr, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return EncodeBgr(big);
}

void DrawLine(cv::Mat& img, const core::HoughLine& line, const cv::Scalar& color, int thickness) {
  const double rows = img.rows;
  cv::line(img, cv::Point2d(line.XAtRow(0), 0), cv::Point2d(line.XAtRow(rows - 1), rows - 1), color,
           thickness, cv::LINE_AA);
}

// An OpenCV BGR image as RGB bytes.
RgbImage RgbOf(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return {rgb.cols, rgb.rows, std::vector<std::uint8_t>(rgb.data, rgb.data + rgb.total() * 3)};
}

cv::Mat OverlayBgr(const core::GroundDetectionResult& r) {
  const core::OrganizedCloud& o = r.organized;
  cv::Mat img(o.height_px, o.width_px, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int row = 0; row < o.height_px; ++row)
    for (int col = 0; col < o.width_px; ++col) {
      const std::size_t px = static_cast<std::size_t>(row) * o.width_px + col;
      const std::int32_t i = o.point[px];
      if (i < 0) continue;  // no return: uncoloured
      const double s = Shade(o.z_m[px]);
      const bool floor = r.labels[i] == core::PointLabel::kFloor;
      img.at<cv::Vec3b>(row, col) = floor ? cv::Vec3b(0, static_cast<uchar>(220 * s), 0)
                                          : cv::Vec3b(0, 0, static_cast<uchar>(230 * s));
    }
  return img;
}

cv::Mat ErrorOverlayBgr(const core::OrganizedCloud& o, const std::vector<core::PointLabel>& labels,
                        const std::vector<bool>& floor_truth) {
  cv::Mat img(o.height_px, o.width_px, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int row = 0; row < o.height_px; ++row)
    for (int col = 0; col < o.width_px; ++col) {
      const std::size_t px = static_cast<std::size_t>(row) * o.width_px + col;
      const std::int32_t i = o.point[px];
      if (i < 0 || !std::isfinite(o.z_m[px])) continue;  // no return: uncoloured
      const double s = Shade(o.z_m[px]);
      const bool said = labels[i] == core::PointLabel::kFloor, truth = floor_truth[i];
      // BGR: green hit, magenta false floor, yellow missed floor, grey the rest
      const cv::Vec3b colour = said && truth    ? cv::Vec3b(0, 220, 0)
                               : said && !truth ? cv::Vec3b(230, 0, 230)
                               : truth          ? cv::Vec3b(0, 230, 230)
                                                : cv::Vec3b(150, 150, 150);
      img.at<cv::Vec3b>(row, col) = colour * s;
    }
  return img;
}

// The counts as grey levels on a log scale, so that sparse rows show (1 -> 64, 255 -> 255).
cv::Mat VDisparityGreyBgr(const core::VDisparityMap& m) {
  cv::Mat grey(m.rows, m.bins, CV_8U);
  for (int row = 0; row < m.rows; ++row)
    for (int bin = 0; bin < m.bins; ++bin) {
      const int c = m.At(row, bin);
      grey.at<uchar>(row, bin) =
          c == 0 ? 0 : static_cast<uchar>(64 + 191 * std::log(c) / std::log(255.0));
    }
  cv::Mat img;
  cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
  return img;
}

}  // namespace

RgbImage OverlayRgb(const core::GroundDetectionResult& result) { return RgbOf(OverlayBgr(result)); }

RgbImage ErrorOverlayRgb(const core::OrganizedCloud& image,
                         const std::vector<core::PointLabel>& labels,
                         const std::vector<bool>& floor_truth) {
  return RgbOf(ErrorOverlayBgr(image, labels, floor_truth));
}

RgbImage VDisparityGreyRgb(const core::VDisparityMap& map) {
  if (map.rows == 0) return {};
  return RgbOf(VDisparityGreyBgr(map));
}

std::string OverlayPng(const core::GroundDetectionResult& r, int scale) {
  return Encode(OverlayBgr(r), scale);
}

std::string ErrorOverlayPng(const core::OrganizedCloud& o,
                            const std::vector<core::PointLabel>& labels,
                            const std::vector<bool>& floor_truth, int scale) {
  return Encode(ErrorOverlayBgr(o, labels, floor_truth), scale);
}

std::string VDisparityPng(const core::GroundDetectionResult& r, int scale) {
  const core::VDisparityMap& m = r.vdisparity;
  if (m.rows == 0) return Encode(cv::Mat(1, 256, CV_8UC3, cv::Scalar(0, 0, 0)), scale);
  cv::Mat img = VDisparityGreyBgr(m);
  cv::resize(img, img, cv::Size(), scale, scale, cv::INTER_NEAREST);
  const double s = scale;
  auto scaled = [s](core::HoughLine l) {
    l.rho_px *= s;
    return l;
  };
  // the ten strongest Hough lines, thin and grey, so that the map stays visible beneath
  for (std::size_t i = 0; i < std::min<std::size_t>(10, r.line.lines.size()); ++i)
    DrawLine(img, scaled(r.line.lines[i]), {90, 90, 90}, 1);
  // the window: its border-crossing bounds on the top and bottom rows
  const core::LineWindow& w = r.line.window;
  const double bottom = img.rows - 1;
  const cv::Scalar orange(255, 140, 0);
  cv::line(img, cv::Point2d(w.top_min * s, 0), cv::Point2d(w.bottom_min * s, bottom), orange, 1,
           cv::LINE_AA);
  cv::line(img, cv::Point2d(w.top_max * s, 0), cv::Point2d(w.bottom_max * s, bottom), orange, 1,
           cv::LINE_AA);
  if (r.line.chosen) DrawLine(img, scaled(*r.line.chosen), {0, 220, 0}, 2);
  return EncodeBgr(img);
}

}  // namespace vwc::sim
