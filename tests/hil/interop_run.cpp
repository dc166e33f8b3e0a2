#include "interop_run.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "hil_support.hpp"

namespace fs = std::filesystem;

namespace tissueq::hil::interop {

double slack_ms() {
  return std::getenv("TISSUEQ_IN_VM") != nullptr ? 500.0 : 50.0;
}

std::string run_dir(const std::string& name) {
  return (fs::temp_directory_path() / ("tissueq-hil-interop-" + std::to_string(::getpid())) / name)
      .string();
}

void remove_run_dir(const std::string& name) {
  fs::remove_all(run_dir(name));
}

std::string config_copy(const std::string& dir,
                        const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string y = read_text(std::string(TISSUEQ_SOURCE_DIR) + "/configs/robot-vcan.yaml");
  auto replace = [&y](const std::string& from, const std::string& to) {
    const auto at = y.find(from);
    if (at == std::string::npos) {
      std::fprintf(stderr, "config_copy: '%s' not in configs/robot-vcan.yaml\n", from.c_str());
      std::abort();  // the test's assumption about the shipped file broke
    }
    y.replace(at, from.size(), to);
  };
  replace("scene: ../scenes/c1.yaml",
          std::string("scene: ") + TISSUEQ_SOURCE_DIR + "/scenes/c1.yaml");
  for (const auto& [from, to] : edits) replace(from, to);
  fs::create_directories(dir);
  const std::string p = dir + "/robot-vcan.yaml";
  std::ofstream(p) << y;
  return p;
}

std::pair<std::string, std::string> vm_max_missed_tpdo() {
  return {"max_missed_tpdo: 5", "max_missed_tpdo: " + std::to_string(kVmMaxMissedTpdo)};
}

std::string stall_tolerant_config(const std::string& dir) {
  return config_copy(dir, {vm_max_missed_tpdo()});
}

std::string frames_dir() {
  return (fs::path(g_policy).parent_path().parent_path() / "frames").string();
}

std::string image_camera_config(const std::string& dir) {
  const std::string frames = frames_dir();
  const nlohmann::json r =
      nlohmann::json::parse(read_text(frames + "/render.json"), nullptr, false);
  if (!r.is_object() || !r["ttp"].is_array()) {
    std::fprintf(stderr, "image_camera_config: no TTP pixels in %s/render.json\n", frames.c_str());
    std::abort();  // hil-run-interop.sh renders it before the VM starts
  }
  char camera[256];
  std::snprintf(camera, sizeof camera,
                "backend: images\n  path: %s\n  initial_ttp_px: [[%.3f, %.3f], [%.3f, %.3f]]",
                frames.c_str(), r["ttp"][0][0].get<double>(), r["ttp"][0][1].get<double>(),
                r["ttp"][1][0].get<double>(), r["ttp"][1][1].get<double>());
  // SDO time-out 2 s, not 500 ms: at host load 10-14 one run in 30 timed out
  // the shutdown's 0x1016:1 write (strict-remap, after an EMCY stop), within
  // the ~400 ms guest stalls measured there (docs/hal_can.md).
  return config_copy(
      dir, {vm_max_missed_tpdo(),
            {"sdo_timeout_us: 500000", "sdo_timeout_us: 2000000"},
            {"backend: sim   # the plant watching the drives, rendered at 30 frames/s", camera},
            {"fps: 30", "fps: 2"}});
}

namespace {

// candump on vcan0 until a marker frame of ours shows it is listening.
void start_dump_and_wait(Master& m, const std::string& log) {
  fi::CanFrame marker;
  marker.id = 0x7E5;
  for (int i = 0; i < 100 && read_text(log).find("7E5#") == std::string::npos; ++i) {
    m.send(marker);
    m.drain(200);
  }
}

// The complete lines appended to `file` since `offset` (advanced past them).
std::string new_lines(const std::string& file, std::streamoff& offset) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  in.seekg(offset);
  std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto end = chunk.rfind('\n');
  if (end == std::string::npos) return "";
  chunk.resize(end + 1);
  offset += static_cast<std::streamoff>(chunk.size());
  return chunk;
}

}  // namespace

