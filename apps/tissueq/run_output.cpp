#include "run_output.hpp"

#include <csignal>
#include <cstdio>
#include <sstream>

#include "tissueq/apps/plot.hpp"
#include "tissueq/rt/observation.hpp"

#include "tissueq_git_revision.hpp"  // generated at build time (cmake/GitRevision.cmake)

namespace tissueq::cli {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) {
  g_interrupted.store(true);
}
}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() {
  return g_interrupted.load();
}

std::string git_revision() {
  return TISSUEQ_GIT_REVISION;
}

nlohmann::json episode_summary_json(const control::ControllerSummary& sum,
                                    const std::vector<control::DecisionRecord>& rows,
                                    double success_error_px, bool partial) {
  return {
      {"final_error_px", sum.final_error_px},
      {"initial_error_px", rows.empty() ? 0.0 : rows.front().error_px},
      {"success", sum.success && !partial},
      {"actions", rows.empty() ? 0 : rows.back().index},
      {"actions_to_success", sum.actions_to_success >= 0 ? nlohmann::json(sum.actions_to_success)
                                                         : nlohmann::json(nullptr)},
      {"stopped_by_f17", sum.actions_to_success >= 0},
      {"occluded", sum.occluded},
      {"retreats", sum.retreats},
      {"success_error_px", success_error_px},
      {"partial", partial},
  };
}

std::string decisions_csv(const std::vector<control::DecisionRecord>& rows) {
  std::ostringstream out;
  out << "episode,action,reward,error_px,epsilon,alpha,occluded,q,td_error,"
         "action_id,next_action_id,updated,explored,ttp1_u,ttp1_v,ttp2_u,ttp2_v,"
         "grasper1_x_m,grasper1_y_m,grasper2_x_m,grasper2_y_m,t_s,ttp1_why,ttp2_why\n";
  char buf[512];
  for (const auto& r : rows) {
    std::snprintf(
        buf, sizeof(buf),
        "%d,%d,%.9g,%.6g,%.6g,%.6g,%d,%.9g,%.9g,%d,%d,%d,%d,%.3f,%.3f,%.3f,%.3f,%.6f,%.6f,"
        "%.6f,%.6f,%.3f,%s,%s\n",
        r.episode, r.index, r.reward, r.error_px, r.epsilon, r.alpha, r.occluded ? 1 : 0, r.q,
        r.td_error, r.action, r.next_action, r.updated ? 1 : 0, r.explored ? 1 : 0, r.ttp_px[0],
        r.ttp_px[1], r.ttp_px[2], r.ttp_px[3], r.grasper_m[0].x, r.grasper_m[0].y, r.grasper_m[1].x,
        r.grasper_m[1].y, static_cast<double>(r.t_ns) * 1e-9,
        rt::to_string(static_cast<rt::TtpInvalid>(r.ttp_why[0])),
        rt::to_string(static_cast<rt::TtpInvalid>(r.ttp_why[1])));
    out << buf;
  }
  return out.str();
}

void write_reward_plot(const std::vector<control::DecisionRecord>& rows, const std::string& scene,
                       double success_reward, const std::filesystem::path& path) {
  apps::Chart c;
  c.title = "training reward, " + scene;
  c.x_label = "action";
  c.y_label = "reward R";
  apps::Series line{"reward per action", {}, {}};
  apps::Series bars{"episode mean", {}, {}};
  bars.style = apps::Series::Style::kBars;
  bars.b = 40;
  bars.g = 160;
  bars.r = 240;
  int episode = -1;
  double sum = 0;
  int n = 0;
  double first_x = 0;
  auto close_episode = [&](double last_x) {
    if (n == 0) return;
    bars.x.push_back((first_x + last_x) / 2);
    bars.y.push_back(sum / n);
    bars.bar_width = last_x - first_x + 1;
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double x = static_cast<double>(i + 1);
    if (rows[i].episode != episode) {
      close_episode(x - 1);
      episode = rows[i].episode;
      sum = 0;
      n = 0;
      first_x = x;
    }
    line.x.push_back(x);
    line.y.push_back(rows[i].reward);
    sum += rows[i].reward;
    ++n;
  }
  close_episode(static_cast<double>(rows.size()));
  c.series = {bars, line};
  c.hlines.push_back({"success " + std::to_string(success_reward).substr(0, 4), success_reward});
  apps::write_chart_png(c, path);
}

void write_error_plot(const std::vector<control::DecisionRecord>& rows, const std::string& scene,
                      double success_error_px, const std::filesystem::path& path) {
  apps::Chart c;
  c.title = "test episode error, " + scene;
  c.x_label = "action";
  c.y_label = "|e| (px)";
  apps::Series line{"error norm", {}, {}};
  line.style = rows.size() > 1 ? apps::Series::Style::kLine : apps::Series::Style::kPoints;
  for (const auto& r : rows) {
    line.x.push_back(r.index);
    line.y.push_back(r.error_px);
  }
  c.series = {line};
  c.hlines.push_back({"success 12.5 px", success_error_px});
  apps::write_chart_png(c, path);
}

std::string safe_stop_text(const control::Controller& ctl) {
  std::string text = rt::to_string(ctl.summary().status.reason);
  if (ctl.safety().refused()) {
    char why[64];
    kinematics::describe(ctl.safety().refused(), why, sizeof why);
    text += std::string(": ") + why;
  }
  return text;
}

}  // namespace tissueq::cli
