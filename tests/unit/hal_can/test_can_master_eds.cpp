// CanMaster with each drive's EDS (AxisConfig::eds, arm.axes[].eds): every
// personality with its own file from firmware_if/eds/ starts, or (no-csp) is
// refused before any SDO; writes only to what the file declares writable; a
// fixed mapping used as declared, no re-mapping tried; the refusal of a
// needed read-only object; the cycle still allocates nothing. The SDO request
// counts with and without EDS are printed as "[eds] ..." (docs/hal_can.md).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "alloc_guard.hpp"
#include "interop_rig.hpp"
#include "tissueq/firmware_if/eds.hpp"

namespace fi = tissueq::firmware_if;
namespace eds = tissueq::firmware_if::eds;
namespace hal = tissueq::hal;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::test::all;
using tissueq::hal_can::test::make_rig;
using tissueq::hal_can::test::Personalities;
using tissueq::hal_can::test::Rig;
using Phase = CanMaster::Phase;
using P = fi::Personality;

namespace {

std::string eds_path(P p) {
  return std::string(TISSUEQ_SOURCE_DIR) + "/firmware_if/eds/" + fi::to_string(p) + ".eds";
}

// Gives axis a the facts of `text` (parsed as `source`, node id a + 1).
void give_eds_text(Rig& r, std::size_t a, const std::string& text, const std::string& source) {
  const eds::EdsLoad l = eds::parse_eds(text, source, static_cast<std::uint8_t>(a + 1));
  ASSERT_TRUE(l.ok) << l.error;
  tissueq::hal_can::set_axis_eds(r.cfg.axes[a].eds, eds::make_drive_facts(l.eds), source.c_str());
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A rig of these personalities, each axis given its personality's EDS file.
std::unique_ptr<Rig> rig_with_eds(const Personalities& ps) {
  auto r = make_rig(ps);
  for (std::size_t a = 0; a < 4; ++a)
    give_eds_text(*r, a, read_text(eds_path(ps[a])), eds_path(ps[a]));
  r->record = true;
  return r;
}

struct SdoRequest {
  std::uint8_t node;
  bool write;  // download (initiate) request
  std::uint16_t index;
  std::uint8_t sub;
};

// The SDO requests (initiate upload / download) the master sent.
std::vector<SdoRequest> sdo_requests(const Rig& r) {
  std::vector<SdoRequest> v;
  for (const auto& s : r.sent) {
    const fi::CanFrame& f = s.frame;
    if (f.id <= 0x600 || f.id > 0x67F || f.len != 8) continue;
    const unsigned ccs = f.data[0] >> 5;
    if (ccs != 1 && ccs != 2) continue;
    v.push_back({static_cast<std::uint8_t>(f.id - 0x600), ccs == 1,
                 static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8)), f.data[3]});
  }
  return v;
}

int count(const std::vector<SdoRequest>& v, std::uint8_t node, bool writes_only,
          bool (*match)(const SdoRequest&)) {
  int n = 0;
  for (const SdoRequest& q : v)
    if (q.node == node && (!writes_only || q.write) && match(q)) ++n;
  return n;
}
bool any(const SdoRequest&) {
  return true;
}
bool mapping_object(const SdoRequest& q) {
  return (q.index & 0xFF00) == 0x1600 || (q.index & 0xFF00) == 0x1A00;
}

class WithEds : public ::testing::TestWithParam<P> {};

std::string name(const ::testing::TestParamInfo<P>& i) {
  std::string s = fi::to_string(i.param);
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

}  // namespace

