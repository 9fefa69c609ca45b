// Each bind_*.cpp registers its part of the module here, so adding a binding file needs
// no edit elsewhere (CMake globs bindings/*.cpp). Static initialisation order across files
// is unspecified (and changes with unity batches), so a binder carries an order and its
// file: binders run by order, then by file name, the same on every build. Base classes
// (order 0) are bound before the classes derived from them (default 100), and the types a
// function takes before the function (so that its signature names them). The bindings
// compile as one unity source (CMakeLists.txt), so each file names its Register object after
// itself (register_<file>) and its file-local helpers uniquely.
#pragma once

#include <pybind11/pybind11.h>

#include <algorithm>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

namespace mt_bind {

using Binder = std::function<void(pybind11::module_&)>;

struct Entry {
  int order;
  std::string file;
  Binder bind;
};

inline std::vector<Entry>& binders() {
  static std::vector<Entry> list;
  return list;
}

struct Register {
  // file: the registering source file (the call site's, by GCC's and Clang's builtin).
  explicit Register(Binder b, int order = 100, const char* file = __builtin_FILE()) {
    binders().push_back(Entry{order, file, std::move(b)});
  }
};

/// Every registered binder, in the fixed order: by order, then by file.
inline void bind_all(pybind11::module_& m) {
  auto& list = binders();
  std::sort(list.begin(), list.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.order, a.file) < std::tie(b.order, b.file);
  });
  for (auto& entry : list) entry.bind(m);
}

}  // namespace mt_bind
