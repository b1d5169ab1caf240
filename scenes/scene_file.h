// The YAML scene format and the built-in library (scenes/library/*.yaml).
// The format is documented in scenes/FORMAT.md.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/input/input_checks.h"
#include "scenes/scene.h"

namespace vwc::scenes {

// A rejected scene file. what() is the one message a user sees:
//   FILE:LINE:COL: field: what is wrong
class SceneError : public input::InputError {
 public:
  using input::InputError::InputError;
};

// Parses scene text; `file_name` is used in messages and to resolve relative mesh paths.
Scene ParseScene(const std::string& yaml_text, const std::filesystem::path& file_name);

// Reads and parses a scene file. Throws SceneError.
Scene LoadSceneFile(const std::filesystem::path& path);

struct LibraryEntry {
  std::string name;
  std::string description;
  std::filesystem::path path;
};

// The folder holding the built-in library (set at build time, overridable with $VWC_SCENE_LIBRARY).
std::filesystem::path LibraryDir();

// Every scene in the library, sorted by name.
std::vector<LibraryEntry> ListLibrary();

// A library name ("office_clutter") or a path to a scene file. Throws SceneError.
Scene LoadScene(const std::string& name_or_path);

}  // namespace vwc::scenes
