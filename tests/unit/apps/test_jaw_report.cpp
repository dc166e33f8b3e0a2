// summary.json `jaws` (apps/tissueq/jaw_report): over eight in-process drives
// (two RCM instruments with jaws), what a fault stop and a clean end with
// open_at_end leave in it.
#include <gtest/gtest.h>

#include <cmath>

#include "../hal_can/rig.hpp"
#include "jaw_report.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace kin = tissueq::kinematics;
using tissueq::cli::jaws_json;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::test::Rig;

namespace {

// Jaws on axes 3 and 7 (nodes 4, 8), 0.6 rad open at boot, closed 0.05.
Rig rig(bool open_at_end) {
  const auto ins = static_cast<std::int32_t>(std::lround(0.06 / std::cos(0.5) * 1e6));
  Rig r({50000, 0, ins, 60000, -50000, 0, ins, 60000}, {});
  r.cfg.kinematics.mode = kin::Mode::kRcm;
  const kin::Vec3 ports[2] = {{-0.01, 0.05, 0.062}, {0.106, 0.05, 0.062}};
  for (std::size_t g = 0; g < 2; ++g) {
    r.cfg.kinematics.graspers[g].instrument.port_m = ports[g];
    r.cfg.kinematics.graspers[g].plane_z_m = 0.002;
    r.cfg.kinematics.graspers[g].jaw = true;
    for (std::size_t j = 0; j < 4; ++j) {
      auto& a = r.cfg.axes[4 * g + j];
      a.counts_per_m = j == 2 ? 1e6 : 1e5;
      a.min_m = j == 2 ? 0.02 : (j == 3 ? 0.0 : -1.0);
      a.max_m = j == 2 ? 0.2 : 1.0;
    }
  }
  r.cfg.jaw = {0.05, 0.5, 1.0, 0.001, 2000000, open_at_end};
  r.cfg.period_us = 3000;
  return r;
}

}  // namespace

TEST(JawReport, AFaultStopSaysTheJawsHoldTheTissue) {
  Rig r = rig(true);
  ASSERT_EQ(r.startup(), CanMaster::Phase::kRunning) << r.m.failure_text();
  fi::Outbox o;
  (void)r.m.quick_stop(o);  // the controller's safe stop
  r.send(o);
  ASSERT_EQ(r.shutdown(), CanMaster::Phase::kOff) << r.m.failure_text();
  const nlohmann::json j = jaws_json(r.m, true);
  ASSERT_EQ(j.size(), 2u) << j.dump();
  for (int g = 0; g < 2; ++g) {
    const auto& e = j[static_cast<std::size_t>(g)];
    EXPECT_EQ(e["grasper"], g + 1);
    EXPECT_EQ(e["node"], 4 * g + 4);
    EXPECT_EQ(e["state"], "closed");
    EXPECT_NEAR(e["position"].get<double>(), 0.05, 0.001);
    EXPECT_TRUE(e["close_reached"].get<bool>());
    EXPECT_EQ(e["close_syncs"], 190);
    EXPECT_TRUE(e["open_at_end"].get<bool>());
    EXPECT_FALSE(e["opened"].get<bool>());
    EXPECT_EQ(e["left_closed_because"], "fault stop: the jaw holds the tissue");
  }
}

TEST(JawReport, ACleanEndWithOpenAtEndSaysOpened) {
  Rig r = rig(true);
  ASSERT_EQ(r.startup(), CanMaster::Phase::kRunning) << r.m.failure_text();
  ASSERT_EQ(r.shutdown(), CanMaster::Phase::kOff) << r.m.failure_text();
  const nlohmann::json j = jaws_json(r.m, false);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["state"], "open");
  EXPECT_TRUE(j[0]["opened"].get<bool>());
  EXPECT_TRUE(j[0]["left_closed_because"].is_null());
  EXPECT_EQ(j[1]["close_syncs"], 190);  // kept after the open
  EXPECT_NEAR(j[1]["position"].get<double>(), 0.5, 0.001);
  Rig kept = rig(false);
  ASSERT_EQ(kept.startup(), CanMaster::Phase::kRunning);
  ASSERT_EQ(kept.shutdown(), CanMaster::Phase::kOff);
  EXPECT_EQ(jaws_json(kept.m, false)[0]["left_closed_because"], "arm.jaw.open_at_end is false");
  // No jaws: nothing to say.
  Rig gantry;  // four cartesian axes
  EXPECT_TRUE(jaws_json(gantry.m, false).empty());
}
