#pragma once
// What `tissueq train` and `tissueq test` leave behind: CSV rows, plots, the
// frame strip, and the interrupt flag both watch.
#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tissueq/control/controller.hpp"
#include "tissueq/control/decision_record.hpp"

namespace tissueq::cli {

// train.csv / test.csv: one row per record. The first columns are the
// contract (episode, action, reward, error_px, epsilon, alpha, occluded, q,
// td_error); the rest help a person read a run.
std::string decisions_csv(const std::vector<control::DecisionRecord>& rows);

// reward.png: reward per action (line) and the per-episode mean (bars), the
// paper's Fig. 4a. Throws naming the file on failure.
void write_reward_plot(const std::vector<control::DecisionRecord>& rows, const std::string& scene,
                       double success_reward, const std::filesystem::path& path);

// error.png: error norm against actions in the test episode (Fig. 4b).
void write_error_plot(const std::vector<control::DecisionRecord>& rows, const std::string& scene,
                      double success_error_px, const std::filesystem::path& path);

// The fields of one greedy episode's summary.json that `tissueq test` and
// `tissueq run` share: final/initial error, success (never when partial),
// actions, actions_to_success (null if f17 never held), stopped_by_f17,
// occluded, retreats, success_error_px, partial.
nlohmann::json episode_summary_json(const control::ControllerSummary& sum,
                                    const std::vector<control::DecisionRecord>& rows,
                                    double success_error_px, bool partial);

// Why a safe stop stopped `ctl`: the reason's name, and for a kinematics
// refusal which grasper and limit ("joint_limit: grasper 2: yaw_limit").
std::string safe_stop_text(const control::Controller& ctl);

// Ctrl-C: the first SIGINT/SIGTERM sets the flag; runs stop at the next chunk
// and mark their results partial.
void install_interrupt_handler();
bool interrupted();

// "git describe" of the source tree the binary was built from, or "unknown".
std::string git_revision();

}  // namespace tissueq::cli
