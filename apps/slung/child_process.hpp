#pragma once
// Running other `slung` commands as child processes (what `slung report` is made of), a few at
// a time. Each child writes its own files; nothing is shared but the exit status.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace slung::app {

/// Runs argv (argv[0] is a path, not looked up on PATH) with stdout and stderr appended to
/// `log_path`, and waits. Returns the exit status; −1 if it could not be started, 128 + n if it
/// died of signal n.
int runChild(const std::vector<std::string>& argv, const std::string& log_path);

/// Calls fn(0) … fn(n − 1) on up to `jobs` threads (at least one); returns when all are done.
/// fn must not throw.
void forEachParallel(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& fn);

}  // namespace slung::app
