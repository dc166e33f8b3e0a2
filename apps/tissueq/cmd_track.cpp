// `tissueq track --input (DIR|FILE|/dev/videoN) [--scene F] --out DIR`: runs the
// TTP tracker over recorded or live video and writes DIR/track.csv (one row per
// frame), DIR/overlay/frame_NNNNNN.png (circles, ids, invalid reasons) and
// DIR/summary.json, as one transaction (apps::OutputDir: staged, summary.json
// renamed in last). The scene file, when given, supplies camera.resolution, the
// TTPs' initial positions (their projections at rest) and an optional `vision:`
// block (docs/vision.md) with the tracker's settings (system::load_scene_tracker).
// A video file that ends before its container's frame count is "truncated": the
// frames read are written, and the exit is 1.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "option_checks.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/output_dir.hpp"
#include "tissueq/apps/png.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/hal/video/image_sequence_camera.hpp"
#include "tissueq/hal/video/open_video_source.hpp"
#include "tissueq/hal/video/video_capture_camera.hpp"
#include "tissueq/system/scene_tracker.hpp"
#include "tissueq/vision/ttp_tracker.hpp"

namespace tissueq::cli {

namespace {

namespace fs = std::filesystem;
using vision::TrackerConfig;

struct TrackOptions {
  std::string input;
  std::string scene;
  std::string out;
  long max_frames = 0;
  int max_failures = 100;
  bool no_overlay = false;
};

void draw_overlay(const hal::FrameBuffer& fb, const rt::Observation& o, const vision::TtpTracker& t,
                  cv::Mat& bgr) {
  const cv::Mat rgb(fb.height, fb.width, CV_8UC3, fb.data);
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  for (int r = 0; r < t.search_rect_count(); ++r) {
    const auto& s = t.search_rects()[r];
    cv::rectangle(bgr, cv::Rect(s.x, s.y, s.width, s.height), cv::Scalar(255, 200, 0), 1);
  }
  for (unsigned i = 0; i < 2; ++i) {
    const rt::TtpObservation& p = o.ttp[i];
    const cv::Scalar colour = p.valid ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255);
    const double radius = p.area_px > 0 ? std::sqrt(p.area_px / CV_PI) : 8.0;
    const cv::Point c(static_cast<int>(std::lround(p.u * 16)),
                      static_cast<int>(std::lround(p.v * 16)));
    cv::circle(bgr, c, static_cast<int>(std::lround((radius + 3) * 16)), colour, 1, cv::LINE_AA, 4);
    cv::drawMarker(
        bgr, cv::Point(static_cast<int>(std::lround(p.u)), static_cast<int>(std::lround(p.v))),
        colour, cv::MARKER_CROSS, 6, 1);
    std::string label = std::to_string(i + 1);
    if (!p.valid) label += std::string(" ") + rt::to_string(p.why);
    cv::putText(bgr, label,
                cv::Point(static_cast<int>(p.u + radius + 5), static_cast<int>(p.v - radius)),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
  }
}

// The video source named by --input; with a scene, its frames must have the
// scene's camera.resolution.
hal::video::OpenedSource open_source(const TrackOptions& o, const TrackerConfig& cfg) {
  hal::video::OpenedSource src = hal::video::open_video_source(o.input);
  if (!src.camera) throw std::runtime_error(src.error);
  const hal::Camera& cam = *src.camera;
  if (cfg.width > 0 && (cam.width() != cfg.width || cam.height() != cfg.height)) {
    throw std::runtime_error(o.input + ": frames are " + std::to_string(cam.width()) + "x" +
                             std::to_string(cam.height()) + ", the scene's camera.resolution is " +
                             std::to_string(cfg.width) + "x" + std::to_string(cfg.height));
  }
  return src;
}

struct TrackCounts {
  long frames = 0, refused = 0, camera_failures = 0;
  long valid[2] = {0, 0};
  std::string end_reason = "end of stream";
  bool truncated = false;  // a file ended before its container's frame count
};

// One track.csv row (after the frame number); counts the frame's valid TTPs.
void append_row(std::ostringstream& csv, const rt::Observation& obs, TrackCounts& n) {
  csv << n.frames;
  for (unsigned i = 0; i < 2; ++i) {
    const auto& p = obs.ttp[i];
    char row[128];
    std::snprintf(row, sizeof row, ",%.3f,%.3f,%d,%s", p.u, p.v, p.valid ? 1 : 0,
                  rt::to_string(p.why));
    csv << row;
    if (p.valid) ++n.valid[i];
  }
  csv << ',' << obs.frame_stamp_ns << ',' << rt::to_string(obs.frame_error) << '\n';
}

// overlay/frame_NNNNNN.png of one tracked frame (overlay and png: reused buffers).
void write_overlay(const fs::path& out, long frame, const hal::FrameBuffer& fb,
                   const rt::Observation& obs, const vision::TtpTracker& tracker, cv::Mat& overlay,
                   std::vector<std::uint8_t>& png) {
  draw_overlay(fb, obs, tracker, overlay);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06ld.png", frame);
  std::string why;
  if (!apps::encode_png(overlay, png, &why))
    throw std::runtime_error(std::string("overlay: cannot encode ") + name + ": " + why);
  apps::write_file_atomic(out / "overlay" / name,
                          std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

// Grabs and tracks frames until the stream ends, --max-frames or
// --max-failures grabs fail in a row; one csv row (and overlay) per frame.
TrackCounts track_frames(const TrackOptions& o, hal::Camera& cam, vision::TtpTracker& tracker,
                         const fs::path& out, std::ostringstream& csv) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(cam.width()) *
                                   static_cast<std::size_t>(cam.height()) * 3U);
  std::uint64_t total = 0;
  if (auto* seq = dynamic_cast<hal::video::ImageSequenceCamera*>(&cam)) total = seq->size();
  apps::ProgressBar bar("track", total);
  TrackCounts n;
  long consecutive = 0;
  cv::Mat overlay;
  std::vector<std::uint8_t> png;
  while (o.max_frames == 0 || n.frames < o.max_frames) {
    hal::FrameBuffer fb;
    fb.data = pixels.data();
    fb.capacity = pixels.size();
    hal::FrameInfo info;
    const rt::Status g = cam.grab(fb, info);
    if (g.reason == rt::Reason::kEndOfStream) {
      const auto* file = dynamic_cast<const hal::video::VideoCaptureCamera*>(&cam);
      if (file != nullptr && file->truncated()) {
        n.truncated = true;
        n.end_reason = file->last_error();
      }
      break;
    }
    if (!g.is_ok()) {
      ++n.camera_failures;
      std::fprintf(stderr, "tissueq: warning: %s: frame %ld: %s\n", o.input.c_str(), n.frames + 1,
                   rt::to_string(g.reason));
      if (++consecutive >= o.max_failures) {
        n.end_reason = "camera stopped delivering (" + std::to_string(consecutive) + " failures)";
        break;
      }
      continue;
    }
    consecutive = 0;
    rt::Observation obs;
    const rt::Status t = tracker.track(fb, info, obs);
    if (!t.is_ok()) {
      ++n.refused;
      std::fprintf(stderr, "tissueq: warning: %s: %s\n", o.input.c_str(), tracker.last_error());
    }
    ++n.frames;
    append_row(csv, obs, n);
    if (!o.no_overlay && t.is_ok()) write_overlay(out, n.frames, fb, obs, tracker, overlay, png);
    bar.update(static_cast<std::uint64_t>(n.frames));
  }
  bar.finish();
  return n;
}

int run_track(const TrackOptions& o) {
  if (o.out.empty()) throw UsageError("--out: required");
  const TrackerConfig cfg = o.scene.empty() ? TrackerConfig{} : system::load_scene_tracker(o.scene);
  const hal::video::OpenedSource src = open_source(o, cfg);
  hal::Camera& cam = *src.camera;
  apps::OutputDir od(o.out, {"summary.json", "track.csv", "overlay"});
  const fs::path out = od.staging_dir();
  if (!o.no_overlay) apps::ensure_dir(out / "overlay");

  vision::TtpTracker tracker(cfg);
  std::ostringstream csv;
  csv << "frame,ttp1_u,ttp1_v,ttp1_valid,ttp1_why,ttp2_u,ttp2_v,ttp2_valid,ttp2_why,stamp_ns,"
         "frame_error\n";
  TrackCounts n;
  try {
    n = track_frames(o, cam, tracker, out, csv);
    apps::write_file_atomic(od.staged("track.csv"), csv.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(od.outside(e.what()));  // name D/..., not the staging folder
  }
  const long frames = n.frames;
  const nlohmann::json j = {
      {"input", o.input},
      {"kind", src.kind},
      {"width", cam.width()},
      {"height", cam.height()},
      {"frames", frames},
      {"frames_refused", n.refused},
      {"camera_failures", n.camera_failures},
      {"ttp1_valid_fraction", frames ? static_cast<double>(n.valid[0]) / frames : 0.0},
      {"ttp2_valid_fraction", frames ? static_cast<double>(n.valid[1]) / frames : 0.0},
      {"ended", n.end_reason},
  };
  const std::string text = j.dump(2) + "\n";
  try {
    apps::write_file_atomic(od.staged("summary.json"), text);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(od.outside(e.what()));
  }
  od.commit();
  std::cout << text;
  if (n.truncated)
    throw std::runtime_error(o.input + ": " + n.end_reason + " (the " + std::to_string(frames) +
                             " frames read are in " + o.out + ")");
  return frames > 0 ? 0 : 1;
}

}  // namespace

void register_track(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* sub =
      root.add_subcommand("track", "Track the TTPs in a video, a PNG folder or a camera");
  sub->add_option("--input", o->input, "folder of PNGs, video file or /dev/videoN")->required();
  sub->add_option("--scene", o->scene, "scene YAML (camera.resolution, vision: settings)");
  sub->add_option("--out", o->out, "output folder (track.csv, overlay/, summary.json)")->required();
  sub->add_option("--max-frames", o->max_frames, "stop after this many frames (0: all)")
      ->check(integer_in(0, std::numeric_limits<std::int32_t>::max()))
      ->capture_default_str();
  sub->add_option("--max-failures", o->max_failures,
                  "give up after this many failed grabs in a row")
      ->check(integer_in(1, 1000000))
      ->capture_default_str();
  sub->add_flag("--no-overlay", o->no_overlay, "do not write overlay frames");
  reg.add(sub, [o] { return run_track(*o); });
}

}  // namespace tissueq::cli
