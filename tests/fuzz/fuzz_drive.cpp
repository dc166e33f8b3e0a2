// libFuzzer: the drive side (NMT slave, SDO server, PDO re-mapping, CiA 402,
// CSP model) fed a stream of arbitrary frames. Invariants: the statusword always
// decodes to one of the eight states and the mapping never exceeds 64 bits.
#include <cstdlib>

#include "fuzz_frame.hpp"
#include "tissueq/firmware_if/drive.hpp"

namespace fi = tissueq::firmware_if;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fi::Drive d{fi::DriveConfig{}};
  fi::Outbox out;
  std::uint64_t now = 0;
  d.power_on(now, out);
  for (std::size_t off = 0; off + tissueq::fuzz::kFrameBytes <= size && off < 12 * 256;
       off += tissueq::fuzz::kFrameBytes) {
    fi::CanFrame f = tissueq::fuzz::frame_from(data + off);
    // Steer a quarter of the frames to node 1 so the server is exercised.
    if ((data[off] & 0x03) == 0) f.id = (f.id & 0x780) | 0x01;
    out.clear();
    now += 1 + data[off + 1] * 100u;
    d.on_frame(f, now, out);
    d.on_tick(now, out);
    if (fi::decode_state(d.statusword()) == fi::DriveState::kUnknown) std::abort();
    for (std::uint16_t p = 0; p < 4; ++p) {
      for (const std::uint16_t base : {fi::od::kRpdoMapping, fi::od::kTpdoMapping}) {
        const auto map = static_cast<std::uint16_t>(base + p);
        const std::uint32_t n = d.od().get(map, 0);
        std::uint32_t bits = 0;
        for (std::uint8_t s = 1; s <= n && s <= 8; ++s) bits += d.od().get(map, s) & 0xFF;
        if (n > 8 || bits > 64) std::abort();
      }
    }
  }
  return 0;
}
