#include "run_report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "jaw_report.hpp"
#include "run_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/firmware_if/bus_load.hpp"
#include "tissueq/learning/policy_file.hpp"
#include "tissueq/learning/reward.hpp"

namespace tissueq::cli {

namespace {

nlohmann::json latency_us(const rt::LatencyHistogram& h) {
  return {{"p50", static_cast<double>(h.quantile(0.5)) * 1e-3},
          {"p99", static_cast<double>(h.quantile(0.99)) * 1e-3},
          {"max", static_cast<double>(h.max()) * 1e-3},
          {"n", h.count()}};
}

nlohmann::json realtime_json(const RunReport& r) {
  const control::RealtimeResult& res = *r.result;
  char grants[256];
  control::describe_grants(*r.rt_config, res.grants, grants, sizeof grants);
  return {{"period_us", r.rt_config->period_ns / 1000},
          {"phase_us", static_cast<double>(r.rt_config->phase()) / 1000.0},
          {"cycles", res.stats.cycles},
          {"overruns", res.stats.overruns},
          {"skipped_periods", res.stats.skipped_periods},
          {"wakeup_us", latency_us(res.stats.wakeup)},
          {"compute_us", latency_us(res.stats.compute)},
          {"grants",
           {{"fifo", res.grants.fifo},
            {"affinity", res.grants.affinity},
            {"memory_locked", res.grants.memory_locked},
            {"text", grants}}}};
}

nlohmann::json fault_json(const RunReport& r, std::string& text) {
  if (r.can != nullptr && r.can->fault().reason != rt::Reason::kNone) {
    char buf[192];
    r.can->describe_fault(buf, sizeof buf);
    text = buf;
    const hal_can::FaultRecord& f = r.can->fault();
    char emcy[8];
    std::snprintf(emcy, sizeof emcy, "0x%04X", f.emcy_code);
    return {{"reason", rt::to_string(f.reason)},
            {"node", f.node},
            {"time_us", f.time_us},
            {"emcy", emcy},
            {"statusword", f.statusword},
            {"text", text}};
  }
  if (r.fail_safe()) {
    text = std::string("fault ") + rt::to_string(r.summary->status.reason);
    if (r.refusal) {  // the kinematics refused a setpoint: which grasper, which limit
      char why[64];
      kinematics::describe(r.refusal, why, sizeof why);
      text += std::string(": ") + why;
    }
    return {{"reason", rt::to_string(r.summary->status.reason)}, {"text", text}};
  }
  return nullptr;
}

// policy.json after a training that finished whole and did not diverge.
bool save_whole_policy(const RunReport& r, apps::OutputDir& out) {
  if (!r.policy_complete()) return false;
  const sim::Scene& s = *r.scene;
  const learning::Policy policy = learning::policy_of(
      *r.learner, {s.name, r.config->policy.seed, s.training.episodes,
                   s.training.actions_per_episode, git_revision(), r.image_width, r.image_height});
  return out.attempt("policy.json",
                     [&](const std::filesystem::path& p) { learning::save_policy(p, policy); });
}

nlohmann::json checkpoint_json(const RunReport& r) {
  if (r.checkpoint_path.empty() && r.resumed_from.empty()) return nullptr;
  nlohmann::json j = {{"episode", r.checkpoint_episode},
                      {"file", r.checkpoint_path},
                      {"resumed_from", r.resumed_from},
                      {"write_ms_max", r.checkpoint_write_ms_max}};
  if (!r.checkpoint_error.empty()) j["error"] = r.checkpoint_error;
  return j;
}

// The plant's, the CAN bus's and the frame log's figures, when there are some.
void add_backend_json(const RunReport& r, nlohmann::json& j) {
  if (r.has_plant) {
    j["plant"] = {{"steps", r.plant.steps},
                  {"resets", r.plant.resets},
                  {"rejected_commands", r.plant.rejected},
                  {"max_lag_s", static_cast<double>(r.plant.max_lag_ns) * 1e-9},
                  {"skipped_at_rest_s", static_cast<double>(r.plant.skipped_ns) * 1e-9},
                  {"failed", r.plant.failed}};
  }
  if (r.can != nullptr) {
    const hal_can::BusCounters& c = r.can->counters();
    j["can"] = {{"unknown_frames", c.unknown_frames},
                {"malformed", c.malformed},
                {"error_frames", c.error_frames},
                {"back_pressure", c.back_pressure},
                {"rx_queue_dropped", c.rx_queue_dropped},
                {"worst_missed_tpdo_in_row", c.worst_missed_tpdo}};
    if (r.can->kinematics().jaw_axis(0) >= 0 || r.can->kinematics().jaw_axis(1) >= 0)
      j["jaws"] = jaws_json(*r.can, r.fail_safe());
  }
  if (!r.can_log_path.empty()) {
    j["can_log"] = {{"path", r.can_log_path},
                    {"frames", r.can_log_written},
                    {"dropped", r.can_log_dropped},
                    {"error", r.can_log_error}};
  }
}

// The lines on stderr: the executor's refusal, the fault, the log, the shutdown.
void report_errors(const RunReport& r, const std::string& fault_text) {
  if (!r.ran.is_ok()) {
    char grants[256];
    control::describe_grants(*r.rt_config, r.result->grants, grants, sizeof grants);
    std::fprintf(stderr, "tissueq: run: realtime executor: %s (%s)\n", rt::to_string(r.ran.reason),
                 grants);
  }
  if (r.fail_safe()) std::fprintf(stderr, "tissueq: run: fail-safe stop: %s\n", fault_text.c_str());
  if (!r.can_log_error.empty())
    std::fprintf(stderr, "tissueq: run: --can-log: %s\n", r.can_log_error.c_str());
  if (r.can != nullptr && r.can->counters().rx_queue_dropped != 0)
    std::fprintf(
        stderr,
        "tissueq: run: warning: the kernel dropped %u received CAN frames on a full "
        "receive queue (can.rx_queue_dropped; docs/hal_can_faults.md, \"Receive queue\")\n",
        static_cast<unsigned>(r.can->counters().rx_queue_dropped));
  if (!r.shutdown_ok)
    std::fprintf(stderr, "tissueq: run: shutdown not acknowledged: %s\n", r.shutdown_error.c_str());
}

}  // namespace

void print_can_bus_load(const system::RunConfig& cfg) {
  const auto load = firmware_if::bus_load(cfg.arm.can.axis_count, 1e6 / cfg.arm.can.period_us,
                                          cfg.arm.can.bitrate);
  std::printf("run: %s: %s\n", cfg.arm.iface.c_str(), load.message);
}

int write_run_outputs(const RunReport& r, apps::OutputDir& out, bool quiet) {
  const control::ControllerSummary& sum = *r.summary;
  const bool train = r.config->policy.mode == system::PolicyMode::kTrain;
  const double success_error_px = learning::error_norm_of_reward(r.success_reward);
  const bool policy_written = save_whole_policy(r, out);
  out.attempt_text("run.csv", decisions_csv(r.rows));
  if (!r.rows.empty()) {
    out.attempt(train ? "reward.png" : "error.png", [&](const std::filesystem::path& p) {
      if (train)
        write_reward_plot(r.rows, r.scene->name, r.success_reward, p);
      else
        write_error_plot(r.rows, r.scene->name, success_error_px, p);
    });
  }
  std::string fault_text;
  const nlohmann::json fault = fault_json(r, fault_text);
  const bool partial = r.partial();
  nlohmann::json j = {
      {"scene", r.scene->name},
      {"scene_file", r.config->scene},
      {"config", r.config->source},
      {"mode", to_string(r.config->policy.mode)},
      {"arm", to_string(r.config->arm.backend)},
      {"camera", to_string(r.config->camera.backend)},
      {"policy", r.policy_path},
      {"decisions", sum.decisions},
      {"interrupted", r.interrupted},
      {"budget_expired", r.budget_expired},
      {"fault", fault},
      {"safety",
       {{"workspace_clamps", r.safety->workspace_clamps},
        {"stretch_clamps", r.safety->stretch_clamps},
        {"step_limits", r.safety->step_limits},
        {"stale_holds", r.safety->stale_holds},
        {"faults", r.safety->faults}}},
      {"vision",
       {{"frames", r.vision.frames},
        {"camera_errors", r.vision.camera_errors},
        {"tracker_errors", r.vision.tracker_errors}}},
      {"startup_s", r.startup_s},
      {"run_s", r.run_s},
      {"shutdown", {{"acknowledged", r.shutdown_ok}, {"error", r.shutdown_error}}},
      {"policy_written", policy_written},
      {"checkpoint", checkpoint_json(r)},
      {"git_revision", git_revision()},
  };
  j.update(episode_summary_json(sum, r.rows, success_error_px, partial));
  if (r.ran.is_ok()) j["realtime"] = realtime_json(r);
  add_backend_json(r, j);
  j["outputs_failed"] = out.failures();
  int code = 0;
  if (!r.ran.is_ok() || !r.can_log_error.empty() || !out.failures().empty()) code = 1;
  if (r.fail_safe()) code = kExitFailSafe;
  if (!r.shutdown_ok) code = kExitShutdown;
  j["exit_code"] = code;
  if (!out.attempt_text("summary.json", j.dump(2) + "\n") && code == 0) code = 1;
  out.commit();

  for (const std::string& f : out.failures()) std::fprintf(stderr, "tissueq: run: %s\n", f.c_str());
  report_errors(r, fault_text);
  if (partial && r.checkpoint_episode >= 0 && !r.checkpoint_path.empty())
    std::fprintf(stderr, "tissueq: run: checkpoint after episode %d kept in %s (--resume %s)\n",
                 r.checkpoint_episode, r.checkpoint_path.c_str(), out.dir().string().c_str());
  if (!quiet) {
    std::printf("run %s: final error %.1f px, %s after %d actions%s; results in %s\n",
                r.scene->name.c_str(), sum.final_error_px,
                sum.success && !partial ? "success" : "no success",
                r.rows.empty() ? 0 : r.rows.back().index, partial ? " (partial)" : "",
                out.dir().string().c_str());
  }
  return code;
}

}  // namespace tissueq::cli
