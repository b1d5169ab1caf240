// A ground method as the rest of the code names it: a handle into the method registry
// (core/method_registry.h), and the state a method keeps from frame to frame of a sequence.
#pragma once

#include <any>
#include <optional>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

namespace vwc::core {

// A registered ground method: cheap to copy, compared by identity. Its index is its place in the
// registry, the order of every report and listing.
class Method {
 public:
  constexpr Method() = default;  // the first registered method: the thesis's `combined`
  constexpr int Index() const { return index_; }
  friend constexpr bool operator==(Method, Method) = default;

 private:
  friend std::vector<Method> AllMethods();
  explicit constexpr Method(int index) : index_(index) {}
  int index_ = 0;
};

// The method that runs when none is chosen: the first registered, the thesis's `combined`.
constexpr Method DefaultMethod() { return Method(); }
// Every registered method, in the registry's order (§5.1's three, then ours).
std::vector<Method> AllMethods();
// Their names in that order, e.g. for a command line's --method choices.
std::vector<std::string> MethodNames();
// A method's name, as reports, params files and --method spell it.
std::string_view MethodName(Method m);
// The method of that name, if one is registered.
std::optional<Method> MethodFromName(std::string_view name);
// The method of that name; a name that none has is a programming error (std::invalid_argument).
Method MethodNamed(std::string_view name);

// What a method keeps from one frame of a sequence to the next (adaptive: its FloorTracker);
// the stateless methods leave it empty. Keep one per (sequence, method) and pass it with each
// frame in order: a method finds its own state here, made on its first frame (another type's
// state is replaced). Reset() starts a new sequence.
class MethodState {
 public:
  template <class T>
  T& Get() {
    if (value_.type() != typeid(T)) value_.emplace<T>();
    return std::any_cast<T&>(value_);
  }
  void Reset() { value_.reset(); }
  bool Empty() const { return !value_.has_value(); }

 private:
  std::any value_;
};

}  // namespace vwc::core
