#pragma once
// EDS / DCF reader (CiA 306 electronic data sheets: INI text) for
// tissueq::firmware_if_eds. Not real-time and not core: it reads a file,
// allocates and uses Debian's inih (libinih) for the INI syntax. The master
// never calls it in the cycle: make_drive_facts() turns the model into the
// fixed-size DriveFacts (drive_facts.hpp) once, at configuration.
//
// Errors are values (no exceptions): load_eds() returns an EdsLoad whose
// `error` is one line naming the file ("configs/eds/x.eds: cannot open: No
// such file or directory", "...: 5242880 bytes, over the 4194304-byte cap",
// "...: not an EDS/DCF: no [DeviceInfo] section and no object sections").
// Anything odd inside an otherwise readable file (an unknown key, a value
// that is not a number, a sub-index section without its object, a list entry
// that names no section, a line inih cannot read) is a warning with
// file:line, section and key, and parsing goes on.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tissueq/firmware_if/drive_facts.hpp"

namespace tissueq::firmware_if::eds {

inline constexpr std::size_t kMaxFileBytes = 4u << 20;  // 4 MiB

struct Warning {
  int line = 0;  // 1-based; 0: not tied to a line (a cross-section check)
  std::string section;
  std::string key;
  std::string text;
};

// One entry [IIII] (a VAR, sub 0) or [IIIIsubS] of the object dictionary.
struct Entry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  int line = 0;  // where its section starts
  std::string parameter_name;
  std::uint8_t object_type = 7;  // 7 VAR, 8 ARRAY, 9 RECORD (sub entries: 7)
  std::uint16_t data_type = 0;
  EdsAccess access = EdsAccess::kAbsent;  // kAbsent: AccessType missing or unknown
  bool pdo_mapping = false;
  std::string default_text;                     // DefaultValue as written (strings keep their text)
  std::optional<std::int64_t> default_value;    // numeric DefaultValue, $NODEID resolved
  std::optional<std::int64_t> parameter_value;  // DCF ParameterValue, $NODEID resolved
  std::optional<std::int64_t> low_limit, high_limit;
  bool node_relative = false;  // a value used $NODEID and no node id was known
};

// An object header [IIII] of an ARRAY or RECORD (SubNumber sub-entries).
struct Object {
  std::uint16_t index = 0;
  int line = 0;
  std::string parameter_name;
  std::uint8_t object_type = 7;
  std::uint8_t sub_number = 0;
  bool compact = false;  // CompactSubObj expanded its entries
};

struct DeviceInfo {
  std::string vendor_name, product_name, order_code;
  std::optional<std::uint32_t> vendor_number, product_number, revision_number;
  std::uint8_t granularity = 8;                    // CiA 306 default when absent: 8
  std::uint16_t nr_of_rxpdo = 0, nr_of_txpdo = 0;  // CiA 306 allows up to 512
  bool simple_boot_up_master = false, simple_boot_up_slave = false;
  bool dynamic_channels_supported = false, group_messaging = false, lss_supported = false;
};

struct FileInfo {
  std::string file_name, file_version, file_revision, eds_version, description, created_by;
};

struct Eds {
  std::string source;        // the file name (or the label given to parse_eds)
  bool dcf = false;          // a [DeviceComissioning] section was present
  std::uint8_t node_id = 0;  // DCF NodeID, else the node id given to the reader (0: none)
  FileInfo file_info;
  DeviceInfo device_info;
  std::vector<std::uint16_t> mandatory, optional, manufacturer;  // the object lists
  std::map<std::uint16_t, Object> objects;  // headers of ARRAY / RECORD objects
  std::map<std::uint32_t, Entry> entries;   // key (index << 8) | sub
  std::vector<Warning> warnings;

  const Entry* find(std::uint16_t index, std::uint8_t sub) const;
  bool has_index(std::uint16_t index) const;
  // The declared value of (index, sub): DCF ParameterValue if given, else DefaultValue.
  std::optional<std::int64_t> value(std::uint16_t index, std::uint8_t sub) const;
  // As firmware_if::check_write, for any object of the file.
  WriteCheck check_write(std::uint16_t index, std::uint8_t sub, std::uint8_t size_bytes = 0) const;
};

struct EdsLoad {
  bool ok = false;
  Eds eds;            // valid when ok
  std::string error;  // one line naming the file, when !ok
};

// Reads `path` (at most kMaxFileBytes). `node_id` (1..127, 0: unknown)
// resolves $NODEID in values unless the file is a DCF with its own NodeID.
EdsLoad load_eds(const std::string& path, std::uint8_t node_id = 0);
// Parses EDS text; `source` names it in warnings and errors.
EdsLoad parse_eds(std::string_view text, const std::string& source, std::uint8_t node_id = 0);

// A CiA 306 number: decimal ("-3", "1000"), hexadecimal ("0x1A00"), octal
// (leading 0: "017"); optional "$NODEID+" / "+$NODEID" term (node_id added,
// `uses_node` set). false (out untouched) when it is none of these.
bool parse_number(std::string_view text, std::uint8_t node_id, std::int64_t& out, bool& uses_node);

// The fixed-size digest the master uses (see drive_facts.hpp). Not real-time.
DriveFacts make_drive_facts(const Eds& e);

// "file:line: [section] key: text" for one warning.
std::string format_warning(const Eds& e, const Warning& w);

}  // namespace tissueq::firmware_if::eds
