// Each bind_*.cpp registers its part of the module here, so adding a binding file needs
// no edit elsewhere (CMake globs bindings/*.cpp). Static initialisation order across files
// is unspecified, so a binder carries an order: base classes (order 0) are bound before
// the classes derived from them (default 100).
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <utility>
#include <vector>

namespace mt_bind {

using Binder = std::function<void(pybind11::module_&)>;

inline std::vector<std::pair<int, Binder>>& binders() {
  static std::vector<std::pair<int, Binder>> list;
  return list;
}

struct Register {
  explicit Register(Binder b, int order = 100) { binders().emplace_back(order, std::move(b)); }
};

}  // namespace mt_bind
