#pragma once
// The Python plot scripts of scripts/ (run under Debian's /usr/bin/python3 with matplotlib):
// found next to the executable (build tree or install prefix) or in the source tree.
#include <string>
#include <vector>

namespace slung::app {

/// scripts/NAME of this build or installation: `<bin>/../../scripts` (build tree),
/// `<bin>/../share/slung/scripts` (installed), then the source tree; "" if none exists.
std::string findScript(const std::string& name);

/// Runs `python3 scripts/NAME ARGS...` (Debian's /usr/bin/python3 when present). Output goes to
/// the terminal unless `quiet`. Returns "" on success, else why it failed.
std::string runScript(const std::string& name, const std::vector<std::string>& args, bool quiet);

}  // namespace slung::app
