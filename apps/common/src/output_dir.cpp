#include "tissueq/apps/output_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

#include "tissueq/apps/atomic_file.hpp"

namespace tissueq::apps {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kStagingPrefix = ".tissueq-staging.";

// Staging folders whose process is gone (a SIGKILL, a power cut).
void remove_dead_staging(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + kStagingPrefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove_all(e.path(), rm);
    }
  }
}

void sync_dir(const fs::path& dir) noexcept {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

void remove_entry(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) throw std::runtime_error(p.string() + ": cannot remove the old output: " + ec.message());
}

}  // namespace

OutputDir::OutputDir(fs::path dir, std::vector<std::string> owned, std::string summary)
    : dir_(std::move(dir)), owned_(std::move(owned)), summary_(std::move(summary)) {
  ensure_dir(dir_);
  remove_dead_staging(dir_);
  staging_ = dir_ / (std::string(kStagingPrefix) + std::to_string(::getpid()));
  remove_entry(staging_);
  ensure_dir(staging_);
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputDir::invalidate() {
  if (invalidated_) return;
  remove_entry(dir_ / summary_);
  sync_dir(dir_);
  invalidated_ = true;
}

bool OutputDir::attempt(const std::string& name,
                        const std::function<void(const fs::path&)>& write) {
  try {
    write(staged(name));
    return true;
  } catch (const std::exception& e) {
    // The writers name the staged path; say the folder's name instead.
    std::string what = outside(e.what());
    if (what.find((dir_ / name).string()) == std::string::npos)
      what = (dir_ / name).string() + ": " + what;
    failures_.push_back(what);
    std::error_code ec;
    fs::remove_all(staged(name), ec);
    return false;
  }
}

std::string OutputDir::outside(std::string message) const {
  const std::string from = staging_.string(), to = dir_.string();
  for (std::size_t at = message.find(from); at != std::string::npos;
       at = message.find(from, at + to.size()))
    message.replace(at, from.size(), to);
  return message;
}

bool OutputDir::attempt_text(const std::string& name, std::string_view content) {
  return attempt(name, [content](const fs::path& p) { write_file_atomic(p, content); });
}

void OutputDir::commit(Without without_summary) {
  if (without_summary == Without::kAllOrNothing && !fs::exists(staged(summary_))) return;
  invalidated_ = false;  // the summary may have been written since: remove it again
  invalidate();
  for (const std::string& name : owned_) {
    if (name == summary_) continue;
    const fs::path from = staged(name), to = dir_ / name;
    if (fs::exists(from)) {
      if (fs::is_directory(from)) remove_entry(to);  // rename cannot replace a full folder
      commit_atomic(from, to);
    } else {
      remove_entry(to);  // the old run's, not this one's
    }
  }
  sync_dir(dir_);
  if (fs::exists(staged(summary_))) {
    commit_atomic(staged(summary_), dir_ / summary_);
    sync_dir(dir_);
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

}  // namespace tissueq::apps
