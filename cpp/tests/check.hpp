// A minimal check macro for the C++ unit tests: failures are counted and printed, and
// main() returns report() so that ctest sees them.
#pragma once

#include <cstdio>

namespace mt_test {
inline int& failures() {
  static int count = 0;
  return count;
}
inline int report() {
  if (failures()) std::printf("%d failure(s)\n", failures());
  return failures() ? 1 : 0;
}
}  // namespace mt_test

#define CHECK(cond)                                               \
  do {                                                            \
    if (!(cond)) {                                                \
      std::printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      ++mt_test::failures();                                      \
    }                                                             \
  } while (0)
