// libFuzzer: the SDO request/response decoders. A decoded message must survive
// encode -> decode unchanged (the encoder always sets the size bit, so bytes
// may differ for "size not indicated" frames, the meaning may not).
#include <cstdlib>

#include "fuzz_frame.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace fi = tissueq::firmware_if;
using fi::Result;

namespace {
bool same(const fi::Sdo& a, const fi::Sdo& b) {
  return a.command == b.command && a.index == b.index && a.sub == b.sub && a.size == b.size &&
         a.value == b.value;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < tissueq::fuzz::kFrameBytes) return 0;
  const fi::CanFrame f = tissueq::fuzz::frame_from(data);
  std::uint8_t node = 0, node2 = 0;
  fi::Sdo m, back;
  fi::CanFrame re;
  if (fi::decode_sdo_request(f, node, m) == Result::kOk) {
    if (fi::encode_sdo_request(node, m, re) != Result::kOk) std::abort();
    if (fi::decode_sdo_request(re, node2, back) != Result::kOk || node2 != node || !same(m, back)) {
      std::abort();
    }
  }
  if (fi::decode_sdo_response(f, node, m) == Result::kOk) {
    if (fi::encode_sdo_response(node, m, re) != Result::kOk) std::abort();
    if (fi::decode_sdo_response(re, node2, back) != Result::kOk || node2 != node ||
        !same(m, back)) {
      std::abort();
    }
  }
  return 0;
}
