#include "core/method_registry.h"

#include <stdexcept>
#include <string>

namespace vwc::core {

// The registered methods, one line each, in the order of every report and listing: each names
// the function in the method's own file that returns its entry.
#define VWC_REGISTERED_METHODS(X)                               \
  X(CombinedMethod)   /* core/methods/combined.cpp (§3.2) */   \
  X(VDisparityMethod) /* core/methods/vdisparity.cpp (§5.1) */ \
  X(RansacMethod)     /* core/methods/ransac.cpp (§5.1) */     \
  X(AdaptiveMethod)   /* core/adaptive_ground.cpp (ours) */

#define VWC_DECLARE_METHOD(entry) const GroundMethod& entry();
VWC_REGISTERED_METHODS(VWC_DECLARE_METHOD)
#undef VWC_DECLARE_METHOD

const std::vector<const GroundMethod*>& RegisteredMethods() {
#define VWC_LIST_METHOD(entry) &entry(),
  static const std::vector<const GroundMethod*> methods = {VWC_REGISTERED_METHODS(VWC_LIST_METHOD)};
#undef VWC_LIST_METHOD
  return methods;
}

const GroundMethod& MethodInfo(Method m) { return *RegisteredMethods().at(m.Index()); }

std::vector<Method> AllMethods() {
  std::vector<Method> methods;
  for (std::size_t i = 0; i < RegisteredMethods().size(); ++i)
    methods.push_back(Method(static_cast<int>(i)));
  return methods;
}

std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  for (const GroundMethod* m : RegisteredMethods()) names.emplace_back(m->name);
  return names;
}

std::string_view MethodName(Method m) { return MethodInfo(m).name; }

std::optional<Method> MethodFromName(std::string_view name) {
  for (Method m : AllMethods())
    if (MethodName(m) == name) return m;
  return std::nullopt;
}

Method MethodNamed(std::string_view name) {
  if (const std::optional<Method> m = MethodFromName(name)) return *m;
  throw std::invalid_argument("no registered ground method is named " + std::string(name));
}

}  // namespace vwc::core
