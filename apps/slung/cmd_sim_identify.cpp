// `slung identify LOG`: fits the first-order inner-loop model K/(T·s + 1) for pitch and roll to
// a logged flight (thesis 5.1) and prints K and T, ready for the vehicle file.
#include "command.hpp"

#include "slung/sim/identify.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

namespace {

struct IdentifyOptions {
  std::string log;
  bool measured = false;
};

int runIdentify(const IdentifyOptions& opt) {
  const slung::sim::CsvTable table = slung::sim::readCsv(opt.log);
  const slung::sim::InnerLoopFit fit = slung::sim::identifyInnerLoop(table, opt.measured);
  char buf[200];
  std::printf("inner loop identified from %s (%zu samples, h = %.4f s, %s attitude):\n", opt.log.c_str(),
              fit.pitch.samples, fit.sample_time, opt.measured ? "measured" : "true");
  std::printf("  axis    K [-]    T [s]   R^2     rms [rad]\n");
  for (const auto& [name, a] : {std::pair{"pitch", fit.pitch}, std::pair{"roll", fit.roll}}) {
    std::snprintf(buf, sizeof buf, "  %-5s %7.4f %8.4f  %6.4f  %.2e\n", name, a.gain, a.time_constant,
                  a.r_squared, a.rms_residual);
    std::cout << buf;
  }
  std::printf("vehicle file:\n  pitch: {gain: %.3f, time_constant: %.3f}\n  roll: {gain: %.3f, time_constant: %.3f}\n",
              fit.pitch.gain, fit.pitch.time_constant, fit.roll.gain, fit.roll.time_constant);
  return 0;
}

const bool registered = slung::app::registerCommand(
    {"identify", "Fit the inner loop's first-order K, T (pitch, roll) to a flight log",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto opt = std::make_shared<IdentifyOptions>();
       sub.add_option("log", opt->log, "log.csv written by `slung sim`")->required();
       sub.add_flag("--measured", opt->measured,
                    "fit the flight controller's attitude estimate instead of the ground truth");
       return [opt] { return runIdentify(*opt); };
     }});

}  // namespace
