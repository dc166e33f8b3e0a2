#pragma once
// The CAN frame the pure codec speaks, and the result every decoder returns.
//
// CanFrame has the byte layout of Linux `struct can_frame` (id at 0, length at 4,
// data at 8, 16 bytes in all) so a transport can copy it straight through, but it
// does not include any Linux header: the codec stays pure (no sockets, no clocks,
// no allocation). The id is the bare 11-bit identifier; remote/extended/error
// frames are flagged in `flags` instead of the id's top bits.
#include <cstddef>
#include <cstdint>

namespace tissueq::firmware_if {

struct CanFrame {
  std::uint32_t id = 0;    // 11-bit COB-ID (0..0x7FF); 29 bits if extended; error class if error
  std::uint8_t len = 0;    // data length 0..8
  std::uint8_t flags = 0;  // FrameFlag bits
  std::uint8_t reserved0 = 0;
  std::uint8_t reserved1 = 0;
  std::uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};
static_assert(sizeof(CanFrame) == 16);
static_assert(offsetof(CanFrame, len) == 4 && offsetof(CanFrame, data) == 8);

namespace frame_flag {
inline constexpr std::uint8_t kRemote = 0x01;    // RTR frame (CANopen here never uses them)
inline constexpr std::uint8_t kExtended = 0x02;  // 29-bit identifier
inline constexpr std::uint8_t kError = 0x04;     // controller error frame
}  // namespace frame_flag

// What a decoder (or a protocol step) says about a frame. kOk means the output
// was filled; every other value leaves the output unspecified but valid memory.
enum class Result : std::uint8_t {
  kOk = 0,
  kWrongId,       // the COB-ID is not the one this decoder reads
  kBadLength,     // the DLC does not fit the frame type
  kReservedBits,  // a reserved bit or byte is not zero
  kBadValue,      // a field holds a value the standard does not define
  kNotCanopen,    // remote, extended or error frame
  kUnsupported,   // valid CANopen, outside our subset (e.g. segmented SDO)
  kCount
};

const char* to_string(Result r) noexcept;

// Little-endian field access (CANopen is little-endian on the wire).
constexpr std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
constexpr std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
constexpr void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace tissueq::firmware_if
