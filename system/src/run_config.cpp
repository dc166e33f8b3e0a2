// Run configuration YAML -> RunConfig on the shared field reader (the scene
// loader's, yaml_reader.hpp): one-line errors naming file, line and field.
#include "tissueq/system/run_config.hpp"

#include <cstdio>
#include <limits>

#include "kinematics_reader.hpp"
#include "run_config_ids.hpp"
#include "tissueq/firmware_if/bus_load.hpp"
#include "tissueq/firmware_if/eds.hpp"
#include "yaml_reader.hpp"

namespace tissueq::system {

namespace {

using detail::YamlReader;

class Parser : public YamlReader {
 public:
  using YamlReader::YamlReader;

  RunConfig parse(const YAML::Node& root);

 private:
  std::vector<std::string> warnings;  // printed as they come, then RunConfig::warnings
  void parse_arm(const YAML::Node& n, ArmSection& a);
  // `angular`: a yaw or pitch axis, whose keys are counts_per_rad, min_rad, max_rad.
  void parse_axis(const YAML::Node& n, const std::string& f, bool angular, hal_can::AxisConfig& ax);
  void parse_eds(const YAML::Node& v, const std::string& g, hal_can::AxisConfig& ax);
  void parse_axes(const YAML::Node& n, hal_can::CanArmConfig& c);
  void check_period(const YAML::Node& n, const hal_can::CanArmConfig& c);
  void parse_camera(const YAML::Node& n, CameraSection& c);
  void parse_policy(const YAML::Node& n, PolicySection& p);
  void parse_realtime(const YAML::Node& n, RealtimeSection& r);
  void parse_tracker(const YAML::Node& n, TrackerSection& t);

