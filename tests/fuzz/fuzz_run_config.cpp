// libFuzzer: the run-configuration loader (system::parse_run_config) on
// arbitrary text: never a crash, hang, leak or an exception other than its
// one-line RunConfigError naming the file. The source names a folder that
// does not exist, so relative paths (EDS files) resolve to nothing; inputs
// naming /dev, /proc or /sys are skipped (an unbounded read of a device is
// item 4's file-size cap, not this harness's to hang on).
#include <cstdlib>
#include <string>

#include "tissueq/system/run_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const char* dev : {"/dev", "/proc", "/sys"})
    if (text.find(dev) != std::string::npos) return 0;
  const std::string source = "/nonexistent-tissueq-fuzz/fuzz.yaml";
  try {
    (void)tissueq::system::parse_run_config(text, source);
  } catch (const tissueq::system::RunConfigError& e) {
    const std::string m = e.what();
    if (m.rfind(source, 0) != 0 || m.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
