#include "jaw_report.hpp"

namespace tissueq::cli {

nlohmann::json jaws_json(const hal_can::CanMaster& m, bool fail_safe) {
  nlohmann::json list = nlohmann::json::array();
  const hal_can::JawConfig& cfg = m.config().jaw;
  for (int g = 0; g < rt::kGraspers; ++g) {
    const int a = m.kinematics().jaw_axis(g);
    if (a < 0) continue;
    const hal_can::JawRamp& j = m.jaw(g);
    const bool opened = m.jaw_open_commanded();
    const char* why = opened             ? nullptr
                      : fail_safe        ? "fault stop: the jaw holds the tissue"
                      : !cfg.open_at_end ? "arm.jaw.open_at_end is false"
                                         : "the close was not reached";
    list.push_back({{"grasper", g + 1},
                    {"node", m.config().axes[static_cast<std::size_t>(a)].node},
                    {"state", hal_can::to_string(j.phase())},
                    {"position", m.jaw_position(g)},
                    {"closed", cfg.closed},
                    {"close_reached", j.closed_reached()},
                    {"close_syncs", j.close_cycles()},
                    {"open_at_end", cfg.open_at_end},
                    {"opened", opened && j.phase() == hal_can::JawPhase::kOpen},
                    {"left_closed_because", why ? nlohmann::json(why) : nlohmann::json(nullptr)}});
  }
  return list;
}

}  // namespace tissueq::cli
