// libFuzzer: the scene loader (system::parse_scene: yaml-cpp + the field
// reader + validate_scene) on arbitrary text. It must never crash, hang, leak
// or let an exception other than its one-line SceneError out; every error is
// one line naming the file.
#include <cstdlib>
#include <string>

#include "tissueq/system/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)tissueq::system::parse_scene(text, "fuzz.yaml");
  } catch (const tissueq::system::SceneError& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz.yaml", 0) != 0 || m.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
