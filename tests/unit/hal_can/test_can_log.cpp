// The can-utils log lines of hand-made frames (expected lines written by hand
// from lib.c's sprint_canframe and candump's "(%010lu.%06lu) %s %s" line), the
// writer's atomic commit and the ring's drop counting.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "tissueq/hal_can/can_log_writer.hpp"

namespace fi = tissueq::firmware_if;
namespace fs = std::filesystem;
using tissueq::hal_can::CanLogWriter;
using tissueq::hal_can::format_can_log_line;
using tissueq::hal_can::FrameLog;
using tissueq::hal_can::LoggedFrame;

namespace {

LoggedFrame rec(std::uint64_t t_us, std::uint32_t id, std::initializer_list<std::uint8_t> data,
                std::uint8_t flags = 0, bool tx = true) {
  LoggedFrame r;
  r.realtime_us = t_us;
  r.frame.id = id;
  r.frame.flags = flags;
  r.frame.len = static_cast<std::uint8_t>(data.size());
  std::size_t i = 0;
  for (std::uint8_t b : data) r.frame.data[i++] = b;
  r.tx = tx;
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("tissueq-canlog-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(CanLogLine, StandardFrameAsCandumpWritesIt) {
  // The example of can-utils' own documentation: an RPDO-like 6-byte frame.
  EXPECT_EQ(format_can_log_line(
                rec(1436509052249713ull, 0x18A, {0x0F, 0x00, 0xA0, 0x86, 0x01, 0x00}), "vcan0"),
            "(1436509052.249713) vcan0 18A#0F00A0860100\n");
}

TEST(CanLogLine, SecondsAndMicrosecondsAreZeroPadded) {
  EXPECT_EQ(format_can_log_line(rec(1000002ull, 0x080, {}), "can0"),
            "(0000000001.000002) can0 080#\n");
  EXPECT_EQ(format_can_log_line(rec(0, 0x000, {0x01, 0x00}), "can0"),
            "(0000000000.000000) can0 000#0100\n");
}

TEST(CanLogLine, ExtendedIdHasEightDigits) {
  EXPECT_EQ(
      format_can_log_line(
          rec(1700000000000001ull, 0x12345678, {0xDE, 0xAD}, fi::frame_flag::kExtended), "vcan0"),
      "(1700000000.000001) vcan0 12345678#DEAD\n");
  // A small extended id still gets eight digits (that is how it reads back as extended).
  EXPECT_EQ(
      format_can_log_line(rec(1700000000000001ull, 0x7F, {}, fi::frame_flag::kExtended), "vcan0"),
      "(1700000000.000001) vcan0 0000007F#\n");
}

TEST(CanLogLine, RemoteFrameIsRWithItsDlc) {
  LoggedFrame r = rec(1700000000123456ull, 0x701, {}, fi::frame_flag::kRemote);
  EXPECT_EQ(format_can_log_line(r, "vcan0"), "(1700000000.123456) vcan0 701#R\n");
  r.frame.len = 5;
  EXPECT_EQ(format_can_log_line(r, "vcan0"), "(1700000000.123456) vcan0 701#R5\n");
}

TEST(CanLogLine, ErrorFrameCarriesCanErrFlagAndEightDataBytes) {
  // Bus-off (class 0x40) as the kernel reports it: DLC 8, CAN_ERR_FLAG 0x20000000.
  EXPECT_EQ(format_can_log_line(rec(1700000000000000ull, 0x040, {0, 0, 0, 0, 0, 0, 0, 0},
                                    fi::frame_flag::kError, false),
                                "vcan0"),
            "(1700000000.000000) vcan0 20000040#0000000000000000\n");
  // Controller problem (0x04), rx error-passive (data[1] = 0x10), counters 0x80/0x7F.
  EXPECT_EQ(format_can_log_line(rec(1700000000000000ull, 0x004, {0, 0x10, 0, 0, 0, 0, 0x80, 0x7F},
                                    fi::frame_flag::kError, false),
                                "can0"),
            "(1700000000.000000) can0 20000004#001000000000807F\n");
}

TEST(CanLogLine, TooSmallBufferGivesZeroAndAnEmptyString) {
  char buf[10];
  EXPECT_EQ(format_can_log_line(rec(1, 0x181, {1, 2, 3}), "vcan0", buf, sizeof buf), 0u);
  EXPECT_STREQ(buf, "");
  char big[64];
  EXPECT_EQ(format_can_log_line(rec(1, 0x181, {1, 2, 3}), "vcan0", big, sizeof big),
            37u);  // 19 + 1 + 5 + 1 + 10 + "\n"
  EXPECT_STREQ(big, "(0000000000.000001) vcan0 181#010203\n");
}

TEST(CanLogWriter, WritesEveryLineInOrderAndCommitsOnlyOnStop) {
  const fs::path dir = scratch("order");
  const fs::path path = dir / "bus.log";
  auto ring = std::make_unique<FrameLog>();
  CanLogWriter w(*ring, "vcan0", path.string());
  w.start();
  std::string expected;
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const LoggedFrame r = rec(1700000000000000ull + i, 0x200 + (i % 4),
                              {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8)});
    expected += format_can_log_line(r, "vcan0");
    while (!ring->push(r)) std::this_thread::yield();  // never drops: we wait for room
  }
  // Until stop() the log is only a temporary file: nothing at `path`.
  EXPECT_FALSE(fs::exists(path));
  w.stop();
  EXPECT_EQ(w.written(), 3000u);
  EXPECT_EQ(w.dropped(), 0u);
  EXPECT_EQ(slurp(path), expected);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1u);  // the temporary file was renamed, not copied
  w.stop();              // idempotent
  fs::remove_all(dir);
}

