// Training checkpoints: the file format (docs/run.md, "Checkpoints and resume").
//   "TQCKPT\r\n"                       8 bytes, magic
//   u32 format, u32 sizeof EpisodeSnapshot, u32 sizeof DecisionRecord, u32 0
//   u64 fingerprint
//   EpisodeSnapshot                    raw bytes (this build's layout)
//   u64 n, n x DecisionRecord          raw bytes
//   u64 FNV-1a 64 of everything above
// Raw struct bytes are safe because the fingerprint and the sizes tie a file to
// the build that wrote it: another build's file is refused, never misread.
#include "tissueq/system/checkpoint.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "tissueq/system/sim_session.hpp"

namespace tissueq::system {

namespace {

constexpr char kMagic[8] = {'T', 'Q', 'C', 'K', 'P', 'T', '\r', '\n'};
constexpr std::uint32_t kFormat = 1;
static_assert(std::is_trivially_copyable_v<EpisodeSnapshot>);
static_assert(std::is_trivially_copyable_v<control::DecisionRecord>);

struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void add(const void* p, std::size_t n) noexcept {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
  }
  void add(std::string_view s) noexcept {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);  // length-prefixed: "ab"+"c" differs from "a"+"bc"
    add(s.data(), s.size());
  }
};

template <typename T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::string read_all(const std::filesystem::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(path.string() + ": cannot read " + what + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path.string() + ": cannot read " + what);
  return ss.str();
}

void write_atomic(const std::filesystem::path& path, const std::string& bytes) {
  const std::string tmp = path.string() + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr)
    throw std::runtime_error(path.string() + ": write failed: " + std::strerror(errno));
  bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0 &&
            ::fsync(::fileno(f)) == 0;
  int err = errno;
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    err = errno;
  }
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    err = errno;
  }
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path.string() + ": write failed: " + std::strerror(err));
  }
}

}  // namespace

void CheckpointTap::episode_ended(const control::ControllerProgress& progress) noexcept {
  EpisodeSnapshot s;
  s.progress = progress;
  s.learner = learner_.snapshot();
  if (session_ != nullptr) s.session = session_->counters();
  box_.publish(s);
}

std::uint64_t checkpoint_fingerprint(const std::vector<std::string>& files,
                                     std::string_view settings, std::string_view binary) {
  Fnv f;
  const std::uint32_t sizes[3] = {kFormat, sizeof(EpisodeSnapshot),
                                  sizeof(control::DecisionRecord)};
  f.add(sizes, sizeof sizes);
  for (const std::string& file : files) f.add(read_all(file, "for the checkpoint's fingerprint"));
  f.add(settings);
  f.add(binary);
  return f.h;
}

TrainingCheckpoint checkpoint_of(const EpisodeSnapshot& snap,
                                 const std::vector<control::DecisionRecord>& rows,
                                 std::uint64_t fingerprint) {
  TrainingCheckpoint cp;
  cp.fingerprint = fingerprint;
  cp.state = snap;
  std::size_t n = 0;
  while (n < rows.size() && rows[n].episode < snap.progress.episode) ++n;
  cp.rows.assign(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(n));
  return cp;
}

void save_checkpoint(const std::filesystem::path& path, const TrainingCheckpoint& cp) {
  std::string out;
  out.reserve(64 + sizeof(EpisodeSnapshot) + cp.rows.size() * sizeof(control::DecisionRecord));
  out.append(kMagic, sizeof kMagic);
  const std::uint32_t head[4] = {kFormat, sizeof(EpisodeSnapshot), sizeof(control::DecisionRecord),
                                 0};
  put(out, head);
  put(out, cp.fingerprint);
  put(out, cp.state);
  const std::uint64_t n = cp.rows.size();
  put(out, n);
  out.append(reinterpret_cast<const char*>(cp.rows.data()), n * sizeof(control::DecisionRecord));
  Fnv f;
  f.add(out.data(), out.size());
  put(out, f.h);
  write_atomic(path, out);
}

TrainingCheckpoint load_checkpoint(const std::filesystem::path& path,
                                   std::uint64_t expected_fingerprint) {
  const std::string in = read_all(path, "the checkpoint");
  const std::string where = path.string() + ": ";
  constexpr std::size_t kFixed = sizeof kMagic + 16 + 8 + sizeof(EpisodeSnapshot) + 8;
  if (in.size() < sizeof kMagic || std::memcmp(in.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(where + "not a tissueq checkpoint");
  std::uint32_t head[4];
  if (in.size() < sizeof kMagic + sizeof head)
    throw std::runtime_error(where + "truncated checkpoint");
  std::memcpy(head, in.data() + sizeof kMagic, sizeof head);
  if (head[0] != kFormat || head[1] != sizeof(EpisodeSnapshot) ||
      head[2] != sizeof(control::DecisionRecord))
    throw std::runtime_error(where + "written by another build of tissueq (format " +
                             std::to_string(head[0]) + "); start the training afresh");
  if (in.size() < kFixed + 8) throw std::runtime_error(where + "truncated checkpoint");
  Fnv f;
  f.add(in.data(), in.size() - 8);
  std::uint64_t sum = 0;
  std::memcpy(&sum, in.data() + in.size() - 8, 8);
  if (sum != f.h) throw std::runtime_error(where + "truncated or corrupt checkpoint (checksum)");
  TrainingCheckpoint cp;
  const char* p = in.data() + sizeof kMagic + sizeof head;
  std::memcpy(&cp.fingerprint, p, 8);
  std::memcpy(&cp.state, p + 8, sizeof(EpisodeSnapshot));
  std::uint64_t n = 0;
  std::memcpy(&n, p + 8 + sizeof(EpisodeSnapshot), 8);
  if (in.size() != kFixed + n * sizeof(control::DecisionRecord) + 8)
    throw std::runtime_error(where + "truncated or corrupt checkpoint (record count)");
  cp.rows.resize(n);
  std::memcpy(cp.rows.data(), p + 16 + sizeof(EpisodeSnapshot),
              n * sizeof(control::DecisionRecord));
  if (cp.fingerprint != expected_fingerprint)
    throw std::runtime_error(where +
                             "written for another scene, configuration or binary (its "
                             "fingerprint differs); resume with the same files and options, or "
                             "start afresh");
  return cp;
}

void resume_session(const TrainingCheckpoint& cp, SimSession& session,
                    control::Controller& controller, learning::QLearner& learner,
                    std::int64_t period_ns) {
  if (!controller.resume(cp.state.progress).is_ok())
    throw std::runtime_error("checkpoint: episode " + std::to_string(cp.episode()) +
                             " is not inside this training's budget");
  learner.restore(cp.state.learner);
  session.restore_counters(cp.state.session);
  // The uninterrupted run's next cycle (the episode's start) is one period
  // after the cycle that ended the episode.
  session.clock().set(cp.state.progress.t_ns + period_ns);
}

}  // namespace tissueq::system
