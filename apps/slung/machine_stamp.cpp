#include "machine_stamp.hpp"

#include <fstream>
#include <string>
#include <thread>

namespace slung::app {
namespace {

// Value of the first "key<sep>value" line of a text file, trimmed of blanks and quotes.
std::string field(const std::string& path, const std::string& key, char sep) {
  std::ifstream f(path);
  for (std::string line; std::getline(f, line);) {
    if (line.rfind(key, 0) != 0) continue;
    const auto at = line.find(sep);
    if (at == std::string::npos) continue;
    std::string v = line.substr(at + 1);
    const auto first = v.find_first_not_of(" \t\"");
    const auto last = v.find_last_not_of(" \t\"");
    return first == std::string::npos ? "" : v.substr(first, last - first + 1);
  }
  return "unknown";
}

}  // namespace

MachineStamp machineStamp() {
  MachineStamp m;
  m.cpu = field("/proc/cpuinfo", "model name", ':');
  m.cores = std::thread::hardware_concurrency();
  m.os = field("/etc/os-release", "PRETTY_NAME", '=');
#if defined(__clang__)
  m.compiler = "clang++ " __clang_version__;
#elif defined(__GNUC__)
  m.compiler = "g++ " __VERSION__;
#else
  m.compiler = "unknown compiler";
#endif
  m.build = std::string(SLUNG_BUILD_TYPE).empty() ? "no build type" : SLUNG_BUILD_TYPE;
#ifndef NDEBUG
  m.build += " with assertions";
#endif
#if defined(__AVX512F__)
  m.build += ", -march=native (AVX-512)";
#elif defined(__AVX2__)
  m.build += ", -march=native (AVX2)";
#else
  m.build += ", portable (no -march)";
#endif
#if defined(__SANITIZE_ADDRESS__)
  m.build += ", AddressSanitizer";
#endif
  return m;
}

}  // namespace slung::app
