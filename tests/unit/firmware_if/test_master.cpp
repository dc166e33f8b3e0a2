#include <gtest/gtest.h>

#include <array>

#include "alloc_guard.hpp"
#include "loopback.hpp"
#include "tissueq/firmware_if/master.hpp"

namespace fi = tissueq::firmware_if;
using fi::CanFrame;
using fi::Result;

namespace {

// Runs one sequencer per node to completion over the loopback bus.
bool run_setup(fi::test::Loopback& bus, const std::vector<std::uint8_t>& nodes,
               const fi::CspSetup& cfg) {
  std::vector<std::array<fi::SdoStep, fi::kCspSetupSteps>> plans(nodes.size());
  std::vector<fi::SdoSequencer> seq(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (fi::build_csp_setup(nodes[i], cfg, plans[i].data(), plans[i].size()) !=
        fi::kCspSetupSteps) {
      return false;
    }
    seq[i].start(nodes[i], plans[i].data(), plans[i].size());
  }
  for (int guard = 0; guard < 1000; ++guard) {
    std::vector<CanFrame> rx;
    rx.swap(bus.rx);
    bool running = false;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      CanFrame tx;
      bool send = false;
      seq[i].step(nullptr, bus.now_us, tx, send);
      for (const CanFrame& r : rx) {
        if (send) break;
        seq[i].step(&r, bus.now_us, tx, send);
      }
      if (send) bus.send(tx);
      if (seq[i].state() == fi::SdoSequencer::State::kFailed) return false;
      running |= seq[i].state() == fi::SdoSequencer::State::kRunning;
    }
    if (!running) return true;
    bus.tick(100);
  }
  return false;
}

}  // namespace

TEST(SdoClient, WriteReadAbortTimeout) {
  fi::Drive d{fi::DriveConfig{}};
  fi::test::Loopback bus;
  bus.drives = {&d};
  fi::Outbox o;
  d.power_on(0, o);
  fi::SdoClient c(1000);
  CanFrame tx;
  ASSERT_EQ(c.write(1, 0x1017, 0, 50, 2, 0, tx), Result::kOk);
  EXPECT_EQ(c.write(1, 0x1017, 0, 50, 2, 0, tx), Result::kBadValue);  // busy
  bus.send(tx);
  ASSERT_EQ(bus.rx.size(), 1u);
  EXPECT_EQ(c.on_frame(bus.rx[0]), fi::SdoClient::State::kDone);
  bus.rx.clear();
  c.reset();
  ASSERT_EQ(c.read(1, 0x1017, 0, 0, tx), Result::kOk);
  bus.send(tx);
  EXPECT_EQ(c.on_frame(bus.rx[0]), fi::SdoClient::State::kDone);
  EXPECT_EQ(c.value(), 50u);
  EXPECT_EQ(c.size(), 2);
  bus.rx.clear();
  c.reset();
  ASSERT_EQ(c.read(1, 0x2222, 0, 0, tx), Result::kOk);
  bus.send(tx);
  EXPECT_EQ(c.on_frame(bus.rx[0]), fi::SdoClient::State::kAborted);
  EXPECT_EQ(c.abort_code(), fi::abort_code::kNoObject);
  c.reset();
  ASSERT_EQ(c.read(2, 0x1000, 0, 0, tx), Result::kOk);  // nobody answers node 2
  bool send = false;
  CanFrame abort;
  EXPECT_EQ(c.on_tick(999, abort, send), fi::SdoClient::State::kBusy);
  EXPECT_FALSE(send);
  EXPECT_EQ(c.on_tick(1000, abort, send), fi::SdoClient::State::kTimedOut);
  ASSERT_TRUE(send);
  EXPECT_EQ(abort.id, 0x602u);
  EXPECT_EQ(abort.data[0], 0x80);
  EXPECT_EQ(fi::get_u32(abort.data + 4), fi::abort_code::kTimeout);
}

TEST(SdoClient, MismatchedAnswerIsAProtocolError) {
  fi::SdoClient c;
  CanFrame tx;
  ASSERT_EQ(c.read(1, 0x1000, 0, 0, tx), Result::kOk);
  CanFrame wrong;
  ASSERT_EQ(fi::encode_sdo_response(1, {fi::SdoCommand::kUploadResponse, 0x1001, 0, 1, 0}, wrong),
            Result::kOk);
  EXPECT_EQ(c.on_frame(wrong), fi::SdoClient::State::kProtocolError);
}

