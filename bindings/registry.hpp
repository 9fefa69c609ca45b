// Each bind_*.cpp registers its part of the module here, so adding a binding file needs
// no edit elsewhere (CMake globs bindings/*.cpp).
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <vector>

namespace mt_bind {

using Binder = std::function<void(pybind11::module_&)>;

inline std::vector<Binder>& binders() {
  static std::vector<Binder> list;
  return list;
}

struct Register {
  explicit Register(Binder b) { binders().push_back(std::move(b)); }
};

}  // namespace mt_bind
