// `slung fly VEHICLE.yaml --connect URL [--mission FILE] [--arm] [--duration S] [--log FILE]`:
// flies the vehicle through its autopilot over MAVLink (bridge/include/slung/bridge/fly.hpp).
#include "command.hpp"

#include "slung/bridge/fly.hpp"

#include <csignal>
#include <iostream>
#include <memory>

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

struct FlyCli {
  slung::bridge::FlyOptions fly;
};

int runFlyCommand(FlyCli& cli) {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  cli.fly.stop = &g_stop;
  cli.fly.out = &std::cout;
  const slung::bridge::FlySummary s = slung::bridge::runFly(cli.fly);
  slung::bridge::printFlySummary(std::cout, s);
  std::cout << "wrote " << cli.fly.log_path << "\n";
  using slung::bridge::FlyEnd;
  return s.end == FlyEnd::NoAutopilot || s.end == FlyEnd::StaleMeasurements || s.end == FlyEnd::Refused ? 3 : 0;
}

const bool registered = slung::app::registerCommand(
    {"fly", "Fly a vehicle through its PX4 / ArduPilot autopilot over MAVLink (real time)",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto cli = std::make_shared<FlyCli>();
       sub.add_option("vehicle", cli->fly.vehicle_file, "vehicle file with autopilot: and thrust_model: sections")
           ->required()->check(CLI::ExistingFile);
       sub.add_option("--connect", cli->fly.connect,
                      "udp://HOST:PORT (send there), udpin://HOST:PORT (listen) or serial:///dev/ttyX:BAUD")
           ->required();
       sub.add_option("--mission", cli->fly.mission_file,
                      "waypoints (points: [{t, position, yaw}], t relative to the take-over)")
           ->check(CLI::ExistingFile);
       sub.add_flag("--arm", cli->fly.arm, "arm the vehicle if it is disarmed (never done otherwise)");
       sub.add_option("--duration", cli->fly.duration, "seconds in control, then hand back (default: until Ctrl-C)")
           ->check(CLI::Range(0.0, 86400.0));
       sub.add_option("--log", cli->fly.log_path, "flight log (CSV, slung sim's columns + link statistics)");
       sub.add_option("--connect-timeout", cli->fly.connect_timeout, "give up without an autopilot after this [s]")
           ->check(CLI::Range(1.0, 3600.0));
       return [cli] { return runFlyCommand(*cli); };
     }});

}  // namespace
