#include <catch2/catch.hpp>

#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "verification/report.hpp"

using namespace ryudo;

TEST_CASE("atomic write replaces the file whole and leaves no temporary") {
  auto dir = std::filesystem::path("test_out/core");
  std::filesystem::remove_all(dir);
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", "second");
  CHECK(read_file(dir / "a.txt") == "second");
  int n = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) { (void)e; ++n; }
  CHECK(n == 1);
}

TEST_CASE("an uncommitted AtomicFile leaves the target untouched") {
  auto p = std::filesystem::path("test_out/core/b.txt");
  write_file_atomic(p, "whole");
  {
    AtomicFile f(p);
    f.write("half");
  }
  CHECK(read_file(p) == "whole");
}

TEST_CASE("verification summary rewrites only its own rows") {
  using namespace ryudo::verification;
  auto out = std::filesystem::path("test_out/core/ver");
  std::filesystem::remove_all(out);
  Report a("alpha"), b("beta");
  a.check("alpha", "x", 1.0, 1.0, 1e-6);
  a.check("alpha/sub", "y", 1.1, 1.0, 1e-6);
  b.check_abs("beta", "z", 0.5, 0.0, 1.0);
  write_summary(out, a);
  write_summary(out, b);
  CHECK(a.failures() == 1);
  CHECK(b.failures() == 0);
  Report a2("alpha");
  a2.info("alpha", "only", 3.0);
  write_summary(out, a2);
  const std::string s = read_file(out / "verification" / "summary.csv");
  CHECK(s.rfind("case,quantity,measured,reference,rel_error,tolerance,status\n", 0) == 0);
  CHECK(s.find("alpha/sub") == std::string::npos);
  CHECK(s.find("beta,z [abs],0.5,0,0.5,1,PASS") != std::string::npos);
  CHECK(s.find("alpha,only,3,,,,INFO") != std::string::npos);
}

TEST_CASE("errors carry their exit code and context") {
  InputError e("case.toml", "materials.sand.G_Pa (line 12)", "73600 is implausibly small", "1e6..1e10 Pa");
  CHECK(e.code() == ExitCode::bad_input);
  CHECK(std::string(e.what()) ==
        "case.toml: materials.sand.G_Pa (line 12): 73600 is implausibly small; expected 1e6..1e10 Pa");
}
