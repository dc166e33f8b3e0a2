#include "interop_checks.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <sstream>

namespace tissueq::hil::interop {

std::string g_policy;

namespace {

constexpr std::uint16_t kEnableOperation = 0x000F;
constexpr std::uint16_t kQuickStop = 0x0002;

std::uint16_t word_of(const LogFrame& f) {
  return static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
}

// The drives sent a quick stop (controlword 0x0002 in their command PDO).
std::set<int> quick_stopped(const Outcome& o) {
  std::set<int> s;
  for (const LogFrame& f : o.bus)
    if (is_command(f) && word_of(f) == kQuickStop) s.insert(node_of(f));
  return s;
}

// What a missed-TPDO row beyond the VM's tolerance was: the master's own
// count of it (summary.json can.worst_missed_tpdo_in_row: it stops a run past
// the tolerance), whether the log or the receive queue lost frames, and the
// log around the row's start and end.
std::string missed_row_evidence(const Outcome& o, const Figures& fg) {
  const Feedback& f = fg.feedback;
  std::string e = "drive " + std::to_string(f.worst_node) + " without feedback from " +
                  std::to_string(f.worst_from_us) + " to " + std::to_string(f.worst_to_us) +
                  " us in the can log";
  if (o.summary.is_object()) {
    if (o.summary.contains("can")) e += "; summary can: " + o.summary["can"].dump();
    if (o.summary.contains("can_log")) e += "; can_log: " + o.summary["can_log"].dump();
  }
  e += "\nthe row's start:\n" +
       frames_between(o.bus, f.worst_from_us > 30000 ? f.worst_from_us - 30000 : 0,
                      f.worst_from_us + 50000, 40);
  e += "the row's end:\n" + frames_between(o.bus, f.worst_to_us > 50000 ? f.worst_to_us - 50000 : 0,
                                           f.worst_to_us + 30000, 40);
  return e;
}

}  // namespace

std::uint64_t last_frame(const Outcome& o, std::uint32_t id, std::uint64_t until_us) {
  std::uint64_t t = 0;
  for (const LogFrame& f : o.bus)
    if (!f.error && f.id == id && (until_us == 0 || f.t_us < until_us)) t = f.t_us;
  return t;
}

void report_result(const RunSpec& spec, const Outcome& o) {
  char line[256];
  std::snprintf(line, sizeof line, "[matrix] %s %s exit=%d wall_s=%.1f\n", spec.name.c_str(),
                ::testing::Test::HasFailure() ? "FAILED" : "ok", o.rc, o.wall_s);
  report(line);
}

void expect_ramp_and_sigterm(const RunSpec& spec, const Outcome& o) {
  ASSERT_NE(o.sigterm_us, 0u) << "no ramp held within the run: " << o.out;
  EXPECT_EQ(o.rc, 0) << o.out;
  EXPECT_TRUE(o.can_log) << "no --can-log file";
  ASSERT_TRUE(o.summary.is_object()) << "no summary.json";
  EXPECT_TRUE(o.summary["interrupted"].get<bool>());
  EXPECT_TRUE(o.summary["fault"].is_null()) << o.summary["fault"].dump();
  EXPECT_TRUE(o.summary["shutdown"]["acknowledged"].get<bool>()) << o.summary["shutdown"].dump();
  for (int n = 1; n <= 4; ++n)  // the interop line of each drive after start-up
    EXPECT_NE(o.out.find("run: arm node " + std::to_string(n) + ":"), std::string::npos) << n;
  // The ramp: a target moved >= 500 counts, and wherever a moved target held
  // 5 SYNCs the drive's position actual answering that SYNC was on it.
  const std::uint64_t stop = first_stop(o.bus);
  ASSERT_GT(stop, o.sigterm_us) << "the quick stop came before the SIGTERM";
  const Follow fw = follow(o.bus, stop, 5);
  EXPECT_GE(fw.largest_move, 500);
  EXPECT_GE(fw.holds, 1) << "no moved target held 5 SYNCs";
  EXPECT_LE(fw.worst_error, 2) << "position actual after a 5-SYNC hold, counts";
  EXPECT_LE(fw.worst_lag, 2000) << "following error window";
  char line[256];
  std::snprintf(line, sizeof line,
                "[matrix] %s ramp: largest move %d counts, %d holds, error after hold <= %d, "
                "lag <= %d counts\n",
                spec.name.c_str(), fw.largest_move, fw.holds, fw.worst_error, fw.worst_lag);
  report(line);
  EXPECT_EQ(quick_stopped(o).size(), 4u);
  // Acknowledged on the bus: after the quick stop every drive's heartbeat
  // says pre-operational (0x7F).
  for (int n = 1; n <= 4; ++n) {
    bool pre_op = false;
    for (const LogFrame& f : o.bus)
      pre_op |= f.t_us > stop && f.id == 0x700u + static_cast<std::uint32_t>(n) &&
                f.data.size() == 1 && f.data[0] == 0x7F;
    EXPECT_TRUE(pre_op) << "drive " << n << " never said pre-operational after the stop";
  }
  const Figures fg = figures(o, o.sigterm_us);
  print_figures(spec, o, fg, "sigterm_stop");
  // The handler sets a flag, main polls it every 20 ms, the next cycle stops.
  EXPECT_LE(fg.stop_ms, 20.0 + 2 * kPeriodMs + slack_ms());
  // The master's own count of the same (it would have stopped past it).
  if (o.summary.is_object() && o.summary.contains("can")) {
    ASSERT_TRUE(o.summary["can"].contains("worst_missed_tpdo_in_row")) << o.summary["can"].dump();
    EXPECT_LE(o.summary["can"]["worst_missed_tpdo_in_row"].get<int>(), kVmMaxMissedTpdo)
        << o.summary["can"].dump();
  }
  EXPECT_LE(fg.feedback.worst_in_row, kVmMaxMissedTpdo)
      << "the config tolerates " << kVmMaxMissedTpdo << "; " << missed_row_evidence(o, fg);
}

void expect_fault_stop(const RunSpec& spec, const Outcome& o, const char* reason, int node,
                       int exit_code, std::uint64_t evidence_us, double not_before_ms,
                       double bound_ms, const char* what) {
  EXPECT_EQ(o.rc, exit_code) << o.out;
  EXPECT_TRUE(o.can_log) << "no --can-log file";
  ASSERT_TRUE(o.summary.is_object()) << "no summary.json";
  ASSERT_TRUE(o.summary["fault"].is_object()) << o.summary.dump();
  EXPECT_EQ(o.summary["fault"]["reason"], reason) << o.summary["fault"].dump();
  EXPECT_EQ(o.summary["fault"]["node"], node) << o.summary["fault"].dump();
  EXPECT_NE(o.out.find(std::string("fail-safe stop: fault ") + reason), std::string::npos) << o.out;
  EXPECT_EQ(quick_stopped(o).size(), 4u) << "quick stop not sent to every drive";
  ASSERT_NE(evidence_us, 0u) << "the fault's evidence is not in the can log";
  const Figures fg = figures(o, evidence_us);
  print_figures(spec, o, fg, what);
  ASSERT_GE(fg.stop_ms, 0.0) << "no quick stop after the evidence";
  EXPECT_GE(fg.stop_ms, not_before_ms);
  EXPECT_LE(fg.stop_ms, bound_ms);
}

void expect_refused(const Outcome& o, const std::string& line_regex) {
  EXPECT_EQ(o.rc, 1) << o.out;
  const std::regex re(line_regex);
  bool found = false;
  std::istringstream in(o.out);
  for (std::string l; std::getline(in, l);) found |= std::regex_match(l, re);
  EXPECT_TRUE(found) << "no line matching\n  " << line_regex << "\nin\n" << o.out;
  for (const LogFrame& f : o.bus)
    EXPECT_FALSE(is_command(f) && word_of(f) == kEnableOperation)
        << "drive " << node_of(f) << " commanded to operation enabled";
}

}  // namespace tissueq::hil::interop

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc >= 2) tissueq::hil::interop::g_policy = argv[1];
  return RUN_ALL_TESTS();
}
