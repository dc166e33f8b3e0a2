// The drive emulator on vcan0 driven by a test master built from the
// firmware_if master side: boot-up, SDO server, start-up plan, CiA 402 enable
// walk and CSP motion, all over the real SocketCAN bus.
#include <gtest/gtest.h>

#include <array>
#include <map>

#include "hil_support.hpp"

namespace fi = tissueq::firmware_if;
using tissueq::hil::Master;
using tissueq::hil::Proc;
using tissueq::hil::Rx;

TEST(HilEmulator, BootsAndServesSdo) {
  Master m;
  Proc emu(tissueq::hil::emulator("1-4"));
  ASSERT_TRUE(tissueq::hil::wait_boot(m, {1, 2, 3, 4}, 20000));
  for (std::uint8_t n = 1; n <= 4; ++n) {
    std::uint32_t v = 0, abort = 0;
    ASSERT_EQ(m.sdo_read(n, 0x1000, 0, v, abort), fi::SdoClient::State::kDone) << int(n);
    EXPECT_EQ(v & 0xFFFF, 0x0192u);
    ASSERT_EQ(m.sdo_read(n, 0x1018, 4, v, abort), fi::SdoClient::State::kDone);
    EXPECT_EQ(v, n);  // serial number = node id
    EXPECT_EQ(m.sdo_read(n, 0x2000, 0, v, abort), fi::SdoClient::State::kAborted);
    EXPECT_EQ(abort, fi::abort_code::kNoObject);
    EXPECT_EQ(m.sdo_read(n, 0x1018, 9, v, abort), fi::SdoClient::State::kAborted);
    EXPECT_EQ(abort, fi::abort_code::kNoSubIndex);
  }
  std::uint32_t abort = 0;
  EXPECT_EQ(m.sdo_write(2, 0x1000, 0, 0, 4, abort), fi::SdoClient::State::kAborted);
  EXPECT_EQ(abort, fi::abort_code::kReadOnly);
  // Heartbeats (100 ms default) in pre-operational from every node.
  std::map<int, int> hb;
  m.until(
      [&](const Rx& rx) {
        fi::Heartbeat h;
        if (fi::decode_heartbeat(rx.frame, h) == fi::Result::kOk &&
            h.state == fi::NmtState::kPreOperational) {
          ++hb[h.node];
        }
        return hb.size() == 4 && hb.begin()->second >= 2;
      },
      10000);
  EXPECT_EQ(hb.size(), 4u);
}

TEST(HilEmulator, SetupEnableAndCspMotion) {
  Master m;
  Proc emu(tissueq::hil::emulator("1-4"));
  const std::vector<std::uint8_t> nodes = {1, 2, 3, 4};
  ASSERT_TRUE(tissueq::hil::wait_boot(m, nodes, 20000));
  fi::CspSetup cfg;
  cfg.heartbeat_ms = 50;
  cfg.period_value = 2;  // 2 ms: the 500 Hz servo rate that fits the bus budget
  cfg.following_error_window = 1000;
  cfg.limit_min = -100000;
  cfg.limit_max = 100000;
  ASSERT_TRUE(m.setup(nodes, cfg));
  m.nmt(fi::NmtCommand::kStart);
  std::array<fi::EnableSequencer, 4> en;
  std::array<std::uint16_t, 4> sw{};
  std::array<std::int32_t, 4> pos{}, target{};
  std::array<int, 4> tpdos{};
  std::array<int, 4> enabled_at{-1, -1, -1, -1};
  const int cycles = 150;
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t i = 0; i < 4; ++i) {
      const bool on = en[i].reached(sw[i], true);
      if (on && enabled_at[i] < 0) enabled_at[i] = c;
      // CSP: hold the actual position until enabled, then ramp 20 counts per
      // 2 ms cycle (10000 counts/s), axis i in direction (-1)^i.
      target[i] = on ? target[i] + (i % 2 == 0 ? 20 : -20) : pos[i];
      fi::CanFrame f;
      ASSERT_EQ(fi::encode_rpdo1(
                    {static_cast<std::uint8_t>(i + 1), en[i].next(sw[i], true), target[i]}, f),
                fi::Result::kOk);
      m.send(f);
    }
    fi::CanFrame sync;
    ASSERT_EQ(fi::encode_sync({}, sync), fi::Result::kOk);
    m.send(sync);
    int got = 0;
    // Lockstep: wait for the four TPDO1s answering this SYNC.
    ASSERT_TRUE(m.until(
        [&](const Rx& rx) {
          fi::CspFeedback fb;
          if (fi::decode_tpdo1(rx.frame, fb) != fi::Result::kOk) return false;
          sw[fb.node - 1u] = fb.statusword;
          pos[fb.node - 1u] = fb.position_actual;
          ++tpdos[fb.node - 1u];
          return ++got == 4;
        },
        5000))
        << "cycle " << c;
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(tpdos[i], cycles);
    EXPECT_EQ(fi::decode_state(sw[i]), fi::DriveState::kOperationEnabled) << i;
    EXPECT_NE(sw[i] & fi::statusword::kFollowsTarget, 0);
    EXPECT_EQ(sw[i] & fi::statusword::kFollowingError, 0);
    EXPECT_LE(enabled_at[i], 4);  // Disabled -> Ready -> SwitchedOn -> Enabled
    const int moved = (cycles - 1 - enabled_at[i]) * 20;
    EXPECT_NEAR(std::abs(pos[i]), moved, 100) << i;  // follows within a cycle's lag
    EXPECT_EQ(pos[i] > 0, i % 2 == 0);
  }
  // Quick stop on node 1: ramps down and ends in SwitchOnDisabled (T11, T12).
  for (int c = 0; c < 10; ++c) {
    fi::CanFrame f;
    ASSERT_EQ(fi::encode_rpdo1({1, fi::controlword::kQuickStop, target[0]}, f), fi::Result::kOk);
    m.send(f);
    ASSERT_EQ(fi::encode_sync({}, f), fi::Result::kOk);
    m.send(f);
    m.until(
        [&](const Rx& rx) {
          fi::CspFeedback fb;
          if (fi::decode_tpdo1(rx.frame, fb) != fi::Result::kOk || fb.node != 1) return false;
          sw[0] = fb.statusword;
          return true;
        },
        5000);
  }
  EXPECT_EQ(fi::decode_state(sw[0]), fi::DriveState::kSwitchOnDisabled);
}
