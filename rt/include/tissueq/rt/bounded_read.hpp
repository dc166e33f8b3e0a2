#pragma once
// Reading a small input file whole, never more than a cap: scene files, run
// configurations and policies are a few kilobytes, so anything past
// kMaxInputFileBytes (or a device that never ends, /dev/zero) is refused after
// reading at most cap + 1 bytes, instead of growing memory until killed
// (docs/run.md "Size caps and strictness"). Not real-time: allocates the
// string and blocks on the file; configure time only. Never throws (an
// allocation failure aborts, as everywhere in core code).
#include <cstddef>
#include <string>

namespace tissueq::rt {

// The cap of scene files, run configurations and policy files: 4 MiB.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{4} << 20;

// Reads `path` into `out` (cleared first). Returns "" on success, else what
// went wrong as a phrase for "<path>: <phrase>": "cannot be read: <strerror>"
// or "larger than the 4 MiB cap (N bytes)" / "larger than the 4 MiB cap" when
// the file's size is unknown (a device or pipe).
std::string read_file_bounded(const std::string& path, std::string& out,
                              std::size_t cap = kMaxInputFileBytes);

}  // namespace tissueq::rt
