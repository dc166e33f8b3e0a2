// Each fault the CAN arm must catch ends in fail-safe within one cycle of being
// seen, with the quick stop to every axis leaving in that same cycle.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::test::Rig;

namespace {

struct Running {
  Rig r;
  hal::ArmState st;
  hal::ArmCommand hold;
  Running() {
    EXPECT_EQ(r.startup(), CanMaster::Phase::kRunning) << r.m.failure_text();
    EXPECT_TRUE(r.first(st));
    hold = r.hold(st);
    for (int i = 0; i < 30; ++i) EXPECT_TRUE(r.cycle(hold, st)) << i;
  }
  // Cycles until read() is fail-safe (at most `max`); the number of cycles it took
  // (max + 1 if never). Checks the stop went out in that cycle.
  int until_fail_safe(int max) {
    for (int i = 1; i <= max; ++i) {
      r.bus.tick(r.cfg.period_us);
      if (r.each_period) r.each_period();
      r.feed();
      fi::Outbox tx;
      const rt::Status s = r.m.read_cycle(r.bus.now_us, st, tx);
      if (s.is_fail_safe()) {
        EXPECT_EQ(s.reason, r.m.fault().reason);
        // Quick stop to the four axes, SYNC (then the master heartbeat if due).
        EXPECT_GE(tx.size(), 5u);
        for (std::size_t k = 0; k < 4 && k < tx.size(); ++k) {
          fi::CspCommand c;
          EXPECT_EQ(fi::decode_rpdo1(tx[k], c), fi::Result::kOk);
          EXPECT_EQ(c.controlword, fi::controlword::kQuickStop);
        }
        if (tx.size() >= 5) {
          EXPECT_EQ(tx[4].id, fi::cob::kSync);
        }
        if (tx.size() > 5) {
          EXPECT_EQ(tx[5].id, 0x700u + r.cfg.master_node);
        }
        EXPECT_LE(tx.size(), 6u);
        r.send(tx);
        EXPECT_EQ(r.m.phase(), CanMaster::Phase::kFailSafe);
        return i;
      }
      r.send(tx);  // the master heartbeat, when due
      fi::Outbox o;
      (void)r.m.write_cycle(hold, o);
      r.send(o);
    }
    return max + 1;
  }
  void inject(fi::Drive& d, const fi::FaultPlan& p) { d.set_faults(p); }
};

}  // namespace

TEST(CanMasterFaults, HeartbeatLossWithinItsTimeoutPlusOneCycle) {
  Running t;
  fi::FaultPlan p;
  p.stop_heartbeat = true;
  t.inject(t.r.drives[2], p);
  // The last heartbeat was at most 20 ms ago; the timeout is 60 ms: loss is
  // due between 40 and 60 ms from now, i.e. in cycle 20..30 of 2 ms (+1 for
  // the strict "longer than"), and read() says so in that cycle.
  const int n = t.until_fail_safe(200);
  EXPECT_GE(n, 20);
  EXPECT_LE(n, 31);
  EXPECT_EQ(t.r.m.fault().reason, rt::Reason::kHeartbeatLost);
  EXPECT_EQ(t.r.m.fault().node, 3);
}

TEST(CanMasterFaults, EmcyInTheNextCycle) {
  Running t;
  fi::Outbox o;
  t.r.drives[1].raise_fault(0x5530, o);
  for (std::size_t i = 0; i < o.size(); ++i) t.r.bus.deliver(o[i], &t.r.drives[1]);
  EXPECT_EQ(t.until_fail_safe(5), 1);
  EXPECT_EQ(t.r.m.fault().reason, rt::Reason::kDeviceFault);
  EXPECT_EQ(t.r.m.fault().node, 2);
  EXPECT_EQ(t.r.m.fault().emcy_code, 0x5530);
  char text[160];
  t.r.m.describe_fault(text, sizeof text);
  EXPECT_NE(std::string(text).find("node 2"), std::string::npos) << text;
  // Every other axis got the quick stop and stopped.
  rt::Status w;
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(t.r.cycle(t.hold, t.st, &w).is_fail_safe());
  EXPECT_EQ(w, rt::Status::fail_safe(rt::Reason::kDeviceFault));
  for (const fi::Drive& d : t.r.drives) EXPECT_NE(d.state(), fi::DriveState::kOperationEnabled);
}

TEST(CanMasterFaults, LeavingOperationEnabledWithoutEmcy) {
  Running t;
  t.r.each_period = [&] {
    fi::CanFrame f;  // node 4 reports Switched on (a local disable), after its own TPDO
    ASSERT_EQ(fi::encode_tpdo1({4, fi::encode_state(fi::DriveState::kSwitchedOn), 0}, f),
              fi::Result::kOk);
    t.r.bus.rx.push_back(f);
  };
  EXPECT_EQ(t.until_fail_safe(3), 1);
  EXPECT_EQ(t.r.m.fault().reason, rt::Reason::kDeviceFault);
  EXPECT_EQ(t.r.m.fault().node, 4);
  EXPECT_EQ(t.r.m.fault().state, fi::DriveState::kSwitchedOn);
}

