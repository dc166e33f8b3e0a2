#pragma once
// Reads the kinematics of an arm from YAML (private to tissueq::system): the
// run config's arm.kinematics and the scene's graspers[].port_m share the one
// instrument reader, so both give the same fields, units and errors.
// Not real-time (yaml-cpp).
//
//   arm.kinematics:
//     type: rcm                      # cartesian (the default) or rcm
//     instruments:                   # rcm: one per grasper, grasper 1 first
//       - port_m: [x, y, z]          # the port (remote centre), base frame
//         plane_z_m: 0.002           # z of the tip's motion plane
//         yaw_deg: [-60, 60]         # joint limits (default +-57.3 deg = 1 rad)
//         pitch_deg: [-60, 60]
//         insertion_m: [0.02, 0.25]  # insertion range
//         near_port_m: 0.01          # refused closer than this to the port
//         max_rate_deg_s: [115, 115] # yaw, pitch velocity limits
//         max_insertion_m_s: 0.1
//         jaw: false                 # one more axis after insertion
#include <string>

#include "tissueq/hal_can/axis_config.hpp"
#include "tissueq/kinematics/arm_kinematics.hpp"
#include "yaml_reader.hpp"

namespace tissueq::system::detail {

// One instrument's fields of mapping `n` (path `field`) into `g`; fields that
// are absent keep g's values; port_m is required. Unknown keys are not
// checked here (the caller's only_keys does). Throws ConfigError for a bad
// value, limits kinematics::valid() refuses, or (with `check_plane`) a port
// not above g.plane_z_m by more than near_port_m (a scene's plane is its
// workspace's: validate_scene checks it).
void read_instrument(const YamlReader& r, const YAML::Node& n, const std::string& field,
                     bool check_plane, kinematics::GrasperKinematics& g);

// arm.kinematics (mapping `n`, path `field`) into `out`; throws ConfigError.
void read_kinematics(const YamlReader& r, const YAML::Node& n, const std::string& field,
                     kinematics::ArmKinematicsConfig& out);

// arm.jaw (of mapping `arm`) into c.jaw, after c's kinematics and axes are
// read: required with a jaw axis, refused without one.
//   jaw:
//     closed: 0.05          # the grip position, the jaw axis' unit (its travel)
//     open: 0.6             # where open_at_end moves it
//     speed: 0.5            # ramp speed, unit per second (> 0)
//     tolerance: 0.002      # reached within this (> 0)
//     close_timeout_s: 5    # the close (and the open) must finish within (0, 600]
//     open_at_end: false    # open at a clean end of the run (never after a fault)
// Throws ConfigError naming the field (closed/open outside arm.axes[i]'s travel).
void read_jaw(const YamlReader& r, const YAML::Node& arm, hal_can::CanArmConfig& c);

}  // namespace tissueq::system::detail
