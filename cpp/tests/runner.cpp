// The C++ unit tests' main(): `runner <name>` runs the test named <name> (check.hpp's
// MT_TEST_MAIN, one per test file) and returns its result; `runner --list` prints the names.
// ctest calls it once per test (CMakeLists.txt), so every test keeps a process of its own.
#include <cstdio>
#include <cstring>

#include "check.hpp"

int main(int argc, char** argv) {
  const auto& cases = mt_test::test_cases();
  if (argc == 2 && std::strcmp(argv[1], "--list") == 0) {
    for (const auto& c : cases) std::printf("%s\n", c.name.c_str());
    return 0;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <test name> | --list\n", argv[0]);
    return 2;
  }
  for (const auto& c : cases)
    if (c.name == argv[1]) return c.body();
  std::fprintf(stderr, "no test named %s in this runner (--list shows them)\n", argv[1]);
  return 2;
}