TEST_P(WithEds, StartsWithItsOwnEdsAndTheCycleDoesNotAllocate) {
  auto plain = make_rig(all(GetParam()));
  plain->record = true;
  ASSERT_EQ(plain->startup(), Phase::kRunning) << plain->m.failure_text();
  auto r = rig_with_eds(all(GetParam()));
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  const int without = count(sdo_requests(*plain), 1, false, any);
  const int with = count(sdo_requests(*r), 1, false, any);
  EXPECT_LE(with, without);
  EXPECT_EQ(r->m.command_layout(0).cob_id, plain->m.command_layout(0).cob_id);
  EXPECT_EQ(r->m.feedback_layout(0).cob_id, plain->m.feedback_layout(0).cob_id);
  std::printf(
      "[eds] %s: SDO requests to node 1: %d without EDS, %d with (writes %d / %d); "
      "start-up %d / %d periods\n",
      fi::to_string(GetParam()), without, with, count(sdo_requests(*plain), 1, true, any),
      count(sdo_requests(*r), 1, true, any), plain->periods, r->periods);
  hal::ArmState st;
  ASSERT_TRUE(r->first(st));
  std::int32_t lag = 0;
  EXPECT_TRUE(tissueq::hal_can::test::ramp(*r, st, 100, 20, lag)) << r->m.failure_text();
  r->record = false;
  const hal::ArmCommand c = r->hold(st);
  r->bus.rx.reserve(8192);
  tissueq::test::AllocGuard g;
  int ok = 0;
  for (int i = 0; i < 200; ++i) {
    r->bus.tick(r->cfg.period_us);
    for (const fi::CanFrame& f : r->bus.rx) r->m.on_frame(f, r->bus.now_us);
    r->bus.rx.clear();
    fi::Outbox tx;
    ok += r->m.read_cycle(r->bus.now_us, st, tx).is_ok() ? 1 : 0;
    for (std::size_t k = 0; k < tx.size(); ++k) r->bus.send(tx[k]);
    fi::Outbox o;
    ok += r->m.write_cycle(c, o).is_ok() ? 1 : 0;
    for (std::size_t k = 0; k < o.size(); ++k) r->bus.send(o[k]);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_EQ(ok, 400);
}

INSTANTIATE_TEST_SUITE_P(Personalities, WithEds,
                         ::testing::Values(P::kFull, P::kMinimal, P::kFixedMapping, P::kStrictRemap,
                                           P::kBootsInFault, P::kHeartbeatAtBoot, P::kWriteOnlyMode,
                                           P::kMsPeriod),
                         name);

TEST(CanMasterEds, NoCspDriveIsRefusedByItsEdsBeforeAnySdo) {
  auto r = rig_with_eds({P::kFull, P::kNoCsp, P::kFull, P::kFull});
  ASSERT_EQ(r->startup(), Phase::kFailed);
  EXPECT_EQ(std::string(r->m.failure_text()),
            "start-up (eds): node 2: 0x6502 has no CSP bit (modes 0x00000065) in EDS " +
                eds_path(P::kNoCsp) +
                ": this drive cannot run tissueq (needs mode 8, cyclic synchronous position); "
                "change: a drive or firmware with CSP for arm.axes[1]");
  EXPECT_TRUE(sdo_requests(*r).empty());
  EXPECT_TRUE(r->sent.empty());  // not even NMT
  // Without the file the drive's 0x6502 answer refuses it, after the probe.
  auto plain = make_rig({P::kFull, P::kNoCsp, P::kFull, P::kFull});
  plain->record = true;
  ASSERT_EQ(plain->startup(), Phase::kFailed);
  const int without = count(sdo_requests(*plain), 2, false, any);
  EXPECT_GT(without, 0);
  std::printf("[eds] no-csp: SDO requests to node 2: %d without EDS (writes %d), 0 with\n", without,
              count(sdo_requests(*plain), 2, true, any));
  for (const fi::Drive& d : r->drives) EXPECT_EQ(d.nmt_state(), fi::NmtState::kPreOperational);
}

TEST(CanMasterEds, OptionalObjectsTheEdsLacksGetNoWrite) {
  // full.eds: no 0x100C/0x100D guarding, no TPDO event timer 0x1800:5;
  // minimal.eds besides: no 0x1016, 0x6065, 0x607D. Without the files the
  // master tries each (and the drive aborts).
  auto plain = make_rig({P::kFull, P::kMinimal, P::kFull, P::kFull});
  plain->record = true;
  ASSERT_EQ(plain->startup(), Phase::kRunning) << plain->m.failure_text();
  auto r = rig_with_eds({P::kFull, P::kMinimal, P::kFull, P::kFull});
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  const auto guarding = [](const SdoRequest& q) { return q.index == 0x100C || q.index == 0x100D; };
  const auto event_timer = [](const SdoRequest& q) {
    return (q.index & 0xFF00) == 0x1800 && q.sub == 5;
  };
  const auto minimal_lacks = [](const SdoRequest& q) {
    return q.index == 0x1016 || q.index == 0x6065 || q.index == 0x607D || q.index == 0x60C2 ||
           (q.index == 0x1018 && q.sub >= 2);
  };
  for (std::uint8_t node : {1, 2}) {
    EXPECT_GT(count(sdo_requests(*plain), node, true, guarding), 0) << int(node);
    EXPECT_EQ(count(sdo_requests(*r), node, true, guarding), 0) << int(node);
    EXPECT_GT(count(sdo_requests(*plain), node, true, event_timer), 0) << int(node);
    EXPECT_EQ(count(sdo_requests(*r), node, true, event_timer), 0) << int(node);
  }
  EXPECT_GT(count(sdo_requests(*plain), 2, false, minimal_lacks), 0);
  EXPECT_EQ(count(sdo_requests(*r), 2, false, minimal_lacks), 0);  // not even read
  EXPECT_FALSE(r->m.interop(1).consumer_heartbeat);
  EXPECT_FALSE(r->m.identity(1).has_product_code);
}

TEST(CanMasterEds, ANeededObjectReadOnlyInTheEdsIsRefusedWithOneLine) {
  std::string text = read_text(eds_path(P::kFull));
  const std::size_t at = text.find("[1017]");
  ASSERT_NE(at, std::string::npos);
  const std::size_t acc = text.find("AccessType=rw", at);
  ASSERT_NE(acc, std::string::npos);
  text.replace(acc, 13, "AccessType=ro");
  auto r = rig_with_eds(all(P::kFull));
  give_eds_text(*r, 2, text, "ro-heartbeat.eds");
  ASSERT_EQ(r->startup(), Phase::kFailed);
  EXPECT_EQ(std::string(r->m.failure_text()),
            "start-up (eds): node 3: 0x1017:0 (producer heartbeat time) is read-only (ro) in EDS "
            "ro-heartbeat.eds: tissueq writes it at start-up; change: a drive whose 0x1017 is "
            "writable (tissueq supervises each drive by its heartbeat), or arm.axes[2].eds if the "
            "file is not this drive's");
  EXPECT_TRUE(r->sent.empty());
}

TEST(CanMasterEds, FixedMappingDriveStartsOnItsDeclaredPdosWithoutRemapAttempts) {
  auto plain = make_rig(all(P::kFixedMapping));
  plain->record = true;
  ASSERT_EQ(plain->startup(), Phase::kRunning) << plain->m.failure_text();
  auto r = rig_with_eds(all(P::kFixedMapping));
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  // Without the file the re-mapping is tried (its first write, 0x1400:1
  // disable, aborts 0x06010002 and ends the group); with it nothing is tried:
  // no write to a mapping object 0x16xx / 0x1Axx nor to a COB-ID.
  const auto remap = [](const SdoRequest& q) {
    return mapping_object(q) || ((q.index == 0x1400 || q.index == 0x1800) && q.sub == 1);
  };
  for (std::uint8_t node = 1; node <= 4; ++node) {
    EXPECT_GT(count(sdo_requests(*plain), node, true, remap), 0) << int(node);
    EXPECT_EQ(count(sdo_requests(*r), node, true, mapping_object), 0) << int(node);
    EXPECT_EQ(count(sdo_requests(*r), node, true, remap), 0) << int(node);
    const std::size_t a = node - 1u;
    EXPECT_EQ(r->m.interop(a).rpdo, 3);
    EXPECT_EQ(r->m.interop(a).tpdo, 3);
    EXPECT_FALSE(r->m.interop(a).rpdo_remapped);
    EXPECT_EQ(r->m.interop(a).remap_refusal, 0u);  // nothing tried, nothing refused
  }
  // Only the declared PDO3 pair is read back (no other mapping object read).
  const auto other_mapping = [](const SdoRequest& q) {
    return mapping_object(q) && (q.index & 0xFF) != 2;
  };
  EXPECT_EQ(count(sdo_requests(*r), 1, false, other_mapping), 0);
  hal::ArmState st;
  ASSERT_TRUE(r->first(st));
  std::int32_t lag = 0;
  EXPECT_TRUE(tissueq::hal_can::test::ramp(*r, st, 100, 20, lag)) << r->m.failure_text();
}

TEST(CanMasterEds, TheFilesOfHeartbeatAtBootWriteOnlyModeAndMsPeriodShapeThePlan) {
  // Nodes 1..3: heartbeat-at-boot (no 0x1018:4), write-only-mode (0x6060 wo,
  // no 0x60C2), ms-period (0x60C2:2 ro = -3, 0x1006 present); node 4 full.
  const Personalities ps = {P::kHeartbeatAtBoot, P::kWriteOnlyMode, P::kMsPeriod, P::kFull};
  auto plain = make_rig(ps);
  plain->record = true;
  ASSERT_EQ(plain->startup(), Phase::kRunning) << plain->m.failure_text();
  auto r = rig_with_eds(ps);
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  const auto serial = [](const SdoRequest& q) { return q.index == 0x1018 && q.sub == 4; };
  const auto period = [](const SdoRequest& q) { return q.index == 0x60C2; };
  const auto exponent = [](const SdoRequest& q) { return q.index == 0x60C2 && q.sub == 2; };
  const auto sync_period = [](const SdoRequest& q) { return q.index == 0x1006; };
  const auto mode = [](const SdoRequest& q) { return q.index == 0x6060; };
  EXPECT_GT(count(sdo_requests(*plain), 1, false, serial), 0);
  EXPECT_EQ(count(sdo_requests(*r), 1, false, serial), 0);  // the EDS has no 0x1018:4
  EXPECT_GT(count(sdo_requests(*plain), 2, false, period), 0);
  EXPECT_EQ(count(sdo_requests(*r), 2, false, period), 0);  // no 0x60C2 in its EDS
  EXPECT_EQ(count(sdo_requests(*r), 2, true, mode), 1);     // 0x6060 = 8 written, never read
  EXPECT_EQ(count(sdo_requests(*r), 2, false, mode), 1);
  EXPECT_GT(count(sdo_requests(*plain), 3, true, exponent), 0);  // tried, refused (ro)
  EXPECT_EQ(count(sdo_requests(*r), 3, true, exponent), 0);      // ro in the EDS: not tried
  EXPECT_EQ(count(sdo_requests(*r), 3, true, sync_period), 1);
  EXPECT_EQ(r->drives[2].od().get(0x1006, 0), r->cfg.period_us);  // no sync timeout to come
  EXPECT_FALSE(r->m.interop(1).interpolation_period);
  EXPECT_TRUE(r->m.interop(2).interpolation_period);
  EXPECT_EQ(r->m.interop(2).period_exponent, -3);
  EXPECT_FALSE(r->m.identity(0).has_serial);
  hal::ArmState st;
  ASSERT_TRUE(r->first(st));
  std::int32_t lag = 0;
  EXPECT_TRUE(tissueq::hal_can::test::ramp(*r, st, 100, 20, lag)) << r->m.failure_text();
}
