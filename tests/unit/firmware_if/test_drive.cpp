#include <gtest/gtest.h>

#include "loopback.hpp"
#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace fi = tissueq::firmware_if;
using fi::CanFrame;
using fi::Result;
using fi::Sdo;
using fi::SdoCommand;

namespace {

struct Fixture : ::testing::Test {
  fi::Drive drive{fi::DriveConfig{}};
  fi::test::Loopback bus;
  void SetUp() override {
    bus.drives = {&drive};
    fi::Outbox out;
    drive.power_on(0, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].id, 0x701u);  // boot-up
    EXPECT_EQ(out[0].len, 1);
    EXPECT_EQ(out[0].data[0], 0x00);
  }
  // One SDO round trip; returns the decoded answer.
  Sdo sdo(SdoCommand cmd, std::uint16_t index, std::uint8_t sub, std::uint8_t size = 0,
          std::uint32_t value = 0) {
    CanFrame f;
    EXPECT_EQ(fi::encode_sdo_request(1, {cmd, index, sub, size, value}, f), Result::kOk);
    bus.rx.clear();
    bus.send(f);
    Sdo m;
    std::uint8_t node = 0;
    EXPECT_EQ(bus.rx.size(), 1u);
    if (bus.rx.empty()) return m;
    EXPECT_EQ(fi::decode_sdo_response(bus.rx.back(), node, m), Result::kOk);
    return m;
  }
  std::uint32_t write(std::uint16_t i, std::uint8_t s, std::uint8_t size, std::uint32_t v) {
    const Sdo m = sdo(SdoCommand::kDownloadRequest, i, s, size, v);
    return m.command == SdoCommand::kAbort ? m.value : 0;
  }
  void nmt(fi::NmtCommand c) {
    CanFrame f;
    ASSERT_EQ(fi::encode_nmt({c, 0}, f), Result::kOk);
    bus.send(f);
  }
  // SYNC + RPDO1, returns the TPDO1 the drive sent (if any).
  bool cycle(std::uint16_t cw, std::int32_t target, fi::CspFeedback& fb) {
    CanFrame f;
    EXPECT_EQ(fi::encode_rpdo1({1, cw, target}, f), Result::kOk);
    bus.send(f);
    bus.rx.clear();
    EXPECT_EQ(fi::encode_sync({}, f), Result::kOk);
    bus.tick(1000);
    bus.send(f);
    for (const CanFrame& r : bus.rx) {
      if (fi::decode_tpdo1(r, fb) == Result::kOk) return true;
    }
    return false;
  }
};

}  // namespace

TEST_F(Fixture, SdoServerReadsDeviceTypeAndIdentity) {
  Sdo m = sdo(SdoCommand::kUploadRequest, 0x1000, 0);
  EXPECT_EQ(m.command, SdoCommand::kUploadResponse);
  EXPECT_EQ(m.size, 4);
  EXPECT_EQ(m.value & 0xFFFF, 0x0192u);
  m = sdo(SdoCommand::kUploadRequest, 0x1018, 0);
  EXPECT_EQ(m.size, 1);
  EXPECT_EQ(m.value, 4u);
  m = sdo(SdoCommand::kUploadRequest, 0x6041, 0);
  EXPECT_EQ(m.size, 2);
  EXPECT_EQ(fi::decode_state(static_cast<std::uint16_t>(m.value)),
            fi::DriveState::kSwitchOnDisabled);
}

TEST_F(Fixture, SdoServerAbortsWithTheStandardCodes) {
  EXPECT_EQ(sdo(SdoCommand::kUploadRequest, 0x2000, 0).value, fi::abort_code::kNoObject);
  EXPECT_EQ(sdo(SdoCommand::kUploadRequest, 0x1018, 9).value, fi::abort_code::kNoSubIndex);
  EXPECT_EQ(write(0x1000, 0, 4, 0), fi::abort_code::kReadOnly);
  EXPECT_EQ(write(0x1017, 0, 4, 100), fi::abort_code::kLengthMismatch);
  EXPECT_EQ(write(0x6060, 0, 1, 1), fi::abort_code::kValueRange);  // profile position: not here
  CanFrame seg;
  seg.id = 0x601;
  seg.len = 8;
  seg.data[0] = 0x21;  // segmented download
  bus.rx.clear();
  bus.send(seg);
  ASSERT_EQ(bus.rx.size(), 1u);
  EXPECT_EQ(fi::get_u32(bus.rx[0].data + 4), fi::abort_code::kCommandSpecifier);
}

