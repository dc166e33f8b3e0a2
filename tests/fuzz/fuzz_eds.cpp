// libFuzzer: the EDS/DCF reader (firmware_if_eds) on arbitrary text. It must
// never crash, hang or leak; a parse that succeeds must give a digest whose
// facts agree with the model, and every warning must format.
#include <cstdlib>
#include <string>
#include <string_view>

#include "tissueq/firmware_if/eds.hpp"

namespace fi = tissueq::firmware_if;
namespace eds = fi::eds;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::uint8_t node = size > 0 ? static_cast<std::uint8_t>(data[0] & 0x7F) : 0;
  const eds::EdsLoad r = eds::parse_eds(text, "fuzz.eds", node);
  for (const eds::Warning& w : r.eds.warnings)
    if (eds::format_warning(r.eds, w).rfind("fuzz.eds:", 0) != 0) std::abort();
  if (!r.ok) {
    if (r.error.rfind("fuzz.eds: ", 0) != 0) std::abort();
    return 0;
  }
  const fi::DriveFacts f = eds::make_drive_facts(r.eds);
  for (const fi::ObjectFact& o : f.objects) {
    const eds::Entry* en = r.eds.find(o.index, o.sub);
    if ((en != nullptr) != o.exists()) std::abort();
    const fi::WriteCheck a = fi::check_write(f, o.index, o.sub, 4);
    const fi::WriteCheck b = r.eds.check_write(o.index, o.sub, 4);
    if (a.allowed != b.allowed || a.reason[0] == '\0') std::abort();
    if (a.allowed && !o.writable()) std::abort();
  }
  std::uint32_t m[8];
  for (int n = 1; n <= 4; ++n)
    if (f.declared_mapping(true, n, m) > 8 || f.declared_mapping(false, n, m) > 8) std::abort();
  (void)f.csp();
  return 0;
}
