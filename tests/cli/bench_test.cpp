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

TEST(BenchQp, RecedingStepsSayWhetherTheyRereadTheMatrices) {
  // Only x0 changes in the receding loop: by default the steps tell the solver so; with
  // --reread-matrices they read everything. The same problems, so the same iterations.
  const auto told = runSlung("bench qp --runs 1 --receding 20");
  const auto reread = runSlung("bench qp --runs 1 --receding 20 --reread-matrices");
  ASSERT_EQ(told.exit_code, 0) << told.output;
  ASSERT_EQ(reread.exit_code, 0) << reread.output;
  EXPECT_NE(told.output.find("\"data_change\":\"vectors_only\""), std::string::npos) << told.output;
  EXPECT_NE(reread.output.find("\"data_change\":\"any\""), std::string::npos) << reread.output;
  const std::size_t a = told.output.find("\"receding\":"), b = reread.output.find("\"receding\":");
  EXPECT_EQ(number(told.output, "mean_iterations", a), number(reread.output, "mean_iterations", b));
  EXPECT_EQ(number(told.output, "not_solved", a), 0.0);
}

}  // namespace
