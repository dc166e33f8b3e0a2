// Each fault the emulator can inject, observed on the bus by a test master.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "hil_support.hpp"

namespace fi = tissueq::firmware_if;
using tissueq::hil::Master;
using tissueq::hil::Proc;
using tissueq::hil::Rx;

namespace {

// NMT start and SYNCs with RPDO1 = enable walk; returns per-node TPDO counts
// and records (in `bad`) TPDO1 frames that fail to decode.
struct BusRun {
  std::map<int, int> tpdos;
  std::map<int, int> bad;
  std::map<int, std::uint16_t> sw;
  std::vector<fi::Emcy> emcy;
};

// Each SYNC waits for the TPDO1 of the last node in `nodes` (the emulator
// answers in node order, so that one comes last), then a final drain picks up
// stragglers; the waits are generous because the VM may be slow.
BusRun cycle(Master& m, const std::vector<std::uint8_t>& nodes, int cycles, int wait_ms = 3000) {
  BusRun r;
  std::map<int, fi::EnableSequencer> en;
  for (int c = 0; c < cycles; ++c) {
    for (std::uint8_t n : nodes) {
      fi::CanFrame f;
      EXPECT_EQ(fi::encode_rpdo1({n, en[n].next(r.sw[n], true), 0}, f), fi::Result::kOk);
      m.send(f);
    }
    fi::CanFrame sync;
    EXPECT_EQ(fi::encode_sync({}, sync), fi::Result::kOk);
    m.send(sync);
    auto on_rx = [&](const Rx& rx) {
      const fi::FrameClass k = fi::classify(rx.frame);
      if (k.kind == fi::FrameKind::kEmcy) {
        fi::Emcy e;
        if (fi::decode_emcy(rx.frame, e) == fi::Result::kOk) r.emcy.push_back(e);
      }
      if (k.kind != fi::FrameKind::kTpdo || k.pdo != 1) return false;
      if (std::find(nodes.begin(), nodes.end(), k.node) == nodes.end()) return false;
      fi::CspFeedback fb;
      if (fi::decode_tpdo1(rx.frame, fb) != fi::Result::kOk) {
        ++r.bad[k.node];
      } else {
        ++r.tpdos[fb.node];
        r.sw[fb.node] = fb.statusword;
      }
      return k.node == nodes.back();
    };
    m.until(on_rx, wait_ms);
    if (c == cycles - 1)
      m.until(
          [&](const Rx& rx) {
            on_rx(rx);
            return false;
          },
          300);
  }
  return r;
}

void boot(Master& m, const std::vector<std::uint8_t>& nodes) {
  ASSERT_TRUE(tissueq::hil::wait_boot(m, nodes, 20000));
  m.nmt(fi::NmtCommand::kStart);
}

}  // namespace

TEST(HilFaults, HeartbeatStops) {
  Master m;
  Proc emu(tissueq::hil::emulator("1-2", {"--fault", "heartbeat-stop:2"}));
  ASSERT_TRUE(tissueq::hil::wait_boot(m, {1, 2}, 20000));
  fi::HeartbeatMonitor h1, h2;
  h1.configure(1, 1000000);  // 10 heartbeat periods: robust to a slow VM
  h2.configure(2, 1000000);
  const std::uint64_t boot = fi::realtime_us();
  (void)h2.on_frame(fi::CanFrame{0x702, 1, 0, 0, 0, {0}}, boot);  // its boot-up
  m.drain(2500);
  for (const Rx& rx : m.log()) {
    (void)h1.on_frame(rx.frame, rx.stamp_us);
    if (rx.stamp_us > boot) (void)h2.on_frame(rx.frame, rx.stamp_us);
  }
  const std::uint64_t now = fi::realtime_us();
  EXPECT_FALSE(h1.lost(now));
  EXPECT_EQ(h1.state(), fi::NmtState::kPreOperational);
  EXPECT_TRUE(h2.lost(now)) << "node 2 kept sending heartbeats";
}

TEST(HilFaults, EmcyThenFaultThenReset) {
  Master m;
  Proc emu(tissueq::hil::emulator("1", {"--fault", "emcy:1:0x5530:5"}));
  boot(m, {1});
  const BusRun r = cycle(m, {1}, 20);
  ASSERT_EQ(r.emcy.size(), 2u);  // the fault, then "error reset" after the fault reset
  EXPECT_EQ(r.emcy[0].node, 1);
  EXPECT_EQ(r.emcy[0].code, 0x5530);
  EXPECT_EQ(r.emcy[0].error_register & 0x01, 0x01);
  EXPECT_EQ(r.emcy[1].code, fi::emcy_code::kNoError);
  EXPECT_EQ(r.emcy[1].error_register, 0);
  // The enable sequencer saw the fault and reset it (edge on bit 7): enabled again.
  EXPECT_EQ(fi::decode_state(r.sw.at(1)), fi::DriveState::kOperationEnabled);
}

TEST(HilFaults, SdoAbort) {
  Master m;
  Proc emu(tissueq::hil::emulator("1", {"--fault", "sdo-abort:1:0x6060:0x08000022"}));
  ASSERT_TRUE(tissueq::hil::wait_boot(m, {1}, 20000));
  std::uint32_t abort = 0, v = 0;
  EXPECT_EQ(m.sdo_write(1, 0x6060, 0, 8, 1, abort), fi::SdoClient::State::kAborted);
  EXPECT_EQ(abort, 0x08000022u);
  EXPECT_EQ(m.sdo_read(1, 0x1000, 0, v, abort), fi::SdoClient::State::kDone);
}

TEST(HilFaults, DroppedAndDelayedTpdos) {
  Master m;
  Proc emu(
      tissueq::hil::emulator("1-3", {"--fault", "drop-tpdo:1:2", "--fault", "delay-tpdo:3:40000"}));
  boot(m, {1, 2, 3});
  const BusRun r = cycle(m, {1, 2}, 20);  // node 3 answers late: counted below
  EXPECT_EQ(r.tpdos.at(2), 20);
  EXPECT_EQ(r.tpdos.at(1), 10);  // every 2nd dropped
  // Node 3: a TPDO answers each SYNC no earlier than 40 ms after it.
  fi::CanFrame sync;
  ASSERT_EQ(fi::encode_sync({}, sync), fi::Result::kOk);
  m.drain(300);  // let the delayed TPDOs of the cycles above go by
  const std::uint64_t sent = fi::realtime_us();
  m.send(sync);
  std::uint64_t stamp = 0;
  ASSERT_TRUE(m.until(
      [&](const Rx& rx) {
        stamp = rx.stamp_us;
        return rx.frame.id == 0x183;
      },
      5000));
  EXPECT_GE(stamp - sent, 40000u);
}

TEST(HilFaults, MalformedFramesDecodeToErrors) {
  Master m;
  Proc emu(tissueq::hil::emulator("1", {"--fault", "malformed:1"}));
  boot(m, {1});
  const BusRun r = cycle(m, {1}, 5);
  EXPECT_EQ(r.bad.at(1), 5);
  EXPECT_EQ(r.tpdos.count(1), 0u);
  bool bad_heartbeat = false;
  m.until(
      [&](const Rx& rx) {
        fi::Heartbeat h;
        bad_heartbeat =
            rx.frame.id == 0x701 && fi::decode_heartbeat(rx.frame, h) == fi::Result::kBadLength;
        return bad_heartbeat;
      },
      3000);
  EXPECT_TRUE(bad_heartbeat);
}
