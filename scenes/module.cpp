#include "scenes/module.h"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>

namespace vwc::scenes {

namespace {

namespace fs = std::filesystem;

// Where the modules are: beside the binaries of the build tree, else beside this executable.
fs::path ModuleFile(const std::string& name) {
  const std::string file = "lib" + name + ".so";
  const fs::path built = fs::path(VWC_MODULE_DIR) / file;
  std::error_code ec;
  if (fs::exists(built, ec)) return built;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? built : self.parent_path() / file;
}

}  // namespace

void* OpenModule(const std::string& name) {
  const fs::path file = ModuleFile(name);
  // dlopen keeps one handle per file; RTLD_LOCAL keeps the module's libraries to itself
  void* const module = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr)
    throw std::runtime_error("vwc's module " + name + " cannot be opened (" + ::dlerror() +
                             "); rebuild vwc (the module is built beside it)");
  return module;
}

void* ModuleFunction(void* module, const std::string& module_name, const char* function) {
  void* const f = ::dlsym(module, function);
  if (f == nullptr)
    throw std::runtime_error("vwc's module " + module_name + " lacks " + function +
                             " (an old build? rebuild vwc)");
  return f;
}

}  // namespace vwc::scenes
