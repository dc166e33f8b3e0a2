// The interop matrix's can-log figures on hand-made logs (no bus needed):
// command / feedback PDOs by what they carry, missed feedback per cycle, the
// ramp-and-hold trigger, positions following targets.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "interop_log.hpp"

namespace iop = tissueq::hil::interop;

namespace {

std::string at(int ms, const char* frame) {
  char b[64];
  std::snprintf(b, sizeof b, "(%d.%06d) vcan0 %s\n", 100 + ms / 1000, (ms % 1000) * 1000, frame);
  return b;
}

// Node 1 commanded in RPDO1 and answering in TPDO1, node 2 in RPDO3 / TPDO3
// (fixed-mapping); 3 and 4 answer every SYNC. Node 2's target ramps 0 -> 1000
// in cycles 2..3 and holds; node 1's feedback is missing in cycle 4.
std::string log_text(int node2_missing_cycle = -1) {
  std::string l;
  for (int c = 0; c < 10; ++c) {
    const int t = 10 * c;
    l += at(t, "201#0F0000000000");
    l += at(t, c < 2 ? "402#0F0000000000" : c == 2 ? "402#0F00F4010000" : "402#0F00E8030000");
    l += at(t + 1, "080#");
    if (c != 4) l += at(t + 2, "181#270600000000");
    if (c != node2_missing_cycle) l += at(t + 2, c < 3 ? "382#270600000000" : "382#2706E8030000");
    l += at(t + 3, "183#270600000000");
    l += at(t + 3, "184#270600000000");
    l += at(t + 3, "282#2706000000");  // TPDO2 of fixed-mapping: 5 bytes, not feedback
  }
  l += at(100, "402#020000000000");  // quick stop in RPDO3
  return l;
}

}  // namespace

TEST(HilInteropLog, PdosByWhatTheyCarry) {
  const auto bus = tissueq::hil::parse_log_text(log_text());
  EXPECT_EQ(iop::first_stop(bus), 100100000u);
  EXPECT_EQ(iop::all_drives_enabled(bus), 100003000u);
  EXPECT_EQ(iop::syncs_between(bus, 100000000u, 100100000u), 10);
  // 9 closed cycles (the 10th is closed by no SYNC); node 1 missed one.
  const iop::Feedback fb = iop::missed_feedback(bus, iop::first_stop(bus));
  EXPECT_EQ(fb.cycles, 9);
  EXPECT_EQ(fb.missed, 1);
  EXPECT_EQ(fb.worst_in_row, 1);
  // The row: node 1 in cycle 4, between its SYNC (41 ms) and the next (51 ms).
  EXPECT_EQ(fb.worst_node, 1);
  EXPECT_EQ(fb.worst_from_us, 100041000u);
  EXPECT_EQ(fb.worst_to_us, 100051000u);
  // The evidence around it: cycle 4's SYNC, then no 181 before the next SYNC.
  const std::string e = iop::frames_between(bus, fb.worst_from_us, fb.worst_to_us, 100);
  EXPECT_EQ(e.rfind("  100041000 +0 080 []\n", 0), 0u) << e;
  EXPECT_EQ(e.find(" 181 "), std::string::npos) << e;
  EXPECT_NE(e.find("100051000 +"), std::string::npos) << e;
  const std::string cut = iop::frames_between(bus, fb.worst_from_us, fb.worst_to_us, 2);
  EXPECT_NE(cut.find("... 6 more frames"), std::string::npos) << cut;
}

TEST(HilInteropLog, TheLongestRowIsTheOneReported) {
  std::string l;
  for (int c = 0; c < 12; ++c) {
    const int t = 10 * c;
    for (const char* cmd :
         {"201#0F0000000000", "202#0F0000000000", "203#0F0000000000", "204#0F0000000000"})
      l += at(t, cmd);
    l += at(t + 1, "080#");
    if (c != 2) l += at(t + 2, "181#270600000000");
    if (c < 5 || c > 7) l += at(t + 2, "182#270600000000");  // node 2: cycles 5, 6, 7
    l += at(t + 3, "183#270600000000");
    l += at(t + 3, "184#270600000000");
  }
  const iop::Feedback fb = iop::missed_feedback(tissueq::hil::parse_log_text(l), 0);
  EXPECT_EQ(fb.missed, 4);
  EXPECT_EQ(fb.worst_in_row, 3);
  EXPECT_EQ(fb.worst_node, 2);
  EXPECT_EQ(fb.worst_from_us, 100051000u);
  EXPECT_EQ(fb.worst_to_us, 100081000u);
}

TEST(HilInteropLog, RampThenHoldAndFollow) {
  const auto bus = tissueq::hil::parse_log_text(log_text());
  iop::RampWatch w(500, 5);
  int fired_at = -1, syncs = 0;
  for (const auto& f : bus) {
    syncs += iop::is_command(f) || !tissueq::hil::is_sync(f) ? 0 : 1;
    if (w.feed(f) && fired_at < 0) fired_at = syncs;
  }
  EXPECT_EQ(fired_at, 8);  // last change in cycle 3, 5 SYNCs later (cycles 3..7)
  const iop::Follow fw = iop::follow(bus, iop::first_stop(bus), 5);
  EXPECT_EQ(fw.largest_move, 1000);
  EXPECT_GE(fw.holds, 1);
  EXPECT_EQ(fw.worst_error, 0);  // on target at the hold
  EXPECT_EQ(fw.worst_lag, 500);  // cycle 2: target 500, actual 0
  iop::RampWatch never(2000, 5);
  for (const auto& f : bus) EXPECT_FALSE(never.feed(f));
}

// Under TCG 10-40 % of the feedback PDOs answer a later SYNC: a hold whose
// feedback after its 5th SYNC (cycle 7) is late is checked on the next one,
// once per target.
TEST(HilInteropLog, AHoldWhoseFeedbackIsLateIsCheckedOnTheNextOne) {
  const iop::Follow on_time = iop::follow(tissueq::hil::parse_log_text(log_text()), 0, 5);
  EXPECT_EQ(on_time.holds, 1);
  const auto bus = tissueq::hil::parse_log_text(log_text(7));
  const iop::Follow fw = iop::follow(bus, iop::first_stop(bus), 5);
  EXPECT_EQ(fw.holds, 1);
  EXPECT_EQ(fw.worst_error, 0);
}
