// The window's panels (issue 12): one function each, drawing from a snapshot of the latest
// results (sim/engine/snapshot.h) and the UI's own state; controls go to the Host.
#pragma once

#include <imgui.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "sim/engine/host.h"
#include "sim/engine/snapshot.h"
#include "sim/window/canvas_cache.h"
#include "sim/window/gl_functions.h"

namespace vwc::sim::window {

// A texture per image name, uploaded again only when its frame changes.
class Textures {
 public:
  explicit Textures(const GlFunctions& gl) : gl_(gl) {}
  ~Textures();
  // The texture of `name` holding `rgb` (width x height, top row first), made or updated when
  // `version` differs from the last upload; `rgb` may be RGBA (width x height x 4 bytes).
  ImTextureID Get(const std::string& name, long version, int width_px, int height_px,
                  const std::vector<std::uint8_t>& rgb);

 private:
  struct Entry {
    unsigned id = 0;
    long version = -1;
  };
  const GlFunctions& gl_;
  std::map<std::string, Entry> entries_;
};

// Where the polar plot was drawn (for the pixel probes of the tests).
struct PolarPlotGeometry {
  float centre_x = 0, centre_y = 0, radius_px = 0;
  double max_m = 4;
};

struct UiState {
  DeviceViewMode view_mode = DeviceViewMode::kLabels;
  int scrub = -1;  // the frame shown: an index into Snapshot::recent, -1 the latest
  // the world view's camera: orbit about a target, following the user unless panned
  bool follow = true;
  float orbit_yaw_deg = -120, orbit_pitch_deg = 40, distance_m = 6;
  Eigen::Vector3f target_m = Eigen::Vector3f::Zero();
  bool show_help = false;
  std::set<std::string> keys_held;  // the walk keys (script or keyboard)
  std::string scene_path;           // the scene picker's text field
  std::string record_path = "walk.yaml";
  std::string notice;         // the last UI notice (a screenshot written, a walk recorded)
  std::string params_notice;  // why the kept parameters were not used (a damaged file)
  bool screenshot_requested = false;
  bool headless = false;
  double ui_time_s = 0;  // the UI's clock (fixed steps when headless), for the radar animation
  // where things were drawn, for --state
  std::map<std::string, std::array<float, 4>> panel_rects;  // x, y, w, h
  std::array<float, 4> device_image_rect{};                 // x0, y0, x1, y1
  std::array<PolarPlotGeometry, 2> polar;                   // the CPH, the truth
  Textures* textures = nullptr;
  CanvasCache* canvases = nullptr;  // the panels' pictures kept between frames
  ImU32 background = 0;             // the window's clear colour (ImGui's window background)
};

// The frame the panels show: the scrubbed one, else the latest (null before the first).
const FrameView* ShownFrame(const Snapshot& s, const UiState& ui);

// Fixed window layout as fractions of the display (x, y, w, h), the same in every run.
struct PanelLayout {
  const char* name;
  float x, y, w, h;
};
const std::vector<PanelLayout>& DefaultLayout();
// Begins the panel's window at its default place (always when headless, else on first use).
bool BeginPanel(const char* name, UiState& ui);
void EndPanel(const char* name, UiState& ui);

void DrawWorldPanel(const Snapshot& s, UiState& ui);
void DrawDeviceViewPanel(const Snapshot& s, UiState& ui);
void DrawVDisparityPanel(const Snapshot& s, UiState& ui);
void DrawPolarPanel(const Snapshot& s, UiState& ui);
void DrawMapPanel(const Snapshot& s, UiState& ui);
void DrawTimelinePanel(const Snapshot& s, UiState& ui);
void DrawControlsPanel(const Snapshot& s, UiState& ui, Host& host);
void DrawHelpOverlay(UiState& ui);

// The colour of a semantic class in the world view and the map.
ImU32 ClassColour(std::uint8_t semantic, float shade = 1.0f, int alpha = 255);

}  // namespace vwc::sim::window
