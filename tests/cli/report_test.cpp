// `slung report` builds its tables from the runs it made: on a short scenario written here, every
// number of the scenario's rows equals the run's own metrics.json to the printed precision.
#include "cli_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using slung::test::runSlung;
using slung::test::ScratchDir;

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The row of the Markdown table under `heading` whose first cell is `first`, split into cells.
std::vector<std::string> tableRow(const std::string& md, const std::string& heading, const std::string& first) {
  const auto at = md.find(heading);
  if (at == std::string::npos) return {};
  std::istringstream in(md.substr(at));
  std::string line;
  std::getline(in, line);  // the heading
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) break;  // next section
    if (line.rfind("| " + first + " |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream row(line.substr(1));
    while (std::getline(row, cell, '|')) {
      const auto b = cell.find_first_not_of(' ');
      const auto e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    return cells;
  }
  return {};
}

// "a / b" → {a, b}.
std::vector<double> numbers(const std::string& cell) {
  std::vector<double> v;
  std::regex re(R"(-?[0-9]+(\.[0-9]+)?)");
  for (auto it = std::sregex_iterator(cell.begin(), cell.end(), re); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod(it->str()));
  return v;
}

// The printed value equals the metric to the printed precision (3 decimals: half a unit of the
// last digit).
void expectPrinted(double printed, const nlohmann::json& m, const std::string& key) {
  ASSERT_TRUE(m.contains(key) && m[key].is_number()) << key << " missing from metrics.json";
  const double value = m[key].get<double>();
  EXPECT_NEAR(printed, value, 0.5e-3 + 1e-12) << key << ": table " << printed << ", metrics.json " << value;
}

}  // namespace

TEST(Report, TablesAreTheMetricsOfItsOwnRuns) {
  ScratchDir dir;
  // A short MPC run with a knock on the payload: tracking, estimation and MPC rows all filled.
  const fs::path scenario = dir.path() / "short_knock.yaml";
  std::ofstream(scenario) << "vehicle: " << SLUNG_SOURCE_DIR << "/config/f450.yaml\n"
                          << "controller: mpc\nduration: 3\nseed: 4\n"
                             "reference: {type: step, from: [0, 0, 2], to: [0.5, 0, 2], time: 0.5}\n"
                             "disturbances:\n  forces:\n    - {type: impulse, time: 1.5, impulse: [0.3, 0, 0], duration: 0.05}\n";
  const fs::path out = dir.path() / "docs";
  const fs::path work = dir.path() / "work";
  const auto r = runSlung("report --out '" + out.string() + "' --work '" + work.string() + "' --scenario '" +
                          scenario.string() + "' --no-compare --no-plans --no-bench");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const std::string md = readFile(out / "results.md");
  const nlohmann::json m = nlohmann::json::parse(readFile(work / "scenarios" / "short_knock" / "metrics.json"));

  const auto tracking = tableRow(md, "### Tracking", "`short_knock`");
  ASSERT_EQ(tracking.size(), 7u) << md;
  EXPECT_EQ(tracking[1], "mpc");
  const auto pos = numbers(tracking[2]);
  const auto swing = numbers(tracking[3]);
  const auto over = numbers(tracking[5]);
  ASSERT_EQ(pos.size(), 2u);
  ASSERT_EQ(swing.size(), 2u);
  ASSERT_EQ(over.size(), 2u);
  expectPrinted(pos[0], m, "pos_err_mean");
  expectPrinted(pos[1], m, "pos_err_max");
  expectPrinted(swing[0], m, "swing_mean");
  expectPrinted(swing[1], m, "swing_max");
  expectPrinted(over[0], m, "overshoot_uav");
  expectPrinted(over[1], m, "overshoot_payload");
  if (m["settle_time"].is_null()) {
    EXPECT_EQ(tracking[4], "never");
  } else {
    EXPECT_NEAR(std::stod(tracking[4]), m["settle_time"].get<double>(), 0.005 + 1e-12);
  }

  const auto est = tableRow(md, "### Estimation", "`short_knock`");
  ASSERT_EQ(est.size(), 4u) << md;
  const auto e = numbers(est[2]);
  ASSERT_EQ(e.size(), 2u);
  expectPrinted(e[0], m, "est_err_mean");
  expectPrinted(e[1], m, "est_err_max");

  const auto mpc = tableRow(md, "### MPC and generator", "`short_knock`");
  ASSERT_EQ(mpc.size(), 6u) << md;
  ASSERT_EQ(numbers(mpc[2]).size(), 1u);
  expectPrinted(numbers(mpc[2])[0], m, "tg_err_mean");
  expectPrinted(numbers(mpc[3])[0], m, "pos_err_ref_mean");

  // Stamped with the machine and the compiler; the figures of the model section are there too.
  EXPECT_THAT(md, ::testing::HasSubstr("- Machine: "));
  EXPECT_THAT(md, ::testing::HasSubstr("- Compiler: "));
  EXPECT_THAT(md, ::testing::HasSubstr("## Model"));
  // Sections it was told to skip are absent, not empty.
  EXPECT_THAT(md, ::testing::Not(::testing::HasSubstr("## OCP-QP solver")));
  EXPECT_THAT(md, ::testing::Not(::testing::HasSubstr("## Comparison")));
}

TEST(Report, ABadScenarioStopsItBeforeAnyRun) {
  ScratchDir dir;
  const auto r = runSlung("report --out '" + (dir.path() / "docs").string() + "' --work '" +
                          (dir.path() / "work").string() + "' --scenario '" + SLUNG_SOURCE_DIR +
                          "/plans/generator_step_2m.yaml' --no-compare --no-plans --no-bench");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, ::testing::HasSubstr("`slung plan FILE` reads it"));
  EXPECT_FALSE(fs::exists(dir.path() / "docs" / "results.md"));
  EXPECT_FALSE(fs::exists(dir.path() / "work" / "scenarios" / "generator_step_2m"));
}
