// Parts of vwc built as modules (shared objects) and opened on first use: PCD reading (PCL's io).
// Its libraries bring in ~50 more shared objects (VTK, OpenNI, boost) whose loading cost every
// start of every vwc process about 38 ms before `main`; now only a process that reads a PCD pays
// it, when it does. (Mesh import was the other module, with VTK; it is our own code now.)
#pragma once

#include <stdexcept>
#include <string>

namespace vwc::scenes {

// The module lib<name>.so from the build tree (VWC_MODULE_DIR) or, for a moved build, from the
// folder of the running executable; opened once, for the life of the process. Throws
// std::runtime_error naming the module and why it cannot be opened.
void* OpenModule(const std::string& name);

// A function of a module; throws std::runtime_error if it is missing.
void* ModuleFunction(void* module, const std::string& module_name, const char* function);

template <typename F>
F ModuleFunction(const std::string& module_name, const char* function) {
  return reinterpret_cast<F>(ModuleFunction(OpenModule(module_name), module_name, function));
}

}  // namespace vwc::scenes
