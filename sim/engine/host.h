// What the window module (vwc_window, opened on first use by `vwc sim`) may ask of the vwc
// process: the device's snapshots and its controls, and the few jobs that need the workbench's
// code (writing a PNG, listing the library). Virtual only, so that the module links none of it;
// the implementation is the Engine (sim/engine/engine.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/engine/script.h"
#include "sim/engine/snapshot.h"

namespace vwc::sim::window {

// What the keys ask of the user in walk mode (panel 8); rates are applied per device frame.
struct WalkInput {
  double forward_m_s = 0;  // + forward along the heading
  double turn_deg_s = 0;   // + counter-clockwise (the yaw of scenes::DeviceKeyframe)
  double tilt_deg_s = 0;   // + looks further down
  double roll_deg_s = 0;   // + the display's right edge down
};

class Host {
 public:
  virtual ~Host() = default;

  // The latest snapshot (a mutex-swapped shared_ptr: never waits for the device).
  virtual std::shared_ptr<const Snapshot> Latest() const = 0;

  // --- play controls (panel 7)
  virtual void SetPlaying(bool playing) = 0;
  virtual void SetSpeed(double speed) = 0;  // 0.1-10, 0: as fast as possible
  virtual void StepFrame() = 0;             // one frame, when paused
  virtual void Restart() = 0;
  // Headless only: runs `frames` device frames and returns when they are done (deterministic).
  virtual void AdvanceFrames(int frames) = 0;

  // --- the scene, the method, the sensor
  virtual std::vector<std::string> LibraryScenes() const = 0;
  virtual void OpenScene(const std::string& name_or_path) = 0;  // errors go to status.message
  virtual void SetMethod(const std::string& name) = 0;
  virtual void SetWindowMode(const std::string& name) = 0;
  virtual void SetTiming(const std::string& name) = 0;
  virtual void SetSeed(std::uint64_t seed) = 0;
  virtual void SetNoise(bool on) = 0;
  // A field of Snapshot::params by name; false for an unknown name.
  virtual bool SetParam(const std::string& name, double value) = 0;
  virtual void ResetParams() = 0;

  // --- walk mode (panel 8)
  virtual void SetWalking(bool on) = 0;
  virtual void SetWalkInput(const WalkInput& input) = 0;
  virtual void SetWalkHeight(double height_m) = 0;
  // Writes every frame's pose since the start as a scene file `vwc eval` accepts; returns an
  // empty string or the error.
  virtual std::string RecordWalk(const std::string& path) = 0;

  // --- hearing (panel 9)
  virtual void SetAudio(bool muted, double volume) = 0;
  // The vibrator also heard as a short low buzz while it is on (off by default).
  virtual void SetBuzz(bool on) = 0;

  // --- helpers
  // Writes an RGB image (top row first) as a PNG, atomically; returns "" or the error.
  virtual std::string WritePng(const std::string& path, int width_px, int height_px,
                               const std::vector<std::uint8_t>& rgb) = 0;
  // Writes text to a file, atomically; returns "" or the error.
  virtual std::string WriteText(const std::string& path, const std::string& text) = 0;
};

// What `vwc sim` asks of the window.
struct WindowOptions {
  int width_px = 1600, height_px = 900;
  bool headless = false;   // --screenshot or --bench: fixed steps, no ini file, exit at the end
  std::string screenshot;  // write the window as a PNG at the end
  std::string state_json;  // write what the window showed (panel rectangles, pose, frames)
  double seconds = 4;      // how long the headless run simulates
  bool bench = false;      // print the UI frame times as one JSON line
  std::vector<ScriptEvent> script;  // the --script file's events, checked (script.h)
  std::string script_name;          // its name, for messages
  std::string ini_path;             // the layout file (interactive runs)
  std::string params_path;          // the edited parameter values kept between runs; "": not kept
};

// The module's entry: runs the window until it is closed (or the headless run ends). Returns the
// exit status; on failure `error` says why (no display, no OpenGL 3.3, a bad script line).
extern "C" int vwc_window_run(const WindowOptions* options, Host* host, std::string* error);

}  // namespace vwc::sim::window
