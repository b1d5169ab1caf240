// The number of fields of an aggregate struct, counted by aggregate initialisation: the most
// initialisers `T{...}` takes. For the parameter registry's coverage tests (a field added to a
// parameter struct without its declaration in the registry fails them).
#pragma once

#include <cstddef>

namespace vwc::testing {

// Converts to any field's type (never called: the count is taken in unevaluated context).
struct AnyField {
  template <typename T>
  operator T() const;
};

template <typename T, typename... Fields>
constexpr std::size_t FieldCount() {
  if constexpr (requires { T{Fields{}..., AnyField{}}; })
    return FieldCount<T, Fields..., AnyField>();
  else
    return sizeof...(Fields);
}

}  // namespace vwc::testing
