// The piles of a case are read once, when the run is planned (coupling::Plan::piles): a bad pile is
// refused by `ryudo info` and by `ryudo run` before the run's folder exists (it was refused only after
// the folder and run.log had been written, when the pile extension was made).
#include <catch2/catch.hpp>

#include <filesystem>

#include "tests/test_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

TEST_CASE("a bad pile is refused before any work, by info and run alike", "[pile]") {
  const std::string c = test::source("tests/reliability/pile_resume.toml").string();
  const fs::path out = fs::absolute("test_out") / "pile_spec_refused";
  fs::remove_all(out);
  for (const char* bad : {"piles.pile.axis=[[3.0,4.0],[3.0,-9.0]]", "piles.pile.axis=[[3.0,4.0],[30.0,1.5]]",
                          "piles.pile.proxy_radius_m=0.0"}) {
    for (const std::string cmd : {"info", "run"}) {
      const auto r = test::run_ryudo(cmd + " " + c + " --set " + bad + (cmd == "run" ? " --threads 1 --out " + out.string() : ""));
      INFO(cmd << " --set " << bad << ": " << r.output);
      CHECK(r.rc == 2);
      CHECK(r.output.find("pile_resume.toml") != std::string::npos);
      CHECK(r.output.find(std::string(bad).substr(0, std::string(bad).find('='))) != std::string::npos);
      CHECK(!fs::exists(out));
    }
  }
  // the same case as given plans (the refusals above are the pile's)
  CHECK(test::run_ryudo("info " + c).rc == 0);
}
