// `ryudo --version` names the commit the binary was built from (ryudo/build_commit.hpp, written at build
// time by cmake/build_commit.cmake), and calibration entries carry the same string: the commit of the
// program that measured them, not whatever the working folder holds when it runs.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "ryudo/build_commit.hpp"
#include "tests/test_util.hpp"

namespace {
std::string git_head() {
  std::string c;
  if (FILE* f = popen("git -C \"" RYUDO_SOURCE_DIR "\" rev-parse HEAD 2>/dev/null", "r")) {
    char buf[128];
    while (fgets(buf, sizeof buf, f)) c += buf;
    pclose(f);
  }
  while (!c.empty() && (c.back() == '\n' || c.back() == ' ')) c.pop_back();
  return c;
}
}  // namespace

TEST_CASE("ryudo --version names the commit it was built from", "[report][version]") {
  const auto v = ryudo::test::run_ryudo("--version");
  INFO(v.output);
  REQUIRE(v.rc == 0);
  const std::string built = ryudo::kBuildCommit;
  CHECK(v.output.find("(" + built + ")") != std::string::npos);
  const std::string head = git_head();
  if (head.empty()) {
    CHECK(built == "unknown");  // built outside a repository
    return;
  }
  // no tags in this repository: describe --always is the abbreviated hash, "-dirty" when the tree had changes
  std::string hash = built.substr(0, built.find('-'));
  INFO("built from " << built << ", HEAD " << head);
  CHECK(hash.size() >= 7);
  CHECK(head.rfind(hash, 0) == 0);
}
