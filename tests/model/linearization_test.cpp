// Hover linearisation against the reference equations of docs/conventions.md entry by entry, and the exact
// (automatic-differentiation) Jacobians against central finite differences of the model.
#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"
#include "test_vehicles.hpp"

#include <gtest/gtest.h>

namespace slung::model {
namespace {

VehicleParams withDrag() {
  VehicleParams p;
  p.payload_drag = 0.3;
  p.pitch = {0.9, 0.12};
  p.roll = {1.1, 0.18};
  return p;
}

// Every entry of the hover linearisation written out from the small-angle equations of motion
// (docs/model.md), derived here on paper rather than taken from the code: in the x–θ_l plane the
// load hangs at x_l = x − l·θ_l, the cable pulls the UAV by −m_l·g·θ_l and the load by
// +m_l·g·θ_l, the thrust pushes the UAV by M_t·g·θ and drag acts on the load's velocity
// ẋ − l·θ̇_l, so
//   m_uav·ẍ = M_t·g·θ − m_l·g·θ_l,   m_l·(ẍ − l·θ̈_l) = m_l·g·θ_l − d·(ẋ − l·θ̇_l)
//   ⇒ θ̈_l = M_t·g·(θ − θ_l)/(m_uav·l) + d·ẋ/(m_l·l) − d·θ̇_l/m_l,
// the y–φ_l plane the same with the signs of φ (thrust −M_t·g·φ, load at y + l·φ_l), and
// M_t·z̈ = F − M_t·g − d·ż. All other entries must be zero.
void expectHoverEntries(const VehicleParams& p) {
  const LinearModel m = hoverLinearization(p);
  const double g = p.gravity, mu = p.uav_mass, ml = p.payload_mass, mt = mu + ml;
  const double l = p.cable_length, d = p.payload_drag;
  LinearModel ref;
  auto& A = ref.A;
  A(0, 5) = A(1, 6) = A(2, 7) = A(3, 8) = A(4, 9) = 1.0;
  A(ix::VX, ix::THETA) = mt * g / mu;
  A(ix::VX, ix::THETA_L) = -ml * g / mu;
  A(ix::VY, ix::PHI) = -mt * g / mu;
  A(ix::VY, ix::PHI_L) = ml * g / mu;
  A(ix::VZ, ix::VZ) = -d / mt;
  A(ix::DTHETA_L, ix::THETA) = mt * g / (mu * l);
  A(ix::DTHETA_L, ix::THETA_L) = -mt * g / (mu * l);
  A(ix::DTHETA_L, ix::VX) = d / (ml * l);
  A(ix::DTHETA_L, ix::DTHETA_L) = -d / ml;
  A(ix::DPHI_L, ix::PHI) = mt * g / (mu * l);
  A(ix::DPHI_L, ix::PHI_L) = -mt * g / (mu * l);
  A(ix::DPHI_L, ix::VY) = -d / (ml * l);
  A(ix::DPHI_L, ix::DPHI_L) = -d / ml;
  A(ix::THETA, ix::THETA) = -1.0 / p.pitch.time_constant;
  A(ix::PHI, ix::PHI) = -1.0 / p.roll.time_constant;
  ref.B(ix::VZ, iu::F) = 1.0 / mt;
  ref.B(ix::THETA, iu::THETA_D) = p.pitch.gain / p.pitch.time_constant;
  ref.B(ix::PHI, iu::PHI_D) = p.roll.gain / p.roll.time_constant;
  ref.c(ix::VZ) = -g;  // the absolute thrust input's affine term
  for (int i = 0; i < ix::N; ++i) {
    for (int j = 0; j < ix::N; ++j) EXPECT_NEAR(m.A(i, j), A(i, j), 1e-12) << "A(" << i << "," << j << ")";
    for (int j = 0; j < iu::N; ++j) EXPECT_NEAR(m.B(i, j), ref.B(i, j), 1e-12) << "B(" << i << "," << j << ")";
    EXPECT_NEAR(m.c(i), ref.c(i), 1e-12) << "c(" << i << ")";
  }
  // Hover input in, no acceleration out.
  const State hover_rate = m.A * State::Zero() + m.B * hoverInput(p) + m.c;
  EXPECT_LT(hover_rate.norm(), 1e-12);
  const LinearModelYaw my = hoverLinearizationYaw(p);
  EXPECT_EQ((my.A.topLeftCorner<ix::N, ix::N>()), m.A);
  EXPECT_DOUBLE_EQ(my.A(ix::PSI, ix::PSI), -1.0 / p.yaw.time_constant);
  EXPECT_DOUBLE_EQ(my.B(ix::PSI, iu::PSI_D), p.yaw.gain / p.yaw.time_constant);
}

// The thesis's vehicle (2 kg, 0.5 kg, 1 m) with d = 0.3 and unequal inner loops.
TEST(HoverLinearization, EqualsTheSmallAngleEquationsEntryByEntry) {
  const VehicleParams p = withDrag();
  expectHoverEntries(p);
  // The same entries as numbers worked out by hand: a wrong formula above cannot hide.
  const LinearModel m = hoverLinearization(p);
  EXPECT_NEAR(m.A(ix::VX, ix::THETA), 12.2625, 1e-12);       // 2.5·9.81/2
  EXPECT_NEAR(m.A(ix::VX, ix::THETA_L), -2.4525, 1e-12);     // −0.5·9.81/2
  EXPECT_NEAR(m.A(ix::DTHETA_L, ix::THETA_L), -12.2625, 1e-12);
  EXPECT_NEAR(m.A(ix::DTHETA_L, ix::VX), 0.6, 1e-12);         // 0.3/(0.5·1)
  EXPECT_NEAR(m.A(ix::VZ, ix::VZ), -0.12, 1e-12);             // −0.3/2.5
}

// At l = 1 m a missing l or l² gives the same numbers: the other vehicle (test_vehicles.hpp,
// m_uav 1.7 kg, m_l 0.8 kg, l 2.3 m) with its own drag and inner loops.
TEST(HoverLinearization, EqualsTheSmallAngleEquationsOnAnotherVehicle) {
  VehicleParams p = test::otherVehicle();
  p.payload_drag = 0.2;
  p.pitch = {0.95, 0.13};
  p.roll = {1.05, 0.17};
  p.yaw = {0.9, 0.25};
  expectHoverEntries(p);
  const LinearModel m = hoverLinearization(p);
  EXPECT_NEAR(m.A(ix::VX, ix::THETA), 14.426470588235294, 1e-12);     // 2.5·9.81/1.7
  EXPECT_NEAR(m.A(ix::VX, ix::THETA_L), -4.616470588235294, 1e-12);   // −0.8·9.81/1.7
  EXPECT_NEAR(m.A(ix::DTHETA_L, ix::THETA), 6.272378516624041, 1e-12);  // 24.525/(1.7·2.3)
  EXPECT_NEAR(m.A(ix::DPHI_L, ix::PHI_L), -6.272378516624041, 1e-12);
  EXPECT_NEAR(m.A(ix::DTHETA_L, ix::VX), 0.10869565217391304, 1e-12);   // 0.2/(0.8·2.3)
  EXPECT_NEAR(m.A(ix::DPHI_L, ix::VY), -0.10869565217391304, 1e-12);
  EXPECT_NEAR(m.A(ix::DTHETA_L, ix::DTHETA_L), -0.25, 1e-12);           // −0.2/0.8
  EXPECT_NEAR(m.A(ix::VZ, ix::VZ), -0.08, 1e-12);                       // −0.2/2.5
  EXPECT_NEAR(m.B(ix::THETA, iu::THETA_D), 7.3076923076923075, 1e-12);  // 0.95/0.13
}

// Central differences with step h: truncation error h²/6·|f'''| ≈ 1e-10·|f'''| and rounding
// ε·|f|/h ≈ 1e-16·30/1e-5 ≈ 3e-10 for |f| ≲ 30; 1e-6 leaves a margin of ~10³ while a wrong
// entry (all are ≥ 1e-2 or exactly 0) fails by orders of magnitude.
template <int NX, int NU, class X, class U>
void expectMatchesFiniteDifferences(const Dynamics& model, const X& x0, const U& u0,
                                    const ContinuousLinear<NX, NU>& lin) {
  const double h = 1e-5, tol = 1e-6;
  X fp, fm, f0;
  ASSERT_TRUE(hasResult(model.derivative(x0, u0, f0)));
  for (int j = 0; j < NX; ++j) {
    X xp = x0, xm = x0;
    xp(j) += h;
    xm(j) -= h;
    ASSERT_TRUE(hasResult(model.derivative(xp, u0, fp)));
    ASSERT_TRUE(hasResult(model.derivative(xm, u0, fm)));
    const X col = (fp - fm) / (2 * h);
    for (int i = 0; i < NX; ++i) EXPECT_NEAR(lin.A(i, j), col(i), tol) << "A(" << i << "," << j << ")";
  }
  for (int j = 0; j < NU; ++j) {
    U up = u0, um = u0;
    up(j) += h;
    um(j) -= h;
    ASSERT_TRUE(hasResult(model.derivative(x0, up, fp)));
    ASSERT_TRUE(hasResult(model.derivative(x0, um, fm)));
    const X col = (fp - fm) / (2 * h);
    for (int i = 0; i < NX; ++i) EXPECT_NEAR(lin.B(i, j), col(i), tol) << "B(" << i << "," << j << ")";
  }
  // The affine model reproduces f at the operating point.
  EXPECT_LT((lin.A * x0 + lin.B * u0 + lin.c - f0).norm(), 1e-10);
}

TEST(Linearize, HoverEqualsAnalyticAndFiniteDifferences) {
  VehicleParams other = test::otherVehicle();
  other.payload_drag = 0.2;
  for (const VehicleParams& p : {withDrag(), other}) {
    SCOPED_TRACE(p.cable_length);
    const Dynamics model(p);
    LinearModel lin;
    ASSERT_EQ(linearize(model, State::Zero(), hoverInput(p), lin), ModelStatus::Ok);
    const LinearModel ref = hoverLinearization(p);
    EXPECT_LT((lin.A - ref.A).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((lin.B - ref.B).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((lin.c - ref.c).cwiseAbs().maxCoeff(), 1e-12);
    expectMatchesFiniteDifferences(model, State::Zero().eval(), hoverInput(p), ref);
  }
}

TEST(Linearize, MatchesFiniteDifferencesAwayFromHover) {
  const Dynamics model(withDrag());
  struct Point {
    const char* name;
    State x;
    Input u;
  };
  std::vector<Point> points(3);
  points[0].name = "tilted";
  points[0].x << 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0.3, -0.2;
  points[0].u << 0.3, -0.2, 26.0;
  points[1].name = "swinging";
  points[1].x << 0, 0, 1, 0.4, -0.5, 0, 0, 0, 1.2, -0.8, 0, 0;
  points[1].u << 0.0, 0.0, 24.5;
  points[2].name = "moving";
  points[2].x << 1, 2, 3, -0.3, 0.6, 2.0, -1.5, 0.5, -0.4, 0.9, 0.2, 0.25;
  points[2].u << -0.1, 0.3, 30.0;
  for (const auto& pt : points) {
    SCOPED_TRACE(pt.name);
    LinearModel lin;
    ASSERT_EQ(linearize(model, pt.x, pt.u, lin), ModelStatus::Ok);
    expectMatchesFiniteDifferences(model, pt.x, pt.u, lin);
  }
}

TEST(Linearize, YawVariantMatchesFiniteDifferences) {
  const Dynamics model(withDrag());
  StateYaw x;
  x << 1, 2, 3, -0.3, 0.6, 2.0, -1.5, 0.5, -0.4, 0.9, 0.2, 0.25, 0.8;
  const InputYaw u(-0.1, 0.3, 30.0, 1.0);
  LinearModelYaw lin;
  ASSERT_EQ(linearize(model, x, u, lin), ModelStatus::Ok);
  expectMatchesFiniteDifferences(model, x, u, lin);
  // At ψ ≠ 0 yaw couples into the horizontal acceleration.
  EXPECT_GT(std::abs(lin.A(ix::VX, ix::PSI)), 0.1);
}

TEST(Linearize, ReportsSingularAndLeavesOutputUnchanged) {
  const Dynamics model(VehicleParams{});
  State x = State::Zero();
  x(ix::THETA_L) = -M_PI / 2;
  LinearModel lin;
  lin.c.setConstant(7.0);
  EXPECT_EQ(linearize(model, x, hoverInput(model.params()), lin), ModelStatus::Singular);
  EXPECT_EQ(lin.c, State::Constant(7.0));
}

}  // namespace
}  // namespace slung::model
