// libFuzzer: the mapping-driven PDO codec (pdo_layout.hpp) and the PDO set
// reader (pdo_reader.hpp). Input: 1 byte entry count, 8 x 4 bytes mapping
// entries, 2 bytes COB-ID, then 12-byte frames (fuzz_frame.hpp) that are both
// decoded as the layout's TPDO and fed to a PdoReader as SDO answers.
#include <cstdlib>
#include <cstring>

#include "fuzz_frame.hpp"
#include "tissueq/firmware_if/cia402.hpp"
#include "tissueq/firmware_if/pdo_layout.hpp"
#include "tissueq/firmware_if/pdo_reader.hpp"

namespace fi = tissueq::firmware_if;

namespace {
void check_layout(const fi::PdoLayout& l) {
  if (l.len > 8 || l.count > 8) std::abort();
  std::uint32_t end = 0;
  for (std::size_t i = 0; i < l.count; ++i) {
    const fi::PdoEntry& e = l.entries[i];
    if (e.size == 0 || e.offset != end || e.offset + e.size > l.len) std::abort();
    end += e.size;
  }
  if (end != l.len) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 35) return 0;
  std::uint32_t entries[8];
  for (int i = 0; i < 8; ++i) entries[i] = fi::get_u32(data + 1 + 4 * i);
  const std::size_t count = data[0] % 10;  // 8 and 9 exercise the refusal
  const std::uint32_t cob = fi::get_u16(data + 33);
  fi::PdoLayout l;
  const fi::Result r = fi::layout_from_mapping(cob, entries, count, l);
  if (r == fi::Result::kOk) check_layout(l);
  if (r != fi::Result::kOk && count <= 8 && r != fi::Result::kBadValue) std::abort();
  fi::PdoReader reader(1000);
  reader.start(1);
  std::uint64_t now = 0;
  fi::CanFrame tx;
  bool send = false;
  (void)reader.step(nullptr, now, tx, send);
  for (std::size_t off = 35; off + tissueq::fuzz::kFrameBytes <= size && off < 35 + 12 * 256;
       off += tissueq::fuzz::kFrameBytes) {
    fi::CanFrame f = tissueq::fuzz::frame_from(data + off);
    if (r == fi::Result::kOk) {
      fi::CspFeedback fb;
      if (fi::decode_csp_tpdo(l, f, fb) == fi::Result::kOk) {
        // Decoded values are the frame's bytes at the mapped offsets.
        const fi::PdoEntry* sw = fi::find_entry(l, fi::od::kStatusword, 0, 2);
        const fi::PdoEntry* pa = fi::find_entry(l, fi::od::kPositionActual, 0, 4);
        if (sw == nullptr || pa == nullptr || f.len != l.len) std::abort();
        if (fb.statusword != fi::get_u16(f.data + sw->offset)) std::abort();
        if (static_cast<std::uint32_t>(fb.position_actual) != fi::get_u32(f.data + pa->offset))
          std::abort();
      }
      fi::CanFrame out;
      const std::int32_t target = static_cast<std::int32_t>(fi::get_u32(f.data));
      if (fi::encode_csp_rpdo(l, fi::get_u16(f.data + 4), target, out) == fi::Result::kOk) {
        const fi::PdoEntry* tp = fi::find_entry(l, fi::od::kTargetPosition, 0, 4);
        if (out.len != l.len || out.len > 8 || tp == nullptr) std::abort();
        if (fi::get_u32(out.data + tp->offset) != static_cast<std::uint32_t>(target)) std::abort();
      }
    }
    if ((data[off] & 0x03) == 0) f.id = 0x581;  // mostly SDO answers from node 1
    now += data[off + 1] * 20u;
    const auto st = reader.step(&f, now, tx, send);
    if (send && tx.id != 0x601) std::abort();  // requests only ever go to node 1
    if (st == fi::PdoReader::State::kDone) {
      for (int n = 1; n <= 4; ++n)
        if (reader.rpdo(n).count > 8 || reader.tpdo(n).count > 8) std::abort();
    }
  }
  return 0;
}
