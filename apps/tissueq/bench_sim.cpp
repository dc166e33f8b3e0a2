// `tissueq bench sim`: the plant's cost. For 25x25x1, 50x50x1 and 100x100x1
// sheets: microseconds per 1 ms step and the real-time factor (1 ms / step
// time), and milliseconds per 640x480 OSMesa frame, whole and as two 100x100
// regions around the TTPs (training's region-of-interest frames); each figure
// the median of --rounds timed runs on one thread.
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "commands.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::cli {

namespace {

struct BenchSimOptions {
  int rounds = 7;
  double step_seconds = 0.3;  // wall time of each timed run of steps (about)
  int frames = 60;            // frames per timed run of renders
  std::string scene;          // optional: tissue/camera parameters from this scene
  std::string json;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

using Clock = std::chrono::steady_clock;
// CPU time of this thread / of the whole process (llvmpipe renders on worker
// threads): beside the wall time, it shows the cost on a machine shared with
// other jobs, where the wall time includes waiting for a core.
double cpu_s(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Graspers circling 3 mm around home: the sheet is always deforming.
void move_graspers(sim::Tissue& t, int step) {
  const double a = 2 * M_PI * step / 2000.0;
  t.set_grasper_positions(
      {{{t.grasper_home(0).x + 0.003 * std::cos(a), t.grasper_home(0).y + 0.003 * std::sin(a)},
        {t.grasper_home(1).x - 0.003 * std::cos(a), t.grasper_home(1).y + 0.003 * std::sin(a)}}});
}

// The reference the SoA kernels are measured against: the textbook
// array-of-structs loop over an explicit link list (double precision, index
// pairs), same links, same integrator, same jaws (TGP node only).
class AosReference {
 public:
  explicit AosReference(const sim::Scene& s) : nx_(s.tissue.nodes[0]), ny_(s.tissue.nodes[1]) {
    const double h = s.tissue.spacing_m;
    nodes_.resize(static_cast<std::size_t>(nx_ * ny_));
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        Node& n = nodes_[static_cast<std::size_t>(i + nx_ * j)];
        n.x = i * h;
        n.y = j * h;
        n.fixed = i == 0 || j == 0 || i == nx_ - 1 || j == ny_ - 1;
      }
    const struct {
      int di, dj;
      double k;
    } fam[] = {
        {1, 0, s.tissue.stiffness_n_per_m},         {0, 1, s.tissue.stiffness_n_per_m},
        {1, 1, s.tissue.shear_stiffness_n_per_m},   {1, -1, s.tissue.shear_stiffness_n_per_m},
        {2, 0, s.tissue.bending_stiffness_n_per_m}, {0, 2, s.tissue.bending_stiffness_n_per_m}};
    for (const auto& f : fam)
      for (int j = 0; j < ny_; ++j)
        for (int i = 0; i < nx_; ++i) {
          const int i2 = i + f.di, j2 = j + f.dj;
          if (i2 < 0 || j2 < 0 || i2 >= nx_ || j2 >= ny_) continue;
          links_.push_back({i + nx_ * j, i2 + nx_ * j2, f.k, h * std::hypot(f.di, f.dj)});
        }
    for (int g = 0; g < 2; ++g) {
      grasp_[g] = s.graspers[static_cast<std::size_t>(g)].node[0] +
                  nx_ * s.graspers[static_cast<std::size_t>(g)].node[1];
      kg_[g] = s.graspers[static_cast<std::size_t>(g)].spring_n_per_m;
    }
    m_ = s.tissue.node_mass_kg;
    c_ = s.tissue.damping;
    dt_ = s.tissue.time_step_s;
  }
  void step(const std::array<hal::Vec2, 2>& g) {
    for (Node& n : nodes_) n.fx = n.fy = n.fz = 0;
    for (const Link& l : links_) {
      Node& a = nodes_[static_cast<std::size_t>(l.a)];
      Node& b = nodes_[static_cast<std::size_t>(l.b)];
      const double ex = b.x - a.x, ey = b.y - a.y, ez = b.z - a.z;
      const double len = std::sqrt(ex * ex + ey * ey + ez * ez);
      const double f = l.k * (len - l.rest) / len;
      a.fx += f * ex, a.fy += f * ey, a.fz += f * ez;
      b.fx -= f * ex, b.fy -= f * ey, b.fz -= f * ez;
    }
    for (int i = 0; i < 2; ++i) {
      Node& n = nodes_[static_cast<std::size_t>(grasp_[i])];
      n.fx += kg_[i] * (g[static_cast<std::size_t>(i)].x - n.x);
      n.fy += kg_[i] * (g[static_cast<std::size_t>(i)].y - n.y);
      n.fz += kg_[i] * (-n.z);
    }
    for (Node& n : nodes_) {
      if (n.fixed) continue;
      n.vx += dt_ * (n.fx / m_ - c_ * n.vx);
      n.vy += dt_ * (n.fy / m_ - c_ * n.vy);
      n.vz += dt_ * (n.fz / m_ - c_ * n.vz);
      n.x += dt_ * n.vx, n.y += dt_ * n.vy, n.z += dt_ * n.vz;
    }
  }
  double sink() const { return nodes_[nodes_.size() / 2].x; }

 private:
  struct Node {
    double x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, fx = 0, fy = 0, fz = 0;
    bool fixed = false;
  };
  struct Link {
    int a, b;
    double k, rest;
  };
  int nx_, ny_;
  std::vector<Node> nodes_;
  std::vector<Link> links_;
  int grasp_[2] = {0, 0};
  double kg_[2] = {0, 0};
  double m_ = 0, c_ = 0, dt_ = 0;
};

// The base scene on an n x n x 1 grid: same sheet layout scaled to the grid,
// grasped and marked nodes at the same fractions of the sheet, camera
// unchanged (spacing shrinks with n).
sim::Scene scaled_scene(const sim::Scene& base, int n) {
  sim::Scene s = base;
  s.tissue.nodes = {n, n, 1};
  const double scale = (base.tissue.nodes[0] - 1.0) / (n - 1.0);
  s.tissue.spacing_m = base.tissue.spacing_m * scale;
  auto at = [&](int i) { return static_cast<int>(std::lround(i / scale)); };
  for (auto& g : s.graspers) g.node = {at(g.node[0]), at(g.node[1])};
  for (auto& t : s.targets) t.node = {at(t.node[0]), at(t.node[1])};
  return s;
}

// Steps per timed run: calibrated to about o.step_seconds of wall time.
int calibrate_steps(sim::Tissue& tissue, const BenchSimOptions& o) {
  int steps = 200;
  for (;;) {
    const auto t0 = Clock::now();
    for (int i = 0; i < steps; ++i) {
      move_graspers(tissue, i);
      tissue.step();
    }
    if (seconds_since(t0) > 0.05 || steps > (1 << 24)) {
      return std::max(200,
                      static_cast<int>(steps * o.step_seconds / std::max(1e-6, seconds_since(t0))));
    }
    steps *= 4;
  }
}

struct StepTimes {
  std::vector<double> us, cpu_us;  // per step, one entry per round: wall and thread CPU
};

// o.rounds timed runs of `steps` plant steps with the graspers circling.
StepTimes time_steps(sim::Tissue& tissue, int steps, const BenchSimOptions& o) {
  StepTimes t;
  for (int r = 0; r < o.rounds; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_s(CLOCK_THREAD_CPUTIME_ID);
    for (int i = 0; i < steps; ++i) {
      move_graspers(tissue, i);
      tissue.step();
    }
    t.us.push_back(seconds_since(t0) * 1e6 / steps);
    t.cpu_us.push_back((cpu_s(CLOCK_THREAD_CPUTIME_ID) - c0) * 1e6 / steps);
  }
  return t;
}

// The same runs of the array-of-structs reference on scene s.
StepTimes time_reference(const sim::Scene& s, sim::Tissue& tissue, int steps,
                         const BenchSimOptions& o) {
  AosReference ref(s);
  StepTimes t;
  for (int r = 0; r < o.rounds; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_s(CLOCK_THREAD_CPUTIME_ID);
    for (int i = 0; i < steps; ++i) {
      move_graspers(tissue, i);  // the same grasper path, read back from the plant
      ref.step(tissue.grasper_positions());
    }
    t.us.push_back(seconds_since(t0) * 1e6 / steps);
    t.cpu_us.push_back((cpu_s(CLOCK_THREAD_CPUTIME_ID) - c0) * 1e6 / steps);
  }
  if (!std::isfinite(ref.sink())) throw std::runtime_error("bench sim: the reference blew up");
  return t;
}

struct RenderTimes {
  std::array<double, 2> whole, roi;  // median wall and process CPU ms per frame
};

// Whole frames and region-of-interest frames of scene s.
RenderTimes time_renders(const sim::Scene& s, sim::Tissue& tissue, const BenchSimOptions& o) {
  sim::Renderer renderer(s);
  if (!renderer.ok()) throw std::runtime_error("bench sim: cannot create an OSMesa context");
  std::vector<std::uint8_t> px(
      static_cast<std::size_t>(s.camera.resolution[0] * s.camera.resolution[1] * 3));
  hal::FrameBuffer frame{px.data(), 0, 0, px.size()};
  (void)renderer.render(tissue, frame);  // first frame: Mesa's set-up
  // Per frame: one plant step, then a render with the options `frame_options`
  // gives; the medians over rounds of wall and process CPU milliseconds.
  auto time_frames = [&](auto frame_options) {
    std::vector<double> ms, cpu_ms;
    for (int r = 0; r < o.rounds; ++r) {
      const auto t0 = Clock::now();
      const double c0 = cpu_s(CLOCK_PROCESS_CPUTIME_ID);
      for (int f = 0; f < o.frames; ++f) {
        tissue.step();
        if (!renderer.render(tissue, frame, frame_options()).is_ok())
          throw std::runtime_error("bench sim: render failed");
      }
      ms.push_back(seconds_since(t0) * 1e3 / o.frames);
      cpu_ms.push_back((cpu_s(CLOCK_PROCESS_CPUTIME_ID) - c0) * 1e3 / o.frames);
    }
    return std::array<double, 2>{median(ms), median(cpu_ms)};
  };
  RenderTimes t;
  t.whole = time_frames([] { return sim::RenderOptions{}; });
  // Region-of-interest frames, as training renders them: two 100 x 100
  // windows centred on the TTPs (the tracker's gates are about this size).
  t.roi = time_frames([&] {
    sim::RenderOptions opt;
    opt.region_count = rt::kTtps;
    for (int k = 0; k < rt::kTtps; ++k) {
      const sim::Pixel c = renderer.ttp_pixel(tissue, k);
      opt.regions[static_cast<std::size_t>(k)] = {static_cast<int>(std::lround(c.u)) - 50,
                                                  static_cast<int>(std::lround(c.v)) - 50, 100,
                                                  100};
    }
    return opt;
  });
  return t;
}

nlohmann::json bench_grid(const sim::Scene& base, int n, const BenchSimOptions& o) {
  const sim::Scene s = scaled_scene(base, n);
  sim::Tissue tissue(s);
  const int steps = calibrate_steps(tissue, o);
  const StepTimes st = time_steps(tissue, steps, o);
  if (!tissue.finite()) throw std::runtime_error("bench sim: the plant blew up (NaN)");
  const StepTimes ref = time_reference(s, tissue, steps, o);
  const RenderTimes rt = time_renders(s, tissue, o);
  const double step_us = median(st.us);
  return {{"nodes", {n, n, 1}},
          {"links", tissue.link_count()},
          {"steps_per_run", steps},
          {"step_us", step_us},
          {"step_us_min", *std::min_element(st.us.begin(), st.us.end())},
          {"realtime_factor", 1e6 * s.tissue.time_step_s / step_us},
          {"step_cpu_us", median(st.cpu_us)},
          {"realtime_factor_cpu", 1e6 * s.tissue.time_step_s / median(st.cpu_us)},
          {"aos_reference_step_us", median(ref.us)},
          {"aos_reference_step_cpu_us", median(ref.cpu_us)},
          {"speedup_over_aos", median(ref.us) / step_us},
          {"ns_per_node_step", 1e3 * step_us / (n * n)},
          {"render_ms", rt.whole[0]},
          {"render_cpu_ms", rt.whole[1]},
          {"render_roi_ms", rt.roi[0]},
          {"render_roi_cpu_ms", rt.roi[1]},
          {"resolution", {s.camera.resolution[0], s.camera.resolution[1]}}};
}

int run_bench_sim(const BenchSimOptions& o) {
  if (o.rounds < 1 || o.rounds > 100) throw UsageError("--rounds: must be in [1, 100]");
  if (o.step_seconds <= 0 || o.step_seconds > 60)
    throw UsageError("--step-seconds: must be in (0, 60]");
  if (o.frames < 1 || o.frames > 10000) throw UsageError("--frames: must be in [1, 10000]");
  sim::Scene base = o.scene.empty() ? sim::default_scene() : system::load_scene(o.scene);
  if (o.scene.empty()) {  // the c1 material: soft sheet, stiffer grasper springs
    base.tissue.stiffness_n_per_m = 5;
    base.tissue.shear_stiffness_n_per_m = 5;
    base.tissue.bending_stiffness_n_per_m = 1;
    base.tissue.damping = 20;
    for (auto& g : base.graspers) g.spring_n_per_m = 60;
  }
  nlohmann::json grids = nlohmann::json::array();
  apps::ProgressBar bar("bench sim", 3);
  int done = 0;
  for (int n : {25, 50, 100}) {
    grids.push_back(bench_grid(base, n, o));
    bar.update(static_cast<std::uint64_t>(++done), std::to_string(n) + "x" + std::to_string(n));
  }
  bar.finish();
  nlohmann::json j = {{"bench", "sim"},
                      {"rounds", o.rounds},
                      {"time_step_s", base.tissue.time_step_s},
                      {"substeps", base.tissue.substeps},
                      {"threads", 1},
                      {"grids", grids}};
  const std::string text = j.dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
  return 0;
}

}  // namespace

void register_bench_sim(CLI::App& bench, Registry& reg) {
  auto o = std::make_shared<BenchSimOptions>();
  CLI::App* sub =
      bench.add_subcommand("sim", "Plant step time, real-time factor and render time per frame");
  sub->add_option("--rounds", o->rounds, "timed runs per figure (median reported)")
      ->capture_default_str();
  sub->add_option("--step-seconds", o->step_seconds, "wall time of each run of steps")
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "frames per run of renders")->capture_default_str();
  sub->add_option("--scene", o->scene, "take the tissue, graspers and camera from this scene");
  sub->add_option("--json", o->json, "also write the figures to this file");
  reg.add(sub, [o] { return run_bench_sim(*o); });
}

}  // namespace tissueq::cli
