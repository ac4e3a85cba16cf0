#pragma once
// What a measurement ran on, for the stamp of `slung report`: the CPU, the core count, the
// operating system, the compiler and the build flags. Never a commit: figures belong to the
// machine and build that produced them.
#include <string>

namespace slung::app {

struct MachineStamp {
  std::string cpu;       ///< /proc/cpuinfo's model name, e.g. "AMD EPYC"
  unsigned cores = 0;    ///< hardware threads
  std::string os;        ///< /etc/os-release's PRETTY_NAME
  std::string compiler;  ///< e.g. "g++ 12.2.0"
  std::string build;     ///< build type and the flags that change timings
};

MachineStamp machineStamp();

}  // namespace slung::app
