#pragma once
// Files that are either whole or absent: written to "<path>.tmp.<pid>" in the
// same folder, flushed, then renamed over <path>. A crash leaves the old file
// (or none), never a partial one.
#include <filesystem>
#include <string>
#include <string_view>

namespace tissueq::apps {

// Writes `content` to `path` atomically. Throws std::runtime_error naming the
// path and the OS error on failure (tools only; not for cycle code).
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// A fresh temporary path next to `path` for writers that need a file name
// (OpenCV's imwrite, VideoWriter); commit it with commit_atomic().
std::filesystem::path temp_path_for(const std::filesystem::path& path);
void commit_atomic(const std::filesystem::path& tmp, const std::filesystem::path& path);

// Creates `dir` (and parents); throws with a clear message when it cannot.
void ensure_dir(const std::filesystem::path& dir);

}  // namespace tissueq::apps