TEST_F(Fixture, RemappingFollowsCia301) {
  // Mapping of a valid PDO cannot change.
  EXPECT_EQ(write(0x1A00, 0, 1, 0), fi::abort_code::kDeviceState);
  // Disable, then entries only with sub 0 = 0.
  EXPECT_EQ(write(0x1800, 1, 4, 0x80000181u), 0u);
  EXPECT_EQ(write(0x1A00, 1, 4, 0x60410010u), fi::abort_code::kDeviceState);
  EXPECT_EQ(write(0x1A00, 0, 1, 0), 0u);
  EXPECT_EQ(write(0x1A00, 1, 4, 0x60400010u), fi::abort_code::kNotMappable);  // RPDO object
  EXPECT_EQ(write(0x1A00, 1, 4, 0x60410020u), fi::abort_code::kNotMappable);  // wrong length
  EXPECT_EQ(write(0x1A00, 1, 4, 0x60640020u), 0u);
  EXPECT_EQ(write(0x1A00, 2, 4, 0x606C0020u), 0u);
  EXPECT_EQ(write(0x1A00, 3, 4, 0x60410010u), 0u);
  EXPECT_EQ(write(0x1A00, 0, 1, 3), fi::abort_code::kPdoTooLong);  // 80 bits
  EXPECT_EQ(write(0x1A00, 0, 1, 2), 0u);
  EXPECT_EQ(write(0x1800, 2, 1, 0), fi::abort_code::kValueRange);  // acyclic: not offered
  EXPECT_EQ(write(0x1800, 2, 1, 2), 0u);                           // every 2nd SYNC
  EXPECT_EQ(write(0x1800, 1, 4, 0x20000181u | 0x80000000u), fi::abort_code::kValueRange);
  EXPECT_EQ(write(0x1800, 1, 4, 0x00000190u), 0u);  // enable on a new COB-ID
  EXPECT_EQ(write(0x1800, 1, 4, 0x00000191u), fi::abort_code::kValueRange);  // while valid
  nmt(fi::NmtCommand::kStart);
  fi::CspFeedback fb;
  int tpdos = 0;
  for (int i = 0; i < 4; ++i) {
    CanFrame f;
    ASSERT_EQ(fi::encode_sync({}, f), Result::kOk);
    bus.rx.clear();
    bus.send(f);
    for (const CanFrame& r : bus.rx) {
      if (r.id == 0x190) {
        ++tpdos;
        EXPECT_EQ(r.len, 8);  // position actual + velocity actual
      }
    }
  }
  EXPECT_EQ(tpdos, 2);
  (void)fb;
}

TEST_F(Fixture, PdosOnlyWhenOperational) {
  fi::CspFeedback fb;
  EXPECT_FALSE(cycle(0x06, 0, fb));  // pre-operational: no PDOs
  nmt(fi::NmtCommand::kStart);
  EXPECT_TRUE(cycle(0x06, 0, fb));  // the RPDO applies at the SYNC, the TPDO shows it
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kReadyToSwitchOn);
  nmt(fi::NmtCommand::kStop);
  EXPECT_FALSE(cycle(0x06, 0, fb));
  CanFrame f;
  ASSERT_EQ(fi::encode_sdo_request(1, {SdoCommand::kUploadRequest, 0x1000, 0, 0, 0}, f),
            Result::kOk);
  bus.rx.clear();
  bus.send(f);
  EXPECT_TRUE(bus.rx.empty());  // no SDO while stopped
  nmt(fi::NmtCommand::kEnterPreOperational);
  EXPECT_EQ(sdo(SdoCommand::kUploadRequest, 0x1000, 0).command, SdoCommand::kUploadResponse);
}

