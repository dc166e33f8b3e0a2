// libFuzzer: every CiA 301 frame decoder on arbitrary frames. A frame that
// decodes must re-encode to the same bytes (the codec is a bijection on valid
// frames); anything else must be an error value, never UB (ASan/UBSan watch).
#include <cstdlib>

#include "fuzz_frame.hpp"
#include "tissueq/firmware_if/codec.hpp"

namespace fi = tissueq::firmware_if;
using fi::Result;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < tissueq::fuzz::kFrameBytes) return 0;
  const fi::CanFrame f = tissueq::fuzz::frame_from(data);
  (void)fi::classify(f);
  fi::CanFrame re;
  fi::Nmt nmt;
  if (fi::decode_nmt(f, nmt) == Result::kOk &&
      (fi::encode_nmt(nmt, re) != Result::kOk || !tissueq::fuzz::same_payload(f, re))) {
    std::abort();
  }
  fi::Sync sync;
  if (fi::decode_sync(f, sync) == Result::kOk &&
      (fi::encode_sync(sync, re) != Result::kOk || !tissueq::fuzz::same_payload(f, re))) {
    std::abort();
  }
  fi::Emcy emcy;
  if (fi::decode_emcy(f, emcy) == Result::kOk &&
      (fi::encode_emcy(emcy, re) != Result::kOk || !tissueq::fuzz::same_payload(f, re))) {
    std::abort();
  }
  fi::Heartbeat hb;
  if (fi::decode_heartbeat(f, hb) == Result::kOk &&
      (fi::encode_heartbeat(hb, re) != Result::kOk || !tissueq::fuzz::same_payload(f, re))) {
    std::abort();
  }
  fi::Pdo pdo;
  if (fi::decode_pdo(f, pdo) == Result::kOk &&
      (fi::encode_pdo(pdo, re) != Result::kOk || !tissueq::fuzz::same_payload(f, re))) {
    std::abort();
  }
  fi::CspCommand cmd;
  if (fi::decode_rpdo1(f, cmd) == Result::kOk &&
      (fi::encode_rpdo1(cmd, re) != Result::kOk || !tissueq::fuzz::same_payload(f, re))) {
    std::abort();
  }
  fi::CspFeedback fb;
  if (fi::decode_tpdo1(f, fb) == Result::kOk &&
      (fi::encode_tpdo1(fb, re) != Result::kOk || !tissueq::fuzz::same_payload(f, re))) {
    std::abort();
  }
  return 0;
}
