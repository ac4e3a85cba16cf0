// The figure-8's speed ramp: entered from and left to hover (zero speed at both ends, no jump),
// the thesis's figure in between (shifted by half the ramp), and the ramp's bounds checked.
#include "slung/sim/reference.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace slung::sim {
namespace {

Eigen::Vector3d velocity(const Reference& r, double t, double h = 1e-4) {
  return (r.target(t + h) - r.target(t - h)) / (2.0 * h);
}

TEST(Figure8Ramp, StartsAndEndsAtRestAndIsTheThesisFigureBetween) {
  Figure8 f;
  f.ramp = 4.0;
  const Reference r = Reference::fromFigure8(f);
  Figure8 plain;
  const Reference thesis = Reference::fromFigure8(plain);
  EXPECT_LT(velocity(r, 1e-3).norm(), 1e-2);                    // from hover
  EXPECT_GT(velocity(thesis, 1e-3).norm(), 4.0);                 // 4.4 m/s at once without the ramp
  EXPECT_LT(velocity(r, f.duration() - 1e-3).norm(), 1e-2);      // back to hover
  EXPECT_DOUBLE_EQ(r.lastChangeTime(), 44.0);
  for (double t : {4.0, 10.0, 25.3, 40.0})                        // between the ramps: shifted by ramp/2
    EXPECT_LT((r.target(t) - thesis.target(t - 2.0)).norm(), 1e-12) << t;
  double max_jump = 0.0;                                          // continuous everywhere
  for (double t = 0.0; t < 46.0; t += 0.001) max_jump = std::max(max_jump, (r.target(t + 0.001) - r.target(t)).norm());
  EXPECT_LT(max_jump, 0.006);                                     // < 6 m/s · 1 ms
}

TEST(Figure8Ramp, RampOutOfRangeIsRejected) {
  Figure8 f;
  f.ramp = 30.0;  // more than half of the 40 s figure
  EXPECT_THROW(Reference::fromFigure8(f), std::invalid_argument);
  const std::string text = "name: t\ncontroller: se3\nreference: {type: figure8, ramp: -1}\n";
  try {
    parseScenario(text, "t.yaml", ".");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("reference.ramp: -1 is out of range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slung::sim
