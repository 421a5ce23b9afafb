// The sweep's settled-state grouping (io::branch_may_differ, io/sweep.cpp) agrees with what `ryudo run --from`
// accepts (coupling/pipeline.cpp): a row the sweep branches must be accepted, a row it settles on its own would
// be refused. Checked end to end on the tiny case for keys on both sides of the line.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "io/sweep.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

TEST_CASE("the sweep's branch keys are the keys ryudo run --from accepts", "[sweep]") {
  const std::string tiny = test::source("tests/coupling/tiny.toml").string();
  const fs::path out = "test_out/sweep_branch_keys";
  fs::remove_all(out);
  auto s = test::run_ryudo("run " + tiny + " --out " + out.string() + " --threads 1 --t-end 0.05");
  INFO(s.output);
  REQUIRE(s.rc == 0);
  const std::string from = (out / "tiny/checkpoint_settle.bin").string();
  const std::pair<const char*, const char*> keys[] = {
      {"motion.amplitude_m_per_s2", "1.5"}, {"stages.shake.duration_s", "0.5"}, {"outputs.vtu_interval_s", "0.05"},
      {"run.parallel_min_discs", "100"},    {"motion.frequency_Hz", "3.0"},     {"materials.sand.friction_deg", "25.0"},
      {"stages.settle.tolerance", "0.001"}, {"geometry.width_m", "3.5"},        {"run.seed", "4"},
      {"materials.sand.radius_m", "0.06"}};
  int k = 0, agree = 0;
  for (const auto& [key, value] : keys) {
    const bool may = io::branch_may_differ(key);
    auto r = test::run_ryudo("run " + tiny + " --out " + out.string() + " --threads 1 --t-end 0.05 --set run.name=b" +
                             std::to_string(k++) + " --set " + key + "=" + value + " --from " + from);
    INFO(key << " = " << value << ": branch_may_differ " << may << "\n" << r.output);
    CHECK(r.rc == (may ? 0 : 2));
    if (!may) CHECK(r.output.find(key) != std::string::npos);
    agree += r.rc == (may ? 0 : 2);
  }
  std::printf("branch keys: %d of %d agree between the sweep's grouping and ryudo run --from\n", agree, k);
}
