// The RCM instrument alone (rcm.hpp): FK(IK(t)) = t over the workspace, and
// refusals (never a clamp) beyond each limit and near the port.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tissueq/kinematics/rcm.hpp"

namespace tissueq::kinematics {
namespace {

// A Raven/PSM-like instrument: the port 6 cm above the tissue plane, +-60 deg
// of yaw and pitch, 2..20 cm of insertion, 1 cm of refusal round the port.
RcmInstrument instrument() {
  RcmInstrument in;
  in.port_m = Vec3{-0.01, 0.048, 0.062};
  in.limits.yaw_min_rad = -1.05;
  in.limits.yaw_max_rad = 1.05;
  in.limits.pitch_min_rad = -1.05;
  in.limits.pitch_max_rad = 1.05;
  in.limits.insertion_min_m = 0.02;
  in.limits.insertion_max_m = 0.20;
  in.limits.near_port_m = 0.01;
  return in;
}

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

TEST(Rcm, ZeroJointsPointStraightDownAndYawPitchTurnTowardXAndY) {
  const Vec3 p{1, 2, 3};
  const Vec3 down = rcm_forward(p, RcmJoints{0, 0, 0.1});
  EXPECT_NEAR(dist(down, Vec3{1, 2, 2.9}), 0.0, 1e-15);
  const Vec3 yaw = rcm_forward(p, RcmJoints{M_PI / 2 - 1e-12, 0, 0.1});
  EXPECT_NEAR(yaw.x, 1.1, 1e-12);
  const Vec3 pitch = rcm_forward(p, RcmJoints{0, 0.3, 0.1});
  EXPECT_NEAR(pitch.y, 2 + 0.1 * std::sin(0.3), 1e-15);
  EXPECT_NEAR(pitch.x, 1.0, 1e-15);
}

// Tips drawn from the whole joint-limited volume (uniform in the joints) and
// from the tissue plane's box under the port: IK then FK returns the tip.
TEST(Rcm, ForwardOfInverseIsTheTipWithinANanometreOverTheWorkspace) {
  const RcmInstrument in = instrument();
  const RcmLimits& l = in.limits;
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> yaw(l.yaw_min_rad, l.yaw_max_rad);
  std::uniform_real_distribution<double> pitch(l.pitch_min_rad, l.pitch_max_rad);
  std::uniform_real_distribution<double> ins(l.insertion_min_m, l.insertion_max_m);
  double worst = 0.0, worst_joint = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const RcmJoints q{yaw(rng), pitch(rng), ins(rng)};
    const Vec3 t = rcm_forward(in.port_m, q);
    RcmJoints back{};
    ASSERT_EQ(rcm_inverse(in, t, back), Refusal::kNone) << i;
    worst = std::fmax(worst, dist(rcm_forward(in.port_m, back), t));
    worst_joint = std::fmax(
        worst_joint, std::fabs(back.yaw_rad - q.yaw_rad) + std::fabs(back.pitch_rad - q.pitch_rad));
  }
  // The plane the graspers move in (z = 0.002), a 10 cm square under the port.
  std::uniform_real_distribution<double> px(-0.04, 0.06), py(0.0, 0.1);
  int reached = 0;
  for (int i = 0; i < 200000; ++i) {
    const Vec3 t{px(rng), py(rng), 0.002};
    RcmJoints q{};
    if (rcm_inverse(in, t, q) != Refusal::kNone) continue;
    ++reached;
    worst = std::fmax(worst, dist(rcm_forward(in.port_m, q), t));
  }
  EXPECT_GT(reached, 100000);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_joint, 1e-9);
  std::printf("rcm FK(IK(t)): worst |error| %.3g m over 400000 tips; joints %.3g rad\n", worst,
              worst_joint);
}

