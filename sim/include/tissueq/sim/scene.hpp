#pragma once
// A scene: the tissue, the two graspers (TGPs), the two marked points (TTPs),
// the goal (IDPs), the camera and the learner's settings. Mirrors the scene
// YAML of DESIGN.md field for field; the names and units are a contract.
// Fields marked "added" are not in DESIGN.md and have defaults.
//
// Frames. The robot base frame is the tissue plane: metres, origin at the rest
// position of top-layer node (0, 0), x along node index i, y along index j, z up
// (out of the tissue, toward the camera). Node (i, j, k) rests at
// (i*spacing, j*spacing, -k*spacing): layer k = 0 is the visible top surface.
// Grasper positions (hal::ArmCommand) and the camera are in this frame.
#include <array>
#include <limits>
#include <string>

#include "tissueq/kinematics/arm_kinematics.hpp"
#include "tissueq/rt/task.hpp"

namespace tissueq::sim {

struct TissueSpec {
  std::array<int, 3> nodes{25, 25, 1};  // nx, ny, nz
  double spacing_m = 0.004;
  double node_mass_kg = 0.001;
  double stiffness_n_per_m = 40.0;  // structural (grid-edge) links
  double damping = 2.0;             // GEL's k_dpos: each node feels -damping*m*v, 1/s
  std::string fixed = "lateral";    // "lateral" (paper) or "none"
  // added: shear (cell diagonal) and bending (two apart) link stiffness;
  // a negative value in the file is refused, absent means "= stiffness_n_per_m".
  double shear_stiffness_n_per_m = 40.0;
  double bending_stiffness_n_per_m = 40.0;
  double gravity_m_per_s2 = 0.0;  // added: along -z; 0 = tissue lies on a support
  double time_step_s = 0.001;     // added: the plant's step (paper: 1 kHz)
  int substeps = 1;               // added: symplectic Euler substeps per step
};

struct GrasperSpec {
  std::array<int, 2> node{0, 0};  // grasped node (i, j) on the top layer (TGP)
  double spring_n_per_m = 5.0;    // spring from the grasper to the grasped node
  // added: the jaws hold the TGP (0) or the 3 x 3 nodes around it (1), the
  // spring shared equally among them (see tissue.hpp).
  int jaw_radius_nodes = 1;
  // added: the instrument's shaft, drawn from the jaw head up toward its entry
  // port: it leans shaft_lean_deg from vertical toward the robot-frame azimuth
  // shaft_azimuth_deg (0 = +x, 90 = +y). Only the picture depends on it (the
  // shaft hides what lies behind it); the physics sees the jaws alone. Absent
  // (NaN): grasper 1 leans to -x (180), grasper 2 to +x (0).
  double shaft_azimuth_deg = std::numeric_limits<double>::quiet_NaN();
  double shaft_lean_deg = 28.64788975654116;  // 0.5 rad
  // added (issue 16): the instrument enters through a port (port_m: its
  // remote centre of motion, robot base frame) instead: has_port. Then the
  // shaft is drawn through the port, and the arm is an RCM instrument (yaw,
  // pitch, insertion; kinematics/rcm.hpp) whose joints move the grasper:
  // its joint limits refuse (safety supervisor) what it cannot reach. Both
  // graspers have a port or neither; the shaft angles are then not given.
  bool has_port = false;
  kinematics::RcmInstrument instrument{};
};

// The azimuth grasper g's shaft is drawn toward (the default when unset).
double shaft_azimuth_deg(const GrasperSpec& spec, int g) noexcept;

struct Scene;
// The arm's kinematics the scene implies: cartesian without ports; with
// them rcm, each instrument's tip in the grasper plane (z = the tissue's top,
// 0, + workspace.grasper_height_m). Not real-time (a copy).
kinematics::ArmKinematicsConfig scene_kinematics(const Scene& s) noexcept;

struct TargetSpec {
  std::array<int, 2> node{0, 0};  // marked node (i, j) on the top layer (TTP)
  double radius_m = 0.002;        // green marker disc radius
};

struct DesiredSpec {
  bool from_offsets = true;  // true: from_grasper_offsets_m; false: pixels
  std::array<std::array<double, 2>, rt::kGraspers> from_grasper_offsets_m{};
  std::array<std::array<double, 2>, rt::kTtps> pixels{};  // (u, v)
  double settle_s = 1.5;  // added: time to settle after the ramp of the offsets
};

struct CameraSpec {
  std::array<double, 3> position_m{0.048, -0.06, 0.16};
  std::array<double, 3> look_at_m{0.048, 0.048, 0.0};
  std::array<double, 3> up{0.0, 0.0, 1.0};
  double fov_y_deg = 45.0;
  std::array<int, 2> resolution{640, 480};  // width, height
};

struct ActionSpec {
  double step_m = 0.001;
  double move_s = 0.05;
  double settle_s = 0.15;
};

// The largest training budget a scene, a run configuration or an option may
// ask for (a bound, not a tuned value: 10 x 200 is the paper's).
inline constexpr int kMaxEpisodes = 100000;
inline constexpr int kMaxActionsPerEpisode = 1000000;
// episodes x actions_per_episode: train keeps one decision record per action
// (train.csv, the checkpoint), about 100 bytes each, so 10 million is ~1 GB.
inline constexpr long long kMaxTrainingActions = 10000000;

struct TrainingSpec {
  int episodes = 10;
  int actions_per_episode = 200;
  double gamma = 0.9;
  double success_reward = 0.08;
};

// added: the box the graspers may move in (robot base frame, metres).
// Absent: the tissue's extent shrunk by one spacing.
struct WorkspaceSpec {
  std::array<double, 2> min_m{0.0, 0.0};
  std::array<double, 2> max_m{0.0, 0.0};
  double grasper_height_m = 0.002;   // added: height of the grasper plane above the tissue
  double grasper_radius_m = 0.0025;  // added: radius of the drawn instrument (jaw head, shaft)
};

struct Scene {
  std::string name;
  std::string source;  // file it came from ("" when built in code)
  TissueSpec tissue;
  std::array<GrasperSpec, rt::kGraspers> graspers{};
  std::array<TargetSpec, rt::kTtps> targets{};
  DesiredSpec desired;
  CameraSpec camera;
  ActionSpec actions;
  TrainingSpec training;
  WorkspaceSpec workspace;
};

// The DESIGN.md example scene (c1-like), for tests and as a template.
Scene default_scene();

}  // namespace tissueq::sim
