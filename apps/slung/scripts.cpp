#include "scripts.hpp"

#include "command.hpp"

#include <cstdlib>
#include <filesystem>

namespace slung::app {
namespace fs = std::filesystem;

namespace {
// Single-quoted for /bin/sh: the only character needing care is the quote itself.
std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::string findScript(const std::string& name) {
  std::vector<fs::path> candidates;
  if (const std::string exe = executablePath(); !exe.empty()) {
    const fs::path bin = fs::path(exe).parent_path();
    candidates.push_back(bin / "../../scripts" / name);
    candidates.push_back(bin / "../share/slung/scripts" / name);
  }
  candidates.push_back(fs::path(SLUNG_SOURCE_DIR) / "scripts" / name);
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
  }
  return "";
}

std::string runScript(const std::string& name, const std::vector<std::string>& args, bool quiet) {
  const std::string script = findScript(name);
  if (script.empty()) return "scripts/" + name + " not found";
  // Debian's python3 (matplotlib from python3-matplotlib), not whatever python3 is first on PATH.
  std::error_code ec;
  std::string cmd = fs::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
  cmd.append(" ").append(shellQuote(script));
  for (const auto& a : args) cmd.append(" ").append(shellQuote(a));
  if (quiet) cmd += " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) return "scripts/" + name + " failed (exit status " + std::to_string(rc) + ")";
  return "";
}

}  // namespace slung::app
