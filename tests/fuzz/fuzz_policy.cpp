// libFuzzer: the policy reader (learning::policy_from_json) on arbitrary
// text: never a crash, hang, leak or an exception other than its one-line
// PolicyError naming the file; a policy it accepts writes back to text that
// reads back to the same weights.
#include <cstdlib>
#include <string>
#include <string_view>

#include "tissueq/learning/policy_file.hpp"

namespace learning = tissueq::learning;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  learning::Policy p;
  try {
    p = learning::policy_from_json(text, "fuzz.json");
  } catch (const learning::PolicyError& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz.json: ", 0) != 0 || m.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  const learning::Policy back = learning::policy_from_json(learning::policy_to_json(p), "again");
  if (back.weights != p.weights || back.gamma != p.gamma) std::abort();
  return 0;
}
