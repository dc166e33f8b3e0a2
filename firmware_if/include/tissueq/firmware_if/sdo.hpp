#pragma once
// CiA 301 SDO, expedited transfers only (objects of 1..4 bytes), plus abort.
//
// Request  = client -> server on 0x600 + node; response = server -> client on
// 0x580 + node; always 8 bytes: command byte, index (LE), sub-index, 4 data bytes.
// Segmented and block transfers are outside the subset: their initiate frames
// decode to Result::kUnsupported (a server answers them with abort 0x05040001).
// Pure, noexcept, allocation-free, real-time safe.
#include <cstdint>

#include "tissueq/firmware_if/frame.hpp"

namespace tissueq::firmware_if {

// Standard abort codes (CiA 301 table 22) that this subset produces or reads.
namespace abort_code {
inline constexpr std::uint32_t kToggleBit = 0x05030000;
inline constexpr std::uint32_t kTimeout = 0x05040000;
inline constexpr std::uint32_t kCommandSpecifier = 0x05040001;
inline constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kWriteOnly = 0x06010001;       // read of a write-only object
inline constexpr std::uint32_t kReadOnly = 0x06010002;        // write of a read-only object
inline constexpr std::uint32_t kNoObject = 0x06020000;        // object does not exist
inline constexpr std::uint32_t kNotMappable = 0x06040041;     // object cannot be mapped
inline constexpr std::uint32_t kPdoTooLong = 0x06040042;      // mapping exceeds PDO length
inline constexpr std::uint32_t kIncompatible = 0x06040043;    // general parameter incompat.
inline constexpr std::uint32_t kLengthMismatch = 0x06070010;  // data type length mismatch
inline constexpr std::uint32_t kNoSubIndex = 0x06090011;      // sub-index does not exist
inline constexpr std::uint32_t kValueRange = 0x06090030;      // value range exceeded
inline constexpr std::uint32_t kValueTooHigh = 0x06090031;
inline constexpr std::uint32_t kValueTooLow = 0x06090032;
inline constexpr std::uint32_t kGeneral = 0x08000000;
inline constexpr std::uint32_t kDeviceState = 0x08000022;  // not in the present state
}  // namespace abort_code

// The CiA 301 (table 22) meaning of an SDO abort code, e.g. 0x06090011 ->
// "sub-index does not exist"; "unknown abort code" for codes outside the table
// (vendor codes). A static string; real-time safe.
const char* abort_text(std::uint32_t code) noexcept;
// True for the codes that say the object or sub-index is not there
// (0x06020000, 0x06090011): what an optional object's absence looks like.
constexpr bool is_absent(std::uint32_t code) noexcept {
  return code == abort_code::kNoObject || code == abort_code::kNoSubIndex;
}

enum class SdoCommand : std::uint8_t {
  kDownloadRequest,   // client writes `size` bytes of `value`  (ccs 1, e=1, s=1)
  kDownloadResponse,  // server confirms a write                (scs 3)
  kUploadRequest,     // client reads                           (ccs 2)
  kUploadResponse,    // server returns `size` bytes of `value` (scs 2, e=1, s=1)
  kAbort,             // either side; `value` = abort code      (cs 4)
};

struct Sdo {
  SdoCommand command = SdoCommand::kUploadRequest;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;    // 1..4 for download request / upload response, else 0
  std::uint32_t value = 0;  // data (zero-extended) or abort code
};

// Encoders: kOk, or kBadValue (node out of 1..127, a size outside 1..4 where one
// is needed, a response command in a request or the reverse).
Result encode_sdo_request(std::uint8_t node, const Sdo& m, CanFrame& out) noexcept;
Result encode_sdo_response(std::uint8_t node, const Sdo& m, CanFrame& out) noexcept;
// Decoders: fill `node` and `m` on kOk. kWrongId (not 0x600+n / 0x580+n),
// kBadLength (not 8 bytes), kReservedBits (unused command bits or data bytes not
// zero), kUnsupported (segmented/block), kBadValue (unknown command specifier).
Result decode_sdo_request(const CanFrame& f, std::uint8_t& node, Sdo& m) noexcept;
Result decode_sdo_response(const CanFrame& f, std::uint8_t& node, Sdo& m) noexcept;

}  // namespace tissueq::firmware_if
