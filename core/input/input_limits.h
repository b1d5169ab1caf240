// The documented limits of every input vwc reads (docs/limits-and-errors.md). Each is checked
// before anything is allocated for the input, so a hostile file is refused at once instead of
// exhausting memory or time. They are far above anything the workbench itself writes.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vwc::input {

inline constexpr std::uintmax_t kMiB = 1024 * 1024;

// Text inputs read whole: scene and profile YAML, frames.json, baselines, reports, manifests.
inline constexpr std::uintmax_t kMaxTextFileBytes = 64 * kMiB;  // bytes
// JSON nesting: our files nest 6 deep; nlohmann's recursion would overflow the stack far deeper.
inline constexpr int kMaxJsonDepth = 64;  // levels of [ and {
// Mesh files (OBJ, PLY) of a scene's `mesh` objects.
inline constexpr std::uintmax_t kMaxMeshFileBytes = 512 * kMiB;  // bytes
inline constexpr std::size_t kMaxMeshVertices = 10'000'000;      // vertices
inline constexpr std::size_t kMaxMeshTriangles = 20'000'000;     // triangles after splitting
inline constexpr std::size_t kMaxPolygonVertices = 1'000;        // corners of one face
inline constexpr double kMaxCoordinate = 1e6;  // |x|, |y|, |z| of a mesh vertex, file units
// PCD files (frames, recordings, --cloud).
inline constexpr std::uintmax_t kMaxPcdFileBytes = 1024 * kMiB;  // bytes on disk
inline constexpr std::size_t kMaxPcdPoints = 20'000'000;         // WIDTH x HEIGHT
inline constexpr std::size_t kMaxPcdFields = 256;                // FIELDS entries
inline constexpr std::size_t kMaxPcdCount = 1'024;               // COUNT of one field
inline constexpr std::uintmax_t kMaxPcdDataBytes = 1024 * kMiB;  // points x point size, unpacked
// Images: a side of a depth PNG (checked from its header, before decoding), an --size, a camera's
// width_px / height_px (sensor profile, frames.json, --intrinsics, core's IntrinsicsProblem).
inline constexpr int kMaxImageSidePx = 4'096;                     // pixels
inline constexpr std::uintmax_t kMaxImageFileBytes = 256 * kMiB;  // bytes of a PNG
// A folder of frames (frames.json "frames"), and a preview's length.
inline constexpr std::size_t kMaxFrames = 1'000'000;  // frames of one folder
inline constexpr double kMaxTimestampS = 1e7;         // seconds (115 days) of a frame's time
inline constexpr double kMaxAudioSeconds = 86'400;    // `vwc audio --seconds`, one day
// A preview's sound: at most this long whatever the frames' timestamps say (48 kHz stereo float
// in memory: 1.4 GB), and no gap between two frames of a folder longer than kMaxFrameGapS.
inline constexpr double kMaxPreviewSeconds = 3'600;  // seconds of a WAV, one hour
inline constexpr double kMaxFrameGapS = 60;          // seconds between a frame and the next
// Names that become parts of output file names (scenes, recordings, report pictures): a file-name
// component of [A-Za-z0-9._-], not starting with '.', at most this long.
inline constexpr std::size_t kMaxNameChars = 64;       // a scene's or a recording's name
inline constexpr std::size_t kMaxFileNameChars = 255;  // one component of a path in a report
// The world of a scene: every vertex and the trajectory within +-this of the origin in x, y and
// z, so that the hazard truth's 2 cm map of the device's reach stays within memory.
inline constexpr double kMaxWorldExtentM = 100;  // metres from the origin
// Images the pipeline holds per pixel (a depth PNG, a cloud's --size or intrinsics, a sensor
// profile): at most kMaxSensorSidePx a side and kMaxSensorPixels in all, and an unorganized cloud
// of N points at most max(kMinImagePixels, kMaxPixelsPerPoint * N) pixels.
inline constexpr int kMaxSensorSidePx = 4'096;              // pixels a side
inline constexpr std::size_t kMaxSensorPixels = 4'194'304;  // pixels (2048 x 2048)
inline constexpr std::size_t kMinImagePixels = 1'048'576;   // pixels any cloud may ask for
inline constexpr std::size_t kMaxPixelsPerPoint = 256;      // pixels per point beyond that

}  // namespace vwc::input
