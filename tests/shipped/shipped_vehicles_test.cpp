// Every vehicle file under config/ loads section by section through the loaders that read it
// (vehicle, estimator, the MPC stack's mpc/generator/planner, and — with the bridge — slung fly's
// autopilot and thrust_model), and every controller the simulator knows flies a short hover on
// it (shipped_files.hpp says what that flight must show).
#include "shipped_files.hpp"

#include "slung/io/estimator_yaml.hpp"
#include "slung/io/mpc_yaml.hpp"
#include "slung/io/vehicle_yaml.hpp"
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/scenario_yaml.hpp"
#ifdef SLUNG_HAVE_BRIDGE
#include "slung/bridge/fly_settings.hpp"
#endif

#include <gtest/gtest.h>

#include <string>

namespace slung::sim {
namespace {

class ShippedVehicle : public ::testing::TestWithParam<std::string> {
 protected:
  std::string path() const { return test::shippedDir("config") + "/" + GetParam() + ".yaml"; }
};

TEST_P(ShippedVehicle, EverySectionLoads) {
  model::VehicleParams v;
  ASSERT_NO_THROW(v = io::loadVehicleParams(path()));
  EXPECT_GT(v.totalMass(), 0.0);
  EXPECT_NO_THROW(io::loadEstimatorSettings(path()));
  EXPECT_NO_THROW(io::loadMpcStackSettings(path()));
#ifdef SLUNG_HAVE_BRIDGE
  EXPECT_NO_THROW(bridge::loadBridgeSettings(path()));
#endif
}

TEST_P(ShippedVehicle, EveryControllerHoversOnIt) {
  for (const std::string& controller : controllerNames()) {
    SCOPED_TRACE(controller);
    // A scenario as a user would write one for this vehicle: hold 2 m, RTK-grade sensors (the
    // defaults), the vehicle's own tuning sections.
    const std::string text = "name: hover\nvehicle: " + path() + "\ncontroller: " + controller +
                             "\nduration: 2\nreference: {type: waypoints, points: [{t: 0, position: [0, 0, 2]}]}\n";
    const ScenarioFile f = parseScenario(text, "hover.yaml", test::shippedDir("scenarios"));
    EXPECT_EQ(f.vehicle_file, path());
    test::expectShortFlightIsSane(f);
  }
}

INSTANTIATE_TEST_SUITE_P(Files, ShippedVehicle, ::testing::ValuesIn(test::yamlStems(test::shippedDir("config"))),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace slung::sim