// Just beyond each limit: refused with that limit's name, q untouched; just
// inside: accepted.
TEST(Rcm, InverseRefusesBeyondEachLimitAndLeavesTheJointsAlone) {
  const RcmInstrument in = instrument();
  const RcmLimits& l = in.limits;
  const double e = 1e-6;
  struct Case {
    RcmJoints q;
    Refusal want;
  };
  const Case cases[] = {
      {{l.yaw_max_rad + e, 0.1, 0.1}, Refusal::kYawLimit},
      {{l.yaw_min_rad - e, 0.1, 0.1}, Refusal::kYawLimit},
      {{0.1, l.pitch_max_rad + e, 0.1}, Refusal::kPitchLimit},
      {{0.1, l.pitch_min_rad - e, 0.1}, Refusal::kPitchLimit},
      {{0.1, 0.1, l.insertion_max_m + e}, Refusal::kInsertionLimit},
      {{0.1, 0.1, l.insertion_min_m - e}, Refusal::kInsertionLimit},
      {{l.yaw_max_rad - e, l.pitch_min_rad + e, l.insertion_max_m - e}, Refusal::kNone},
      {{l.yaw_min_rad + e, l.pitch_max_rad - e, l.insertion_min_m + e}, Refusal::kNone},
  };
  for (const Case& c : cases) {
    RcmJoints q{9, 9, 9};
    const Refusal r = rcm_inverse(in, rcm_forward(in.port_m, c.q), q);
    EXPECT_EQ(r, c.want) << to_string(r) << " for " << c.q.yaw_rad << " " << c.q.pitch_rad << " "
                         << c.q.insertion_m;
    if (c.want != Refusal::kNone) {
      EXPECT_EQ(q.yaw_rad, 9.0);
      EXPECT_EQ(q.insertion_m, 9.0);
    }
    EXPECT_EQ(rcm_check(l, c.q), c.want);
  }
  // Above the port (the shaft would point up): outside the yaw limits.
  RcmJoints q{};
  EXPECT_EQ(rcm_inverse(in, Vec3{in.port_m.x, in.port_m.y, in.port_m.z + 0.05}, q),
            Refusal::kYawLimit);
}

TEST(Rcm, InverseRefusesAtAndNearThePortInEveryDirection) {
  const RcmInstrument in = instrument();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> r(0.0, in.limits.near_port_m * (1 - 1e-9));
  for (int i = 0; i < 10000; ++i) {
    const double x = n(rng), y = n(rng), z = -std::fabs(n(rng));
    const double s = r(rng) / std::sqrt(x * x + y * y + z * z);
    RcmJoints q{};
    ASSERT_EQ(
        rcm_inverse(in, Vec3{in.port_m.x + s * x, in.port_m.y + s * y, in.port_m.z + s * z}, q),
        Refusal::kNearPort)
        << i;
  }
  RcmJoints q{};
  EXPECT_EQ(rcm_inverse(in, in.port_m, q), Refusal::kNearPort);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rcm_inverse(in, Vec3{nan, 0, 0}, q), Refusal::kNotFinite);
  EXPECT_EQ(rcm_check(in.limits, RcmJoints{0, 0, 0.005}), Refusal::kNearPort);
  EXPECT_EQ(rcm_check(in.limits, RcmJoints{0, nan, 0.05}), Refusal::kNotFinite);
}

TEST(Rcm, RateCheckRefusesAJointFasterThanItsLimit) {
  const RcmLimits l = instrument().limits;
  const RcmJoints a{0.1, 0.1, 0.1};
  const double dt = 0.002;
  EXPECT_EQ(rcm_check_rate(l, a, RcmJoints{0.1 + 0.99 * l.max_yaw_rate_rad_s * dt, 0.1, 0.1}, dt),
            Refusal::kNone);
  EXPECT_EQ(rcm_check_rate(l, a, RcmJoints{0.1 + 1.01 * l.max_yaw_rate_rad_s * dt, 0.1, 0.1}, dt),
            Refusal::kJointSpeed);
  EXPECT_EQ(rcm_check_rate(l, a, RcmJoints{0.1, 0.1 - 1.01 * l.max_pitch_rate_rad_s * dt, 0.1}, dt),
            Refusal::kJointSpeed);
  EXPECT_EQ(
      rcm_check_rate(l, a, RcmJoints{0.1, 0.1, 0.1 + 1.01 * l.max_insertion_rate_m_s * dt}, dt),
      Refusal::kJointSpeed);
  EXPECT_EQ(rcm_check_rate(l, a, a, 0.0), Refusal::kNotFinite);
}

TEST(Rcm, LimitsAreValidatedAndEveryRefusalHasADistinctName) {
  RcmLimits l = instrument().limits;
  EXPECT_TRUE(valid(l));
  l.pitch_max_rad = M_PI / 2;  // yaw undefined there
  EXPECT_FALSE(valid(l));
  l = instrument().limits;
  l.near_port_m = 0.0;
  EXPECT_FALSE(valid(l));
  l = instrument().limits;
  l.near_port_m = l.insertion_min_m * 2;
  EXPECT_FALSE(valid(l));
  l = instrument().limits;
  l.max_insertion_rate_m_s = -1;
  EXPECT_FALSE(valid(l));
  for (int i = 0; i < static_cast<int>(Refusal::kCount); ++i)
    for (int j = 0; j < i; ++j)
      EXPECT_STRNE(to_string(static_cast<Refusal>(i)), to_string(static_cast<Refusal>(j)));
}

}  // namespace
}  // namespace tissueq::kinematics
