// summary.json `jaws` (apps/tissueq/jaw_report): over eight in-process drives
// (two RCM instruments with jaws), what a fault stop and a clean end with
// open_at_end leave in it.
#include <gtest/gtest.h>

#include <cmath>

#include "../hal_can/jaw_rig.hpp"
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
  Rig r = tissueq::hal_can::test::jaw_rig();
  r.cfg.jaw.open_at_end = open_at_end;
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