TEST(MasterSetup, ConfiguresFourDrivesAndEnablesThem) {
  std::array<fi::Drive, 4> drives{fi::Drive{{1}}, fi::Drive{{2}}, fi::Drive{{3}}, fi::Drive{{4}}};
  fi::test::Loopback bus;
  for (auto& d : drives) {
    bus.drives.push_back(&d);
    fi::Outbox o;
    d.power_on(0, o);
  }
  fi::CspSetup cfg;
  cfg.heartbeat_ms = 20;
  cfg.following_error_window = 1000;
  ASSERT_TRUE(run_setup(bus, {1, 2, 3, 4}, cfg));
  for (const auto& d : drives) {
    EXPECT_EQ(d.od().get(0x1017, 0), 20u);
    EXPECT_EQ(d.od().get(0x6061, 0), 8u);
    EXPECT_EQ(d.od().get(0x1A00, 2), 0x60640020u);
    EXPECT_EQ(d.od().get(0x1800, 1), 0x180u + d.node());
  }
  CanFrame f;
  ASSERT_EQ(fi::encode_nmt({fi::NmtCommand::kStart, 0}, f), Result::kOk);
  bus.send(f);
  std::array<fi::EnableSequencer, 4> en;
  std::array<std::uint16_t, 4> sw{};
  std::array<std::int32_t, 4> pos{};
  std::array<fi::HeartbeatMonitor, 4> hb;
  for (int i = 0; i < 4; ++i)
    hb[static_cast<std::size_t>(i)].configure(static_cast<std::uint8_t>(i + 1), 50000);
  bus.rx.reserve(256);  // the test's own bus buffer must not count
  tissueq::test::AllocGuard guard;
  for (int cycle = 0; cycle < 40; ++cycle) {
    for (std::size_t i = 0; i < 4; ++i) {
      const std::int32_t target = en[i].reached(sw[i], true) ? pos[i] + 50 : pos[i];
      ASSERT_EQ(
          fi::encode_rpdo1({static_cast<std::uint8_t>(i + 1), en[i].next(sw[i], true), target}, f),
          Result::kOk);
      bus.send(f);
    }
    bus.rx.clear();
    bus.tick(1000);
    ASSERT_EQ(fi::encode_sync({}, f), Result::kOk);
    bus.send(f);
    for (const CanFrame& r : bus.rx) {
      fi::CspFeedback fb;
      if (fi::decode_tpdo1(r, fb) == Result::kOk) {
        sw[fb.node - 1u] = fb.statusword;
        pos[fb.node - 1u] = fb.position_actual;
      }
      for (auto& m : hb) (void)m.on_frame(r, bus.now_us);
    }
  }
  EXPECT_EQ(guard.count(), 0u) << "the pure master/drive cycle allocated";
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(fi::decode_state(sw[i]), fi::DriveState::kOperationEnabled) << i;
    // Chasing pos + 50 the braking law allows ~20 counts per cycle (4 counts per
    // cycle^2 acceleration): more than 500 counts in 36 enabled cycles.
    EXPECT_GT(pos[i], 500);
    EXPECT_TRUE(hb[i].seen());
    EXPECT_FALSE(hb[i].lost(bus.now_us));
    EXPECT_EQ(hb[i].state(), fi::NmtState::kOperational);
  }
  EXPECT_TRUE(hb[0].lost(bus.now_us + 60000));
}

TEST(MasterSetup, PlanFailsOnANonDriveOrAnAbort) {
  fi::Drive d{fi::DriveConfig{}};
  fi::test::Loopback bus;
  bus.drives = {&d};
  fi::Outbox o;
  d.power_on(0, o);
  fi::FaultPlan p;
  p.abort_sdo = true;
  p.abort_index = 0x1A00;
  d.set_faults(p);
  EXPECT_FALSE(run_setup(bus, {1}, fi::CspSetup{}));
  // The 0x1000 check: a step expecting 0x0191 fails on a 402 drive.
  const fi::SdoStep bad[1] = {{false, 0x1000, 0, 0, 0, 0xFFFF, 0x0191}};
  fi::SdoSequencer s;
  s.start(1, bad, 1);
  CanFrame tx;
  bool send = false;
  s.step(nullptr, 0, tx, send);
  ASSERT_TRUE(send);
  bus.rx.clear();
  bus.send(tx);
  EXPECT_EQ(s.step(&bus.rx[0], 0, tx, send), fi::SdoSequencer::State::kFailed);
  EXPECT_EQ(s.failed_step(), 0u);
}

TEST(EnableSequencer, ResetsAFaultWithARisingEdge) {
  fi::EnableSequencer e;
  const std::uint16_t fault = fi::encode_state(fi::DriveState::kFault);
  const std::uint16_t a = e.next(fault, true);
  const std::uint16_t b = e.next(fault, true);
  EXPECT_NE(a & 0x80, b & 0x80);  // alternates, so the drive always sees an edge
  EXPECT_EQ(e.next(fi::encode_state(fi::DriveState::kSwitchOnDisabled), true), 0x06);
  EXPECT_EQ(e.next(fi::encode_state(fi::DriveState::kReadyToSwitchOn), true), 0x07);
  EXPECT_EQ(e.next(fi::encode_state(fi::DriveState::kSwitchedOn), true), 0x0F);
  EXPECT_EQ(e.next(fi::encode_state(fi::DriveState::kOperationEnabled), false), 0x00);
  EXPECT_TRUE(e.reached(fi::encode_state(fi::DriveState::kSwitchOnDisabled), false));
}