TEST_F(Fixture, CspMotionWithSpeedLimitAndFollowingError) {
  ASSERT_EQ(write(0x6060, 0, 1, 8), 0u);
  ASSERT_EQ(write(0x6065, 0, 4, 500), 0u);
  nmt(fi::NmtCommand::kStart);
  fi::CspFeedback fb;
  // The enable walk: the RPDO applies at SYNC, the TPDO reports the new state.
  ASSERT_TRUE(cycle(0x06, 0, fb));
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kReadyToSwitchOn);
  ASSERT_TRUE(cycle(0x07, 0, fb));
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kSwitchedOn);
  ASSERT_TRUE(cycle(0x0F, 0, fb));
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kOperationEnabled);
  EXPECT_NE(fb.statusword & fi::statusword::kFollowsTarget, 0);
  // A ramp at 20 counts/ms = 20000 counts/s is followed: reaching that speed at
  // 4e6 counts/s^2 lags by about v^2 / 2a = 50 counts, inside the window.
  std::int32_t target = 0;
  for (int i = 0; i < 50; ++i) {
    target += 20;
    ASSERT_TRUE(cycle(0x0F, target, fb));
    ASSERT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kOperationEnabled) << i;
  }
  EXPECT_NEAR(fb.position_actual, target, 100);
  // A 5000-count step needs >= 25 ms at 200000 counts/s: following error.
  bus.rx.clear();
  ASSERT_TRUE(cycle(0x0F, target + 5000, fb));
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kFault);
  EXPECT_NE(fb.statusword & fi::statusword::kFollowingError, 0);
  bool emcy = false;
  for (const CanFrame& r : bus.rx) {
    fi::Emcy e;
    if (fi::decode_emcy(r, e) == Result::kOk && e.code == fi::emcy_code::kFollowingError)
      emcy = true;
  }
  EXPECT_TRUE(emcy);
  // Fault reset on the rising edge of bit 7, announced by EMCY 0x0000.
  bus.rx.clear();
  ASSERT_TRUE(cycle(0x80, 0, fb));
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kSwitchOnDisabled);
  EXPECT_EQ(fb.statusword & fi::statusword::kFollowingError, 0);
  bool reset = false;
  for (const CanFrame& r : bus.rx) {
    fi::Emcy e;
    reset |= fi::decode_emcy(r, e) == Result::kOk && e.code == 0 && e.error_register == 0;
  }
  EXPECT_TRUE(reset);
  EXPECT_EQ(sdo(SdoCommand::kUploadRequest, 0x1001, 0).value, 0u);
}

TEST_F(Fixture, ConsumerHeartbeatLossFaultsTheDrive) {
  // Watch node 0x7F (the master) with a 50 ms timeout.
  ASSERT_EQ(write(0x1016, 1, 4, (0x7Fu << 16) | 50u), 0u);
  nmt(fi::NmtCommand::kStart);
  fi::CspFeedback fb;
  cycle(0x06, 0, fb);
  cycle(0x07, 0, fb);
  cycle(0x0F, 0, fb);
  CanFrame hb;
  ASSERT_EQ(fi::encode_heartbeat({0x7F, fi::NmtState::kOperational}, hb), Result::kOk);
  for (int i = 0; i < 5; ++i) {  // heartbeats every 40 ms keep it alive
    bus.send(hb);
    bus.tick(40000);
  }
  EXPECT_EQ(drive.state(), fi::DriveState::kOperationEnabled);
  bus.rx.clear();
  bus.tick(40000);  // 80 ms of silence
  EXPECT_EQ(drive.state(), fi::DriveState::kFault);
  fi::Emcy e;
  ASSERT_FALSE(bus.rx.empty());
  ASSERT_EQ(fi::decode_emcy(bus.rx.back(), e), Result::kOk);
  EXPECT_EQ(e.code, fi::emcy_code::kHeartbeatError);
  EXPECT_EQ(e.error_register, 0x11);
}

