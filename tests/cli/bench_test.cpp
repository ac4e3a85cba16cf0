// `slung bench qp`: the JSON line it prints (wall and CPU times, the reference problem's optimum).
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

namespace {

using slung::test::runSlung;

/// The number after "key": in the JSON line (NaN if absent).
double number(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::size_t at = json.find("\"" + key + "\":", from);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

TEST(BenchQp, PrintsWallAndCpuTimesAndTheReferenceOptimum) {
  const auto r = runSlung("bench qp --runs 3 --receding 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"status\":\"solved\""), std::string::npos) << r.output;
  // HPIPM's objective of the shipped N = 100 problem, to the solver's tolerance.
  EXPECT_NEAR(number(r.output, "objective"), 171825.15252504576, 1e-6 * 171825.15252504576);
  for (const char* key : {"median_us", "cpu_median_us", "cpu_min_us"}) {
    const double v = number(r.output, key);
    EXPECT_GT(v, 0.0) << key << "\n" << r.output;
  }
  const std::size_t receding = r.output.find("\"receding\":");
  ASSERT_NE(receding, std::string::npos) << r.output;
  EXPECT_GT(number(r.output, "cpu_median_us", receding), 0.0) << r.output;
  EXPECT_GT(number(r.output, "median_us", receding), 0.0) << r.output;
}

}  // namespace