  template <typename F>
  void opt(const YAML::Node& parent, const char* key, const std::string& field, F&& set) const {
    with(parent, key, field, std::forward<F>(set));
  }
};

constexpr std::int64_t kU32 = std::numeric_limits<std::uint32_t>::max();

// "expected a list of 6 axes (grasper 1 yaw, pitch, insertion, grasper 2 ...)".
std::string axes_expected(const kinematics::ArmKinematics& k) {
  std::string s = "expected a list of " + std::to_string(k.axes()) + " axes (";
  for (int a = 0; a < k.axes(); ++a) {
    for (int g = 0; g < rt::kGraspers; ++g)
      if (k.first_axis(g) == a)
        s += std::string(a > 0 ? ", " : "") + "grasper " + std::to_string(g + 1) + " ";
    if (s.back() != ' ') s += ", ";
    s += kinematics::to_string(k.role(a));
  }
  return s + (k.mode() == kinematics::Mode::kRcm ? ") for arm.kinematics rcm" : ")");
}
constexpr std::int64_t kI32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kI32Max = std::numeric_limits<std::int32_t>::max();

void Parser::parse_axis(const YAML::Node& n, const std::string& f, bool angular,
                        hal_can::AxisConfig& ax) {
  if (angular)
    only_keys(
        n, f,
        {"node", "counts_per_rad", "sign", "offset_counts", "min_rad", "max_rad", "expect", "eds"});
  else
    only_keys(n, f,
              {"node", "counts_per_m", "sign", "offset_counts", "min_m", "max_m", "expect", "eds"});
  const char* per = angular ? "counts_per_rad" : "counts_per_m";
  const char* lo = angular ? "min_rad" : "min_m";
  const char* hi = angular ? "max_rad" : "max_m";
  if (angular) {  // the cartesian defaults (+-5 cm) mean nothing for an angle
    ax.min_m = -1.0;
    ax.max_m = 1.0;
    ax.counts_per_m = 1.0e5;
  }
  ax.node =
      static_cast<std::uint8_t>(integer(child(n, "node", f + ".node", true), f + ".node", 1, 127));
  opt(n, per, f + "." + per, [&](const YAML::Node& v, const std::string& g) {
    ax.counts_per_m = number(v, g);
    if (ax.counts_per_m <= 0) fail(v, g, "expected > 0, got " + v.Scalar());
  });
  opt(n, "sign", f + ".sign", [&](const YAML::Node& v, const std::string& g) {
    ax.sign = static_cast<int>(integer(v, g, -1, 1));
    if (ax.sign == 0) fail(v, g, "expected 1 or -1, got 0");
  });
  opt(n, "offset_counts", f + ".offset_counts", [&](const YAML::Node& v, const std::string& g) {
    ax.offset_counts = static_cast<std::int32_t>(integer(v, g, kI32Min, kI32Max));
  });
  opt(n, lo, f + "." + lo,
      [&](const YAML::Node& v, const std::string& g) { ax.min_m = number(v, g); });
  opt(n, hi, f + "." + hi,
      [&](const YAML::Node& v, const std::string& g) { ax.max_m = number(v, g); });
  if (ax.min_m >= ax.max_m) fail(n, f, std::string(lo) + " must be below " + hi);
  // expect: {vendor_id, product_code, revision}, each optional (never by default).
  opt(n, "expect", f + ".expect", [&](const YAML::Node& e, const std::string& g) {
    if (!e.IsMap()) fail(e, g, "expected a map {vendor_id, product_code, revision}");
    only_keys(e, g, {"vendor_id", "product_code", "revision"});
    auto id = [&](const char* key, std::optional<std::uint32_t>& dst) {
      opt(e, key, g + "." + key, [&](const YAML::Node& v, const std::string& h) {
        std::uint32_t x = 0;
        if (!v.IsScalar() || !detail::parse_u32_id(v.Scalar(), x))
          fail(v, h,
               "expected a 32-bit unsigned number (decimal or 0x hex), got '" +
                   (v.IsScalar() ? v.Scalar() : std::string()) + "'");
        dst = x;
      });
    };
    id("vendor_id", ax.expect.vendor_id);
    id("product_code", ax.expect.product_code);
    id("revision", ax.expect.revision);
  });
  opt(n, "eds", f + ".eds",
      [&](const YAML::Node& v, const std::string& g) { parse_eds(v, g, ax); });
}

// arm.axes[i].eds: the drive's EDS/DCF (relative to the config's folder, node
// ids as $NODEID of this axis) digested into the axis' DriveFacts, which the
// CAN master's start-up plan follows (docs/hal_can.md "EDS-driven start-up").
// The reader's error is this field's one line; its warnings go to stderr and
// RunConfig::warnings, not fatal.
void Parser::parse_eds(const YAML::Node& v, const std::string& g, hal_can::AxisConfig& ax) {
  const std::string file = path(v, g);
  if (file.size() >= ax.eds.file.size())
    fail(v, g, "path over " + std::to_string(ax.eds.file.size() - 1) + " characters: " + file);
  const firmware_if::eds::EdsLoad l = firmware_if::eds::load_eds(file, ax.node);
  if (!l.ok) fail(v, g, l.error);
  for (const firmware_if::eds::Warning& w : l.eds.warnings) {
    warnings.push_back(g + ": " + firmware_if::eds::format_warning(l.eds, w));
    std::fprintf(stderr, "tissueq: warning: %s\n", warnings.back().c_str());
  }
  hal_can::set_axis_eds(ax.eds, firmware_if::eds::make_drive_facts(l.eds), file.c_str());
}

void Parser::parse_arm(const YAML::Node& n, ArmSection& a) {
  // The section's keys, packed (20 of them: clang-format would put one a line).
  // clang-format off
  only_keys(n, "arm",
            {"backend", "iface", "bitrate", "period_us", "heartbeat_ms", "heartbeat_timeout_us",
             "max_missed_tpdo", "following_error_window", "sdo_timeout_us", "boot_timeout_us",
             "enable_timeout_us", "shutdown_timeout_us", "master_node", "master_heartbeat_ms",
             "master_heartbeat_timeout_ms", "allow_sync_only", "require_drive_supervision",
             "kinematics", "axes", "jaw"});
  // clang-format on
  const YAML::Node b = child(n, "backend", "arm.backend", true);
  const std::string kind = text(b, "arm.backend");
  if (kind == "sim") {
    a.backend = ArmBackend::kSim;
    for (const char* k : {"iface", "axes", "bitrate", "period_us", "kinematics", "jaw"})
      if (n[k].IsDefined()) fail(n[k], std::string("arm.") + k, "only for backend can");
    return;
  }
  if (kind != "can") fail(b, "arm.backend", "expected sim or can, got '" + kind + "'");
  a.backend = ArmBackend::kCan;
  hal_can::CanArmConfig& c = a.can;
  a.iface = text(child(n, "iface", "arm.iface", true), "arm.iface");
  auto u32 = [&](const char* key, std::int64_t lo, auto& dst) {
    opt(n, key, std::string("arm.") + key, [&](const YAML::Node& v, const std::string& g) {
      using T = std::remove_reference_t<decltype(dst)>;
      dst = static_cast<T>(
          integer(v, g, lo, std::min<std::int64_t>(kU32, std::numeric_limits<T>::max())));
    });
  };
  opt(n, "bitrate", "arm.bitrate", [&](const YAML::Node& v, const std::string& g) {
    c.bitrate = number(v, g);
    if (c.bitrate < 10000 || c.bitrate > 1000000)
      fail(v, g, "expected 10000..1000000 bit/s (classic CAN), got " + v.Scalar());
  });
  u32("period_us", 100, c.period_us);
  u32("heartbeat_ms", 1, c.heartbeat_ms);
  u32("heartbeat_timeout_us", 1, c.heartbeat_timeout_us);
  u32("max_missed_tpdo", 0, c.max_missed_tpdo);
  u32("following_error_window", 1, c.following_error_window);
  u32("sdo_timeout_us", 1000, c.sdo_timeout_us);
  u32("boot_timeout_us", 1000, c.boot_timeout_us);
  u32("enable_timeout_us", 1000, c.enable_timeout_us);
  u32("shutdown_timeout_us", 1000, c.shutdown_timeout_us);
  opt(n, "master_node", "arm.master_node", [&](const YAML::Node& v, const std::string& g) {
    c.master_node = static_cast<std::uint8_t>(integer(v, g, 1, 127));  // a CANopen node id
  });
  u32("master_heartbeat_ms", 0, c.master_heartbeat_ms);
  u32("master_heartbeat_timeout_ms", 0, c.master_heartbeat_timeout_ms);
  opt(n, "allow_sync_only", "arm.allow_sync_only",
      [&](const YAML::Node& v, const std::string& g) { c.allow_sync_only = boolean(v, g); });
  opt(n, "require_drive_supervision", "arm.require_drive_supervision",
      [&](const YAML::Node& v, const std::string& g) {
        c.require_drive_supervision = boolean(v, g);
      });
  if (c.heartbeat_timeout_us <= static_cast<std::uint32_t>(c.heartbeat_ms) * 1000U)
    fail(child(n, "heartbeat_timeout_us", "arm.heartbeat_timeout_us", false).IsDefined()
             ? n["heartbeat_timeout_us"]
             : n,
         "arm.heartbeat_timeout_us", "must exceed heartbeat_ms (one heartbeat period)");
  parse_axes(n, c);
  detail::read_jaw(*this, n, c);
  check_period(n, c);
  if (!hal_can::validate(c).is_ok()) fail(n, "arm", "rejected by the CAN arm's checks");
}

// arm.kinematics, then arm.axes in the kinematics' order and units.
void Parser::parse_axes(const YAML::Node& n, hal_can::CanArmConfig& c) {
  opt(n, "kinematics", "arm.kinematics", [&](const YAML::Node& v, const std::string& g) {
    detail::read_kinematics(*this, v, g, c.kinematics);
  });
  kinematics::ArmKinematics kin;
  (void)kin.configure(c.kinematics);  // read_kinematics refused what it would not take
  c.axis_count = kin.axes();
  const YAML::Node axes = child(n, "axes", "arm.axes", true);
  if (!axes.IsSequence() || axes.size() != static_cast<std::size_t>(c.axis_count))
    fail(axes, "arm.axes", axes_expected(kin));
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const std::string f = "arm.axes[" + std::to_string(i) + "]";
    const kinematics::AxisRole role = kin.role(static_cast<int>(i));
    parse_axis(axes[i], f,
               role == kinematics::AxisRole::kYaw || role == kinematics::AxisRole::kPitch,
               c.axes[i]);
    for (std::size_t k = 0; k < i; ++k)
      if (c.axes[k].node == c.axes[i].node)
        fail(axes[i]["node"], f + ".node",
             "node " + std::to_string(c.axes[i].node) + " already used by arm.axes[" +
                 std::to_string(k) + "]");
  }
  if (c.master_heartbeat_ms != 0)
    for (std::size_t i = 0; i < axes.size(); ++i)
      if (c.axes[i].node == c.master_node)
        fail(n["master_node"].IsDefined() ? n["master_node"] : axes[i]["node"], "arm.master_node",
             "node " + std::to_string(c.master_node) + " is arm.axes[" + std::to_string(i) +
                 "]'s id: the master's heartbeat needs its own");
}

// The bus must carry the cycle at arm.period_us: else the period that would.
void Parser::check_period(const YAML::Node& n, const hal_can::CanArmConfig& c) {
  const std::uint32_t min_us = hal_can::min_period_us(c);
  if (c.period_us < min_us) {
    const firmware_if::BusLoad load =
        firmware_if::bus_load(c.axis_count, 1e6 / c.period_us, c.bitrate);
    const YAML::Node at = n["period_us"].IsDefined() ? n["period_us"] : n;
    fail(at, "arm.period_us",
         std::string(load.message) + (load.fits ? " (with the master heartbeat: over 70%)" : "") +
             "; " + std::to_string(c.axis_count) +
             " axes need period_us >= " + std::to_string(min_us) + " at " +
             std::to_string(static_cast<long>(c.bitrate)) + " bit/s");
  }
}

void Parser::parse_camera(const YAML::Node& n, CameraSection& c) {
  only_keys(n, "camera",
            {"backend", "device", "path", "fps", "initial_ttp_px", "observation_timeout_s"});
  const YAML::Node b = child(n, "backend", "camera.backend", true);
  const std::string kind = text(b, "camera.backend");
  if (kind == "sim") {
    c.backend = CameraBackend::kSim;
  } else if (kind == "v4l2") {
    c.backend = CameraBackend::kV4l2;
    c.source = text(child(n, "device", "camera.device", true), "camera.device");
  } else if (kind == "video" || kind == "images") {
    c.backend = kind == "video" ? CameraBackend::kVideo : CameraBackend::kImages;
    c.source = path(child(n, "path", "camera.path", true), "camera.path");
  } else {
    fail(b, "camera.backend", "expected sim, v4l2, video or images, got '" + kind + "'");
  }
  if (c.backend != CameraBackend::kV4l2 && n["device"].IsDefined())
    fail(n["device"], "camera.device", "only for backend v4l2");
  if (c.backend != CameraBackend::kVideo && c.backend != CameraBackend::kImages &&
      n["path"].IsDefined())
    fail(n["path"], "camera.path", "only for backends video and images");
  opt(n, "fps", "camera.fps", [&](const YAML::Node& v, const std::string& g) {
    c.fps = number(v, g);
    if (c.fps <= 0 || c.fps > 1000) fail(v, g, "expected 0 < fps <= 1000, got " + v.Scalar());
  });
  opt(n, "observation_timeout_s", "camera.observation_timeout_s",
      [&](const YAML::Node& v, const std::string& g) {
        c.observation_timeout_s = number(v, g);
        if (c.observation_timeout_s <= 0 || c.observation_timeout_s > 3600)
          fail(v, g, "expected 0 < seconds <= 3600, got " + v.Scalar());
      });
  opt(n, "initial_ttp_px", "camera.initial_ttp_px", [&](const YAML::Node& v, const std::string& g) {
    if (!v.IsSequence() || v.size() != 2) fail(v, g, "expected [[u1, v1], [u2, v2]]");
    std::array<std::array<double, 2>, 2> px{};
    for (std::size_t t = 0; t < 2; ++t) {
      const std::string gt = g + "[" + std::to_string(t) + "]";
      if (!v[t].IsSequence() || v[t].size() != 2) fail(v[t], gt, "expected [u, v] pixels");
      for (std::size_t k = 0; k < 2; ++k) {
        px[t][k] = number(v[t][k], gt + "[" + std::to_string(k) + "]");
        if (px[t][k] < 0) fail(v[t][k], gt, "pixels must be >= 0");
      }
    }
    c.initial_ttp_px = px;
  });
  if (c.backend != CameraBackend::kSim && !c.initial_ttp_px)
    fail(n, "camera.initial_ttp_px",
         "missing: a real camera needs the TTPs' pixels in the first frame");
}

void Parser::parse_policy(const YAML::Node& n, PolicySection& p) {
  only_keys(n, "policy", {"file", "mode", "seed", "episodes", "actions"});
  opt(n, "file", "policy.file",
      [&](const YAML::Node& v, const std::string& g) { p.file = path(v, g); });
  opt(n, "mode", "policy.mode", [&](const YAML::Node& v, const std::string& g) {
    const std::string m = text(v, g);
    if (m == "greedy") {
      p.mode = PolicyMode::kGreedy;
    } else if (m == "train") {
      p.mode = PolicyMode::kTrain;
    } else {
      fail(v, g, "expected greedy or train, got '" + m + "'");
    }
  });
  opt(n, "seed", "policy.seed", [&](const YAML::Node& v, const std::string& g) {
    p.seed = static_cast<std::uint64_t>(integer(v, g, 0, std::numeric_limits<std::int64_t>::max()));
  });
  opt(n, "episodes", "policy.episodes", [&](const YAML::Node& v, const std::string& g) {
    p.episodes = static_cast<int>(integer(v, g, 1, sim::kMaxEpisodes));
  });
  opt(n, "actions", "policy.actions", [&](const YAML::Node& v, const std::string& g) {
    p.actions = static_cast<int>(integer(v, g, 1, sim::kMaxActionsPerEpisode));
  });
  if (p.mode == PolicyMode::kGreedy && n["episodes"].IsDefined())
    fail(n["episodes"], "policy.episodes", "only for mode train (greedy runs one episode)");
}

void Parser::parse_realtime(const YAML::Node& n, RealtimeSection& r) {
  only_keys(n, "realtime", {"priority", "cpu", "lock_memory", "require_realtime", "period_us"});
  opt(n, "priority", "realtime.priority", [&](const YAML::Node& v, const std::string& g) {
    r.priority = static_cast<int>(integer(v, g, 0, 99));
  });
  opt(n, "cpu", "realtime.cpu", [&](const YAML::Node& v, const std::string& g) {
    r.cpu = static_cast<int>(integer(v, g, -1, 1023));
  });
  opt(n, "lock_memory", "realtime.lock_memory",
      [&](const YAML::Node& v, const std::string& g) { r.lock_memory = boolean(v, g); });
  opt(n, "require_realtime", "realtime.require_realtime",
      [&](const YAML::Node& v, const std::string& g) { r.require_realtime = boolean(v, g); });
  opt(n, "period_us", "realtime.period_us", [&](const YAML::Node& v, const std::string& g) {
    r.period_us = static_cast<std::uint32_t>(integer(v, g, 100, 1000000));
  });
}

void Parser::parse_tracker(const YAML::Node& n, TrackerSection& t) {
  only_keys(n, "tracker", {"min_area_fraction", "min_fill_fraction"});
  auto fraction = [&](const char* key, double& dst) {
    opt(n, key, std::string("tracker.") + key, [&](const YAML::Node& v, const std::string& g) {
      dst = number(v, g);
      if (dst <= 0 || dst > 1) fail(v, g, "expected 0 < value <= 1, got " + v.Scalar());
    });
  };
  fraction("min_area_fraction", t.min_area_fraction);
  fraction("min_fill_fraction", t.min_fill_fraction);
}

RunConfig Parser::parse(const YAML::Node& root) {
  // Top-level keys: checked by parse_yaml (kSections) before the tree is built.
  if (!root.IsMap()) fail(root, "(top level)", "expected a mapping");
  RunConfig c;
  c.source = source();
  c.scene = path(child(root, "scene", "scene", true), "scene");
  parse_arm(child(root, "arm", "arm", true), c.arm);
  parse_camera(child(root, "camera", "camera", true), c.camera);
  opt(root, "policy", "policy",
      [&](const YAML::Node& v, const std::string&) { parse_policy(v, c.policy); });
  opt(root, "realtime", "realtime",
      [&](const YAML::Node& v, const std::string&) { parse_realtime(v, c.realtime); });
  opt(root, "tracker", "tracker",
      [&](const YAML::Node& v, const std::string&) { parse_tracker(v, c.tracker); });
  if (c.arm.backend == ArmBackend::kCan) {
    const YAML::Node rt = root["realtime"];
    if (c.realtime.period_us && *c.realtime.period_us != c.arm.can.period_us)
      fail(rt["period_us"], "realtime.period_us",
           "must equal arm.period_us (" + std::to_string(c.arm.can.period_us) +
               " us): the servo cycle is the SYNC period");
    c.realtime.period_us = c.arm.can.period_us;
  }
  c.warnings = warnings;
  return c;
}

}  // namespace

RunConfig parse_run_config(const std::string& yaml_text, const std::string& source) {
  static const std::vector<std::string> kSections = {"scene",  "arm",      "camera",
                                                     "policy", "realtime", "tracker"};
  FieldLines lines;
  RunConfig c = detail::parse_yaml(yaml_text, source, kSections, [&](const YAML::Node& root) {
    return Parser(source, &lines).parse(root);
  });
  c.lines = std::move(lines);
  return c;
}

RunConfig load_run_config(const std::string& path) {
  return parse_run_config(detail::read_text_file(path), path);
}

}  // namespace tissueq::system