TEST_F(Fixture, SoftwareLimitsClampTheTarget) {
  ASSERT_EQ(write(0x6060, 0, 1, 8), 0u);
  ASSERT_EQ(write(0x607D, 1, 4, static_cast<std::uint32_t>(-100)), 0u);
  ASSERT_EQ(write(0x607D, 2, 4, 100), 0u);
  nmt(fi::NmtCommand::kStart);
  fi::CspFeedback fb;
  cycle(0x06, 0, fb);
  cycle(0x07, 0, fb);
  cycle(0x0F, 0, fb);
  for (int i = 0; i < 30; ++i) cycle(0x0F, 150, fb);
  EXPECT_EQ(fb.position_actual, 100);
  EXPECT_NE(fb.statusword & fi::statusword::kInternalLimit, 0);
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kOperationEnabled);
}

TEST_F(Fixture, HeartbeatProducerAndInjectedFaults) {
  ASSERT_EQ(write(0x1017, 0, 2, 10), 0u);
  bus.rx.clear();
  for (int i = 0; i < 35; ++i) bus.tick(1000);
  int hb = 0;
  for (const CanFrame& r : bus.rx) hb += r.id == 0x701 ? 1 : 0;
  EXPECT_EQ(hb, 3);
  fi::FaultPlan p;
  p.stop_heartbeat = true;
  drive.set_faults(p);
  bus.rx.clear();
  for (int i = 0; i < 35; ++i) bus.tick(1000);
  EXPECT_TRUE(bus.rx.empty());
  p = {};
  p.abort_sdo = true;
  p.abort_index = 0x6041;
  drive.set_faults(p);
  EXPECT_EQ(sdo(SdoCommand::kUploadRequest, 0x6041, 0).value, fi::abort_code::kGeneral);
  EXPECT_EQ(sdo(SdoCommand::kUploadRequest, 0x1000, 0).command, SdoCommand::kUploadResponse);
  p = {};
  p.drop_tpdo_every = 2;
  drive.set_faults(p);
  nmt(fi::NmtCommand::kStart);
  fi::CspFeedback fb;
  int got = 0;
  for (int i = 0; i < 6; ++i) got += cycle(0x00, 0, fb) ? 1 : 0;
  EXPECT_EQ(got, 3);
  p = {};
  p.malformed = true;
  drive.set_faults(p);
  EXPECT_FALSE(cycle(0x00, 0, fb));
  bool short_tpdo = false;
  for (const CanFrame& r : bus.rx) short_tpdo |= r.id == 0x181 && r.len == 3;
  EXPECT_TRUE(short_tpdo);
  p = {};
  p.delay_tpdo_us = 5000;
  drive.set_faults(p);
  EXPECT_FALSE(cycle(0x00, 0, fb));
  bus.rx.clear();
  for (int i = 0; i < 5; ++i) bus.tick(1000);
  int late = 0;
  for (const CanFrame& r : bus.rx) late += fi::decode_tpdo1(r, fb) == Result::kOk ? 1 : 0;
  EXPECT_EQ(late, 1);
  p = {};
  p.emcy_code = 0x5530;
  p.emcy_after_syncs = 2;
  drive.set_faults(p);
  cycle(0x06, 0, fb);
  cycle(0x07, 0, fb);
  cycle(0x0F, 0, fb);  // enabled at this SYNC (count 0)
  cycle(0x0F, 0, fb);
  cycle(0x0F, 0, fb);
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kOperationEnabled);
  bus.rx.clear();
  cycle(0x0F, 0, fb);
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kFault);
  int emcy = 0;
  for (const CanFrame& r : bus.rx) {
    fi::Emcy e;
    if (fi::decode_emcy(r, e) == Result::kOk && e.code == 0x5530) ++emcy;
  }
  EXPECT_EQ(emcy, 1);
}

TEST_F(Fixture, NmtResetNodeRebootsWithDefaults) {
  ASSERT_EQ(write(0x1017, 0, 2, 10), 0u);
  bus.rx.clear();
  nmt(fi::NmtCommand::kResetNode);
  ASSERT_EQ(bus.rx.size(), 1u);
  EXPECT_EQ(bus.rx[0].id, 0x701u);
  EXPECT_EQ(bus.rx[0].data[0], 0x00);
  EXPECT_EQ(sdo(SdoCommand::kUploadRequest, 0x1017, 0).value, 0u);
}