TEST(CanMasterFaults, MissingTpdoAfterTheToleratedCycles) {
  Running t;
  fi::FaultPlan p;
  p.drop_tpdo_every = 1;
  t.inject(t.r.drives[3], p);
  // The TPDO of the SYNC already sent arrives; then max_missed_tpdo = 2: two
  // cycles are error(kMissingFeedback), the third fails safe.
  EXPECT_TRUE(t.r.cycle(t.hold, t.st));
  EXPECT_EQ(t.r.m.counters().worst_missed_tpdo, 0u);
  for (int i = 0; i < 2; ++i) {
    rt::Status w;
    EXPECT_EQ(t.r.cycle(t.hold, t.st, &w), rt::Status::error(rt::Reason::kMissingFeedback)) << i;
    EXPECT_FALSE(t.st.axes[3].feedback_fresh);
    EXPECT_TRUE(t.st.axes[0].feedback_fresh);
    EXPECT_EQ(t.r.m.counters().worst_missed_tpdo, static_cast<std::uint32_t>(i + 1));
  }
  EXPECT_EQ(t.until_fail_safe(3), 1);
  // The stopping cycle is the one past the limit: 3 = max_missed_tpdo + 1.
  EXPECT_EQ(t.r.m.counters().worst_missed_tpdo, 3u);
  EXPECT_EQ(t.r.m.fault().reason, rt::Reason::kMissingFeedback);
  EXPECT_EQ(t.r.m.fault().node, 4);
}

TEST(CanMasterFaults, MalformedFramesAreCountedAndEndInMissingFeedback) {
  Running t;
  fi::FaultPlan p;
  p.malformed = true;
  t.inject(t.r.drives[0], p);
  const std::uint32_t before = t.r.m.counters().malformed;
  // One good TPDO (its SYNC was sent before the injection), two tolerated misses.
  EXPECT_EQ(t.until_fail_safe(5), 4);
  EXPECT_GE(t.r.m.counters().malformed, before + 3);
  EXPECT_EQ(t.r.m.fault().reason, rt::Reason::kMissingFeedback);
  EXPECT_EQ(t.r.m.fault().node, 1);
}

TEST(CanMasterFaults, FollowingErrorBit) {
  Running t;
  t.r.each_period = [&] {
    fi::CanFrame f;  // a TPDO1 of node 2 with bit 13 set, after the drive's own
    const std::uint16_t sw =
        fi::encode_state(fi::DriveState::kOperationEnabled) | fi::statusword::kFollowingError;
    ASSERT_EQ(fi::encode_tpdo1({2, sw, -2000}, f), fi::Result::kOk);
    t.r.bus.rx.push_back(f);
  };
  EXPECT_EQ(t.until_fail_safe(3), 1);
  EXPECT_EQ(t.r.m.fault().reason, rt::Reason::kFollowingError);
  EXPECT_EQ(t.r.m.fault().node, 2);
  EXPECT_TRUE(t.st.axes[1].following_error);
}

TEST(CanMasterFaults, BusOffErrorFrame) {
  Running t;
  fi::CanFrame e;
  e.flags = fi::frame_flag::kError;
  e.id = 0x040;  // CAN_ERR_BUSOFF
  e.len = 8;
  t.r.bus.rx.push_back(e);
  EXPECT_EQ(t.until_fail_safe(3), 1);
  EXPECT_EQ(t.r.m.fault().reason, rt::Reason::kBusOff);
  EXPECT_EQ(t.r.m.fault().node, 0);
  EXPECT_EQ(t.r.m.counters().error_frames, 1u);
}

TEST(CanMasterFaults, AProtocolErrorFrameIsCountedOnly) {
  Running t;
  fi::CanFrame e;
  e.flags = fi::frame_flag::kError;
  e.id = 0x008;  // CAN_ERR_PROT: a single bit error the controller retransmits
  e.len = 8;
  t.r.bus.rx.push_back(e);
  EXPECT_TRUE(t.r.cycle(t.hold, t.st));
  EXPECT_EQ(t.r.m.counters().error_frames, 1u);
}

TEST(CanMasterFaults, UnknownIdsAndWrongLengthsAreIgnoredAndCounted) {
  Running t;
  const std::uint32_t unknown = t.r.m.counters().unknown_frames;
  const std::uint32_t bad = t.r.m.counters().malformed;
  fi::CanFrame a;
  a.id = 0x123;  // not CANopen's pre-defined set for our nodes
  a.len = 2;
  fi::CanFrame b;
  b.id = 0x189;  // TPDO1 of node 9: not ours
  b.len = 6;
  fi::CanFrame c;
  c.id = 0x701;  // heartbeat of node 1, 3 bytes long
  c.len = 3;
  c.data[0] = 0x05;
  for (const fi::CanFrame& f : {a, b, c}) t.r.bus.rx.push_back(f);
  EXPECT_TRUE(t.r.cycle(t.hold, t.st));
  EXPECT_EQ(t.r.m.counters().unknown_frames, unknown + 2);
  EXPECT_EQ(t.r.m.counters().malformed, bad + 1);
}
