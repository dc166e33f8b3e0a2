// The codec against independent tools on a real SocketCAN bus: frames written
// by can-utils' cansend decode as CiA 301 says, and frames our encoders put on
// vcan0 read back from candump byte for byte.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "hil_support.hpp"

namespace fi = tissueq::firmware_if;
using tissueq::hil::Master;
using tissueq::hil::Rx;

namespace {
// cansend one frame and wait for it on our socket.
fi::CanFrame via_cansend(Master& m, const std::string& text) {
  EXPECT_EQ(tissueq::hil::run({"cansend", tissueq::hil::kIface, text}), 0) << text;
  fi::CanFrame got{};
  EXPECT_TRUE(m.until(
      [&](const Rx& rx) {
        got = rx.frame;
        return true;
      },
      5000))
      << text;
  return got;
}
}  // namespace

TEST(HilCodec, CansendFramesDecode) {
  Master m;
  fi::Nmt nmt;
  ASSERT_EQ(fi::decode_nmt(via_cansend(m, "000#8203"), nmt), fi::Result::kOk);
  EXPECT_EQ(nmt.command, fi::NmtCommand::kResetCommunication);
  EXPECT_EQ(nmt.node, 3);
  fi::Sync sync;
  ASSERT_EQ(fi::decode_sync(via_cansend(m, "080#"), sync), fi::Result::kOk);
  EXPECT_EQ(sync.counter, 0);
  fi::Heartbeat hb;
  ASSERT_EQ(fi::decode_heartbeat(via_cansend(m, "702#05"), hb), fi::Result::kOk);
  EXPECT_EQ(hb.node, 2);
  EXPECT_EQ(hb.state, fi::NmtState::kOperational);
  fi::Emcy e;
  ASSERT_EQ(fi::decode_emcy(via_cansend(m, "084#1186210000000000"), e), fi::Result::kOk);
  EXPECT_EQ(e.node, 4);
  EXPECT_EQ(e.code, fi::emcy_code::kFollowingError);
  EXPECT_EQ(e.error_register, 0x21);
  fi::CspFeedback fb;
  ASSERT_EQ(fi::decode_tpdo1(via_cansend(m, "181#3712FEFFFFFF"), fb), fi::Result::kOk);
  EXPECT_EQ(fb.statusword, 0x1237);
  EXPECT_EQ(fb.position_actual, -2);
  EXPECT_EQ(fi::decode_state(fb.statusword), fi::DriveState::kOperationEnabled);
  std::uint8_t node = 0;
  fi::Sdo sdo;
  ASSERT_EQ(fi::decode_sdo_response(via_cansend(m, "583#4300100092010200"), node, sdo),
            fi::Result::kOk);
  EXPECT_EQ(node, 3);
  EXPECT_EQ(sdo.index, 0x1000);
  EXPECT_EQ(sdo.value, 0x00020192u);
  // Bad frames from the wire decode to errors.
  EXPECT_EQ(fi::decode_tpdo1(via_cansend(m, "181#3712FE"), fb), fi::Result::kBadLength);
  EXPECT_EQ(fi::decode_heartbeat(via_cansend(m, "702#85"), hb), fi::Result::kReservedBits);
  EXPECT_EQ(fi::decode_sdo_response(via_cansend(m, "583#21001000"), node, sdo),
            fi::Result::kBadLength);
  fi::Pdo pdo;
  EXPECT_EQ(fi::decode_pdo(via_cansend(m, "12345678#00"), pdo), fi::Result::kNotCanopen);
}

TEST(HilCodec, OurFramesReadBackFromCandump) {
  Master m;
  const std::string log = "/tmp/tissueq-hil-candump.log";
  tissueq::hil::Proc dump({"candump", "-L", tissueq::hil::kIface}, log);
  // candump needs a moment to bind: send a marker until it shows up in its log.
  auto logged = [&](const std::string& what) {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str().find(what) != std::string::npos;
  };
  fi::CanFrame marker;
  marker.id = 0x7FF;
  bool ready = false;
  for (int i = 0; i < 100 && !ready; ++i) {
    m.send(marker);
    m.drain(100);
    ready = logged(" 7FF#");
  }
  ASSERT_TRUE(ready) << "candump never logged the marker";
  struct Case {
    fi::CanFrame f;
    std::string text;
  };
  std::vector<Case> cases;
  fi::CanFrame f;
  ASSERT_EQ(fi::encode_nmt({fi::NmtCommand::kResetNode, 5}, f), fi::Result::kOk);
  cases.push_back({f, "000#8105"});
  ASSERT_EQ(fi::encode_sync({7}, f), fi::Result::kOk);
  cases.push_back({f, "080#07"});
  ASSERT_EQ(fi::encode_rpdo1({3, 0x000F, -2}, f), fi::Result::kOk);
  cases.push_back({f, "203#0F00FEFFFFFF"});
  ASSERT_EQ(fi::encode_sdo_request(1, {fi::SdoCommand::kDownloadRequest, 0x1017, 0, 2, 100}, f),
            fi::Result::kOk);
  cases.push_back({f, "601#2B17100064000000"});
  ASSERT_EQ(fi::encode_sdo_request(2, {fi::SdoCommand::kUploadRequest, 0x6041, 0, 0, 0}, f),
            fi::Result::kOk);
  cases.push_back({f, "602#4041600000000000"});
  ASSERT_EQ(fi::encode_heartbeat({4, fi::NmtState::kPreOperational}, f), fi::Result::kOk);
  cases.push_back({f, "704#7F"});
  fi::Emcy e;
  e.node = 1;
  e.code = fi::emcy_code::kHeartbeatError;
  e.error_register = 0x11;
  ASSERT_EQ(fi::encode_emcy(e, f), fi::Result::kOk);
  cases.push_back({f, "081#3081110000000000"});
  for (const Case& c : cases) m.send(c.f);
  marker.id = 0x7FE;
  bool done = false;
  for (int i = 0; i < 100 && !done; ++i) {
    if (i % 10 == 0) m.send(marker);
    m.drain(100);
    done = logged(" 7FE#");
  }
  dump.stop();
  ASSERT_TRUE(done);
  std::ifstream in(log);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    // "(1700000000.123456) vcan0 601#2B17100064000000"
    const auto sp = l.rfind(' ');
    if (sp != std::string::npos) lines.push_back(l.substr(sp + 1));
  }
  for (const Case& c : cases) {
    EXPECT_NE(std::find(lines.begin(), lines.end(), c.text), lines.end()) << c.text;
  }
}