Outcome run(const RunSpec& spec, const std::string& policy) {
  const std::string dir = run_dir(spec.name);
  fs::create_directories(dir);
  auto path = [&dir](const char* n) { return dir + "/" + n; };
  Outcome o;
  Master m;
  Proc dump({"candump", "-L", "-r", "4194304", "vcan0,0:0,#FFFFFFFF"}, path("bus.log"));
  start_dump_and_wait(m, path("bus.log"));
  // The drives stand for firmware on its own CPU: SCHED_FIFO 70, as the other
  // `tissueq run` HIL tests.
  std::vector<std::string> extra = {"--profile", spec.profile};
  extra.insert(extra.end(), spec.faults.begin(), spec.faults.end());
  std::vector<std::string> emu_argv = emulator("1-4", extra);
  if (access("/usr/bin/chrt", X_OK) == 0)
    emu_argv.insert(emu_argv.begin(), {"/usr/bin/chrt", "-f", "70"});
  Proc emu(emu_argv, "", path("emu.log"));
  const auto t0 = std::chrono::steady_clock::now();
  Proc tq({TISSUEQ_BIN, "run", "--config", spec.config, "--policy", policy, "--out", path("out"),
           "--can-log", path("can.log")},
          path("run.out"), path("run.err"));
  RampWatch ramp(500, 8);  // a 1 mm action (1000 counts) and its settle
  std::streamoff seen = 0;
  for (int i = 0; i < spec.timeout_s * 10; ++i) {
    if (tq.poll(o.rc)) break;
    if (spec.sigterm_after_ramp && o.sigterm_us == 0) {
      for (const LogFrame& f : parse_log_text(new_lines(path("bus.log"), seen))) ramp.feed(f);
      if (ramp.done()) {
        o.sigterm_us = fi::realtime_us();
        tq.signal(SIGTERM);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (o.rc < 0) {  // timed out: the process must not linger; the caller's checks fail
    tq.signal(SIGKILL);
    o.rc = tq.wait();
    std::printf("%s: tissueq run did not end within %d s (killed)\n", spec.name.c_str(),
                spec.timeout_s);
  }
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.drain(300);
  emu.stop();
  dump.stop();
  o.out = read_text(path("run.out")) + read_text(path("run.err"));
  const std::string s = read_text(path("out") + "/summary.json");
  if (!s.empty()) o.summary = nlohmann::json::parse(s, nullptr, false);
  o.bus = parse_log(path("can.log"));
  o.can_log = !o.bus.empty();
  if (!o.can_log) o.bus = parse_log(path("bus.log"));
  std::printf("%s (--profile %s): exit %d after %.1f s, %zu frames in %s\n%s\nemulator:\n%s\n",
              spec.name.c_str(), spec.profile.c_str(), o.rc, o.wall_s, o.bus.size(),
              o.can_log ? "the --can-log file" : "candump's log", o.out.c_str(),
              read_text(path("emu.log")).c_str());
  return o;
}

Figures figures(const Outcome& o, std::uint64_t evidence_us) {
  Figures f;
  if (o.summary.is_object() && o.summary.contains("startup_s"))
    f.startup_s = o.summary["startup_s"].get<double>();
  const std::uint64_t enabled = all_drives_enabled(o.bus);
  if (enabled != 0 && !o.bus.empty()) {
    f.startup_log_ms = static_cast<double>(enabled - o.bus.front().t_us) / 1000.0;
    f.startup_syncs = syncs_between(o.bus, 0, enabled);
  }
  const std::uint64_t stop = first_stop(o.bus);
  f.feedback = missed_feedback(o.bus, stop);
  if (evidence_us != 0 && stop > evidence_us) {
    f.stop_ms = static_cast<double>(stop - evidence_us) / 1000.0;
    f.stop_cycles = syncs_between(o.bus, evidence_us, stop);
  }
  return f;
}

void report(const char* line) {
  std::fputs(line, stdout);
  // In the VM, /tmp/vm-out is run-in-vm.sh's shared folder on the host: the
  // figures can be read there while the VM runs (its console is buffered).
  if (std::FILE* f = std::fopen("/tmp/vm-out/matrix.log", "a")) {
    std::fputs(line, f);
    std::fclose(f);
  }
}

void print_figures(const RunSpec& spec, const Outcome& o, const Figures& f, const char* what) {
  char line[512];
  std::snprintf(
      line, sizeof line,
      "[matrix] %s profile=%s exit=%d startup_s=%.2f startup_log_ms=%.1f startup_syncs=%d "
      "cycles=%d missed_tpdo=%d worst_in_row=%d %s_ms=%.1f %s_cycles=%d wall_s=%.1f\n",
      spec.name.c_str(), spec.profile.c_str(), o.rc, f.startup_s, f.startup_log_ms, f.startup_syncs,
      f.feedback.cycles, f.feedback.missed, f.feedback.worst_in_row, what, f.stop_ms, what,
      f.stop_cycles, o.wall_s);
  report(line);
}

}  // namespace tissueq::hil::interop
