// `slung version`: prints the version.
#include "command.hpp"

#include <iostream>

namespace {
const bool registered = slung::app::registerCommand(
    {"version", "Print slung's version", [](CLI::App&) -> slung::app::RunFn {
       return [] {
         std::cout << "slung 0.1.0\n";
         return 0;
       };
     }});
}  // namespace
