// A minimal check macro for the C++ unit tests: failures are counted and printed, and a
// test's body returns report() so that ctest sees them.
//
// A test file's body is `MT_TEST_MAIN { ... return mt_test::report(); }`. The files compile
// together into one runner (cpp/tests/runner.cpp, in unity batches: one Eigen instantiation
// per batch instead of one per file, see CMakeLists.txt), and `runner <name>` runs the one
// test named after its file: cpp/tests/riccati/test_dare.cpp is riccati_test_dare. ctest runs
// each in its own process, as when every file was its own program.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace mt_test {

struct TestCase {
  std::string name;
  int (*body)();
};

inline std::vector<TestCase>& test_cases() {
  static std::vector<TestCase> list;
  return list;
}

/// "<concept>_<stem>" of the test file at `path` (.../<concept>/<stem>.cpp).
inline std::string test_name(const std::string& path) {
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.rfind('.');
  const std::string stem = path.substr(slash + 1, dot - slash - 1);
  const auto before = slash == 0 ? std::string::npos : path.find_last_of("/\\", slash - 1);
  const std::string concept_dir = path.substr(before + 1, slash - before - 1);
  return concept_dir + "_" + stem;
}

inline bool add_test_case(const char* file, int (*body)()) {
  test_cases().push_back(TestCase{test_name(file), body});
  return true;
}
inline int& failures() {
  static int count = 0;
  return count;
}
inline int report() {
  if (failures()) std::printf("%d failure(s)\n", failures());
  return failures() ? 1 : 0;
}
}  // namespace mt_test

#define MT_TEST_CAT_(a, b) a##b
#define MT_TEST_CAT(a, b) MT_TEST_CAT_(a, b)
// __COUNTER__ keeps the names apart when several test files share one unity source.
#define MT_TEST_MAIN_(fn)                                                     \
  static int fn();                                                            \
  static const bool MT_TEST_CAT(fn, _added) = mt_test::add_test_case(__FILE__, &fn); \
  static int fn()
#define MT_TEST_MAIN MT_TEST_MAIN_(MT_TEST_CAT(mt_test_body_, __COUNTER__))

#define CHECK(cond)                                               \
  do {                                                            \
    if (!(cond)) {                                                \
      std::printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      ++mt_test::failures();                                      \
    }                                                             \
  } while (0)
