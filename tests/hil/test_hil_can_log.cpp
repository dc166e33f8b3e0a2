// The --can-log frame log end to end: CanArm against four emulated drives with
// its FrameLog drained by a CanLogWriter, one raw error frame injected on the
// bus; then the produced file replayed by can-utils' canplayer while candump
// listens: the frames candump sees are, in order, the frames of the log.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "can_arm_rig.hpp"
#include "hil_support.hpp"
#include "tissueq/hal_can/can_log_writer.hpp"

namespace fi = tissueq::firmware_if;
namespace fs = std::filesystem;
namespace hal = tissueq::hal;
using tissueq::hal_can::CanArm;
using tissueq::hal_can::CanLogWriter;
using tissueq::hal_can::FrameLog;
using tissueq::hil::Proc;

namespace {

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// "(1700000000.000001) vcan0 181#0102" -> "181#0102".
std::string frame_part(const std::string& line) {
  const std::size_t sp = line.rfind(' ');
  return sp == std::string::npos ? line : line.substr(sp + 1);
}

std::size_t count_prefix(const std::vector<std::string>& frames, const std::string& prefix) {
  std::size_t n = 0;
  for (const std::string& f : frames) n += f.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

// Sends `marker` every 200 ms until candump's output file shows it (candump is
// then listening) or 20 s pass.
bool until_dumped(tissueq::hil::Master& m, const fs::path& out, const std::string& marker,
                  const fi::CanFrame& f) {
  for (int i = 0; i < 100; ++i) {
    m.send(f);
    m.drain(200);
    for (const std::string& l : lines_of(out))
      if (frame_part(l) == marker) return true;
  }
  return false;
}

}  // namespace

TEST(HilCanLog, ArmFramesAreLoggedAndReplayWithCanplayer) {
  const fs::path dir =
      fs::temp_directory_path() / ("tissueq-hil-canlog-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "bus.log";
  auto ring = std::make_unique<FrameLog>();
  CanLogWriter writer(*ring, tissueq::hil::kIface, log.string());
  writer.start();
  int n = 0;
  {
    Proc emu(tissueq::hil::emulator("1-4"));
    CanArm arm;
    ASSERT_TRUE(arm.configure(tissueq::hil::kIface, tissueq::hil::hil_config()))
        << arm.last_error();
    arm.set_frame_log(ring.get());
    ASSERT_TRUE(arm.enable()) << arm.last_error();
    hal::ArmState st;
    ASSERT_FALSE(arm.read(st).is_fail_safe());
    hal::ArmCommand cmd;
    cmd.position_m = st.position_m;
    tissueq::hil::Master other;  // a second node on the bus: plays the controller's error report
    n = tissueq::hil::servo(arm, 40, st, cmd, [&](int i, hal::ArmCommand&) {
      if (i != 10) return;
      // Protocol violation (class 0x08), frame-format error (data[2] 0x02): counted,
      // not a bus fault.
      fi::CanFrame e;
      e.id = 0x008;
      e.flags = fi::frame_flag::kError;
      e.len = 8;
      e.data[2] = 0x02;
      other.send(e);
    });
    // A VM stall may end the run in a safe stop early; the log must hold
    // whatever happened, so the counts below follow n.
    EXPECT_GE(n, 10);
    if (n > 10) {
      EXPECT_EQ(arm.master().counters().error_frames, 1u);
    }
    EXPECT_TRUE(arm.disable()) << arm.last_error();
    arm.set_frame_log(nullptr);
  }
  writer.stop();
  EXPECT_EQ(writer.dropped(), 0u);
  const std::vector<std::string> lines = lines_of(log);
  ASSERT_EQ(lines.size(), writer.written());
  const std::regex line_re(
      R"(\(\d{10}\.\d{6}\) vcan0 ([0-9A-F]{3}|[0-9A-F]{8})#(([0-9A-F]{2}){0,8}|R[0-8]?))");
  std::vector<std::string> frames;
  for (const std::string& l : lines) {
    EXPECT_TRUE(std::regex_match(l, line_re)) << l;
    frames.push_back(frame_part(l));
  }
  // n servo cycles + start-up + shutdown: SYNC and RPDO1 to every drive each
  // cycle, TPDO1 from each, NMT start per node, and the one error frame (rx).
  EXPECT_GE(count_prefix(frames, "080#"), static_cast<std::size_t>(n));
  for (const char* id : {"201#", "202#", "203#", "204#", "181#", "182#", "183#", "184#"})
    EXPECT_GE(count_prefix(frames, id), static_cast<std::size_t>(n)) << id;
  for (const char* start : {"000#0101", "000#0102", "000#0103", "000#0104"})
    EXPECT_EQ(count_prefix(frames, start), 1u) << start;
  if (n > 10) {
    EXPECT_EQ(count_prefix(frames, "20000008#0000020000000000"), 1u);
  }

  // Replay: candump listens (every id, 0:0, and every error class, #FFFFFFFF:
  // -e would be human-readable, which -L refuses); canplayer sends the log.
  const fs::path dump = dir / "replay.log";
  tissueq::hil::Master m;
  // -r: a 4 MiB receive buffer, so that a stalled candump (VM) loses nothing.
  Proc candump({"candump", "-L", "-r", "4194304", "vcan0,0:0,#FFFFFFFF"}, dump.string());
  fi::CanFrame begin, end;
  begin.id = 0x7E5;
  end.id = 0x7E6;
  ASSERT_TRUE(until_dumped(m, dump, "7E5#", begin)) << "candump never listened";
  EXPECT_EQ(tissueq::hil::run({"canplayer", "-I", log.string(), "vcan0=vcan0"}), 0);
  ASSERT_TRUE(until_dumped(m, dump, "7E6#", end));
  candump.stop();
  std::vector<std::string> replayed;
  bool in = false;
  for (const std::string& l : lines_of(dump)) {
    const std::string f = frame_part(l);
    if (f == "7E5#") {
      in = true;
      replayed.clear();
    } else if (f == "7E6#") {
      break;
    } else if (in) {
      replayed.push_back(f);
    }
  }
  EXPECT_EQ(replayed.size(), frames.size());
  EXPECT_EQ(replayed, frames);
  fs::remove_all(dir);
}
