#pragma once
// A command's output folder as one transaction (issue 15, item 1;
// docs/robustness.md, "Transactional outputs and resume"). Every output is
// first written (atomically) into a staging folder inside the output folder,
// `.tissueq-staging.<pid>`; commit() then removes the old summary first,
// renames each staged output over the old one (and removes the old outputs
// this run did not make), and renames the summary in last. So the folder
// holds either one whole run (its summary.json describes every owned file
// beside it) or no summary.json at all (a run is under way, failed or was
// killed while committing). A failed run before commit leaves the folder as
// it was. Tools only (throws std::runtime_error naming the path).
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace tissueq::apps {

class OutputDir {
 public:
  // Creates `dir` and the staging folder (removing staging folders of dead
  // processes). `owned`: every name (file or folder) the command may leave in
  // dir; `summary` is one of them and goes in last.
  OutputDir(std::filesystem::path dir, std::vector<std::string> owned,
            std::string summary = "summary.json");
  ~OutputDir();  // not committed: removes the staging folder
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::filesystem::path& dir() const noexcept { return dir_; }
  // Where output `name` is written before commit().
  std::filesystem::path staged(std::string_view name) const { return staging_ / name; }
  const std::filesystem::path& staging_dir() const noexcept { return staging_; }
  // `message` with the staging folder's path replaced by the output folder's
  // (errors name the file as the user knows it).
  std::string outside(std::string message) const;

  // Removes dir/summary now (once): before this run writes anything into dir
  // itself (a checkpoint), the old run's summary must not vouch for the folder.
  void invalidate();

  // Runs `write(staged(name))`; a failure is kept as one line ("<dir>/<name>:
  // <what>") in failures() instead of thrown. Returns whether it succeeded.
  bool attempt(const std::string& name,
               const std::function<void(const std::filesystem::path&)>& write);
  // attempt() with apps::write_file_atomic of `content`.
  bool attempt_text(const std::string& name, std::string_view content);
  const std::vector<std::string>& failures() const noexcept { return failures_; }

  // Moves the staged outputs into dir, the summary last, and removes the
  // staging folder. When the summary was not staged (its write failed):
  // kKeepOutputs still moves the rest in (a trained policy is worth more than
  // the rule; the folder then has no summary.json, i.e. is not a whole run),
  // kAllOrNothing moves nothing (the folder keeps the old run). Throws when a
  // rename fails (the folder then has no summary).
  enum class Without { kKeepOutputs, kAllOrNothing };
  void commit(Without without_summary = Without::kKeepOutputs);

 private:
  std::filesystem::path dir_;
  std::filesystem::path staging_;
  std::vector<std::string> owned_;
  std::string summary_;
  std::vector<std::string> failures_;
  bool invalidated_ = false;
  bool committed_ = false;
};

}  // namespace tissueq::apps
