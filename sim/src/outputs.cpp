#include "slung/sim/outputs.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace slung::sim {
namespace fs = std::filesystem;

void writeRunFiles(const std::string& dir, const Result& result) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the output folder '" + dir + "': " + ec.message());
  writeLogCsv((fs::path(dir) / "log.csv").string(), result.log);
  std::ofstream m(fs::path(dir) / "metrics.json");
  if (!m) throw std::runtime_error("cannot write '" + (fs::path(dir) / "metrics.json").string() + "'");
  m << metricsJson(result.metrics);
}

std::string findPlotScript(const std::string& executable) {
  std::vector<fs::path> candidates = {fs::path(SLUNG_SOURCE_DIR) / "scripts/plot_run.py"};
  if (!executable.empty()) {
    const fs::path d = fs::path(executable).parent_path();
    candidates.push_back(d / "../../scripts/plot_run.py");
    candidates.push_back(d / "../share/slung/scripts/plot_run.py");
  }
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::exists(c, ec)) return c.lexically_normal().string();
  }
  return "";
}

namespace {
// Single-quoted for /bin/sh: the only character needing care is the quote itself.
std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::string makePlots(const std::string& dir, const std::string& title, const std::string& executable) {
  const std::string script = findPlotScript(executable);
  if (script.empty()) return "scripts/plot_run.py not found";
  // Debian's python3 (matplotlib from python3-matplotlib), not whatever python3 is first on PATH.
  const char* python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = std::string(python) + " " + shellQuote(script) + " " + shellQuote(dir) +
                          " --title " + shellQuote(title) + " >/dev/null";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) return "the plot script failed (exit status " + std::to_string(rc) + "): " + cmd;
  return "";
}

}  // namespace slung::sim