TEST(CanLogWriter, FullRingDropsAndCountsWhatItCouldNotHold) {
  const fs::path dir = scratch("drops");
  const fs::path path = dir / "bus.log";
  auto ring = std::make_unique<FrameLog>();
  // The writer is not started yet: nothing drains, so the ring fills.
  const std::size_t extra = 37;
  for (std::size_t i = 0; i < FrameLog::capacity() + extra; ++i) {
    const bool pushed = ring->push(rec(1700000000000000ull + i, 0x181, {1}));
    EXPECT_EQ(pushed, i < FrameLog::capacity()) << i;
  }
  CanLogWriter w(*ring, "vcan0", path.string());
  EXPECT_EQ(w.dropped(), extra);
  w.start();
  w.stop();
  EXPECT_EQ(w.written(), FrameLog::capacity());
  EXPECT_EQ(w.dropped(), extra);
  // The first 8192 frames are in the file; the last one written is number 8191.
  const std::string s = slurp(path);
  EXPECT_EQ(static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')), FrameLog::capacity());
  EXPECT_NE(s.find("(1700000000.008191) vcan0 181#01\n"), std::string::npos);
  EXPECT_EQ(s.find("(1700000000.008192)"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CanLogWriter, WithoutStopNoFileIsLeftThatLooksComplete) {
  const fs::path dir = scratch("nostop");
  const fs::path path = dir / "bus.log";
  auto ring = std::make_unique<FrameLog>();
  {
    CanLogWriter w(*ring, "vcan0", path.string());
    w.start();
    ring->push(rec(1, 0x181, {1}));
  }  // destroyed without stop(): an abandoned run
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir));  // nor its temporary file
  fs::remove_all(dir);
}

TEST(CanLogWriter, UnwritableFolderIsOneClearError) {
  auto ring = std::make_unique<FrameLog>();
  CanLogWriter w(*ring, "vcan0", "/nonexistent-dir-tissueq/bus.log");
  try {
    w.start();
    FAIL() << "start() did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-tissueq/bus.log"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(w.stop(), std::runtime_error);  // never started
}
