#pragma once
// `tissueq sweep` as a library: plan every (scene, method, seed) run, run the
// runs as child processes, keep one record per run, tabulate the records.
// Honest about what happened (issue 15, item 3; docs/reproduction.md "Sweep
// files"):
//  - a run is `measured` (its test ran and wrote a whole summary), `failed`
//    (a child exited non-zero, died of a signal, or left no whole summary:
//    a failure to run, never a measured failure) or `missing` (not run to the
//    end because the sweep was stopped); only measured runs enter the rates
//    and the medians;
//  - every finished run leaves DIR/<scene>/<method>/s<seed>/run.json with the
//    scene file's hash and the binary's git revision; a re-run into the same
//    DIR reuses a run only when its record says measured with the same hash
//    and revision, and redoes (after deleting its folder) every other;
//  - children run in their own process group, with PR_SET_PDEATHSIG (SIGKILL)
//    so that they die with the sweep; a stop is forwarded to every group.
// Not real-time: everything here allocates, forks and does file I/O. Errors
// are values (`SweepError`: one line naming the option, file or run).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace tissueq::system {

struct SweepError {
  std::string message;  // one line, e.g. "--seeds: '2-3-9': one '-' per range"
};

template <class T>
using SweepResult = std::variant<T, SweepError>;

// "1-20", "1,4,7-9": decimal seeds and inclusive ranges a-b (a <= b), each
// seed 0 .. 2^63-1, at most 100000 seeds, none twice. Anything else (signs,
// spaces, "1-2x", "2-3-9", empty parts) is refused naming the part.
SweepResult<std::vector<std::uint64_t>> parse_seeds(std::string_view spec);

// A file's content hash, "fnv1a64:" + 16 hex digits (learning::fnv1a64_hex,
// as policy.json keeps its scene's): detects a changed scene, not an
// adversary. Error when the file cannot be read.
SweepResult<std::string> file_hash(const std::filesystem::path& file);

enum class RunMethod { qlearning, random, broyden };
const char* method_name(RunMethod m) noexcept;

// One planned run: its child commands (arguments after the program) in order.
struct SweepRun {
  std::string scene_file;  // as given
  std::string scene;       // the file's stem: the runs' folder and table key
  std::string scene_hash;
  RunMethod method = RunMethod::qlearning;
  std::uint64_t seed = 0;
  std::filesystem::path dir;  // out / scene / method / s<seed>
  std::vector<std::vector<std::string>> steps;
  std::string label() const;  // "c1 qlearning s3"
};

struct SweepSpec {
  std::vector<std::string> scenes;
  std::vector<std::uint64_t> seeds;
  bool baselines = true;
  std::filesystem::path out;
};

// Every run of the spec, scene by scene and seed by seed. Refuses (error)
// scenes that cannot be read and two scenes with one stem (their runs would
// share a folder), naming both files.
SweepResult<std::vector<SweepRun>> plan_sweep(const SweepSpec& spec);

enum class RunOutcome { measured, failed, missing };
const char* outcome_name(RunOutcome o) noexcept;

// What one run left: written as run.json when it finished (measured or
// failed), over the "started" run.json written when it began (RunStart); a
// missing run has no run.json or a "started" one.
struct RunRecord {
  RunOutcome outcome = RunOutcome::missing;
  bool resumed = false;  // reused from a previous sweep's record
  std::string scene_hash, git_revision;
  std::string failure;   // failed: "train: exit 1: <last log line>"
  bool success = false;  // measured only, from test/summary.json
  double final_error_px = 0.0;
  int actions = 0;
  std::optional<int> actions_to_success;
  int occluded = 0;
  std::optional<double> train_wall_s;  // qlearning: train/summary.json wall_s
};

// run.json of a run (format "tissueq-sweep-run/1") and its reading back:
// nullopt when absent, unreadable or of another format.
std::string record_json(const SweepRun& run, const RunRecord& rec);
std::optional<RunRecord> read_record(const std::filesystem::path& file);
// Whether a previous record may stand for this run under this revision.
bool record_matches(const SweepRun& run, const RunRecord& rec, const std::string& revision);

// While a run is under way its run.json says "started" (where and when):
// read_record() does not take it (the run is redone), and `sweep collect`
// reports a started run whose Slurm job has ended as failed (killed by the
// time limit, a cancel or the node), never as lost.
struct RunStart {
  std::string started_by;  // "slurm job 12_3 on node1 pid 4242" / "local pid 4242 on host"
  std::string slurm_job;   // "<array job>_<task>" or "<job>" under Slurm, else ""
  std::int64_t started_at_unix = 0;
};
std::string started_json(const SweepRun& run, const RunStart& start);
std::optional<RunStart> read_started(const std::filesystem::path& file);
// Writes `text` into `file` atomically (<file>.tmp, then rename); as
// run.json of `run`.
std::optional<SweepError> write_text_atomic(const std::filesystem::path& file,
                                            const std::string& text);
std::optional<SweepError> write_run_json(const SweepRun& run, const std::string& text);

// The record of a run whose children all exited 0: measured from its
// summaries, or failed when a summary is missing, partial or malformed.
RunRecord measure_run(const SweepRun& run);

struct SweepRunOptions {
  std::string program = "/proc/self/exe";  // the children's binary
  std::string argv0 = "tissueq";
  int jobs = 2;
  std::string revision;  // the binary's git revision, into every record
  RunStart start;        // where the runs run (started_at set per run)
  // Polled: 0 to go on, else the signal to forward to every child's group.
  std::function<int()> stop_requested = [] { return 0; };
  double stop_grace_s = 10.0;  // then SIGKILL to the groups still running
  std::function<void(std::size_t done, std::size_t total, const SweepRun&)> on_done;
};

// Runs every run not resumed from a matching record (at most `jobs` children
// at once) and writes each finished run's record. Returns one record per run,
// in the runs' order; runs stopped or never started are missing. Error only
// when the sweep itself cannot go on (fork, waitpid, a folder or record).
SweepResult<std::vector<RunRecord>> run_sweep(const std::vector<SweepRun>& runs,
                                              const SweepRunOptions& o);

struct SweepCounts {
  std::size_t runs = 0, measured = 0, failed = 0, missing = 0, resumed = 0;
};

struct SweepTables {
  std::string runs_csv;  // one row per run
  std::string csv;       // one row per (scene, method)
  std::string md;        // the (scene, method) table, then failed and missing runs named
  SweepCounts counts;
};

SweepTables tabulate_sweep(const std::vector<SweepRun>& runs,
                           const std::vector<RunRecord>& records);

}  // namespace tissueq::system
