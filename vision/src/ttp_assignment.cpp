#include "tissueq/vision/ttp_assignment.hpp"

#include <algorithm>
#include <cmath>

namespace tissueq::vision {

namespace {

double dist2(double au, double av, double bu, double bv) noexcept {
  const double du = au - bu;
  const double dv = av - bv;
  return du * du + dv * dv;
}

bool outside(double u, double v, int width, int height) noexcept {
  return u < 0.0 || v < 0.0 || u > width - 1.0 || v > height - 1.0;
}

}  // namespace

TtpAssigner::TtpAssigner(const AssignmentConfig& cfg) noexcept : cfg_(cfg) {
  reset();
}

void TtpAssigner::reset() noexcept {
  track_ = {};
  if (cfg_.has_initial) {
    for (unsigned i = 0; i < 2; ++i) {
      track_[i].initialised = true;
      track_[i].u = cfg_.initial_px[i].u;
      track_[i].v = cfg_.initial_px[i].v;
      track_[i].usual_area_px = cfg_.expected_area_px;
    }
  }
}

std::array<double, 2> TtpAssigner::predicted(int i) const noexcept {
  const TtpTrack& t = track_[static_cast<unsigned>(i)];
  const int k = std::min(t.frames_invalid + 1, std::max(cfg_.max_coast_frames, 1));
  return {t.u + t.vel_u * k, t.v + t.vel_v * k};
}

double TtpAssigner::gate(int i) const noexcept {
  const TtpTrack& t = track_[static_cast<unsigned>(i)];
  // Until a TTP has been seen once, its initial position is only a guess.
  if (t.usual_area_px <= 0.0 || (cfg_.has_initial && t.radius_px == 0.0)) {
    return std::max(cfg_.initial_gate_px, cfg_.gate_px);
  }
  return std::min(cfg_.gate_px + cfg_.gate_growth_px * t.frames_invalid,
                  std::max(cfg_.max_gate_px, cfg_.gate_px));
}

void TtpAssigner::no_frame(rt::Observation& out) const noexcept {
  for (int i = 0; i < rt::kTtps; ++i) {
    const auto p = predicted(i);
    rt::TtpObservation& o = out.ttp[static_cast<unsigned>(i)];
    o = {};
    o.u = p[0];
    o.v = p[1];
    o.why = rt::TtpInvalid::kNoFrame;
  }
}

// First-frame rule without initial positions: the two largest blobs, TTP 1 the
// one further left (smaller u; smaller v on a tie).
bool TtpAssigner::initialise(const Blob* blobs, int n, rt::Observation& out) noexcept {
  int first = -1;
  int second = -1;
  for (int j = 0; j < n; ++j) {
    if (blobs[j].area_px < cfg_.min_blob_area_px) continue;
    if (first < 0 || blobs[j].area_px > blobs[first].area_px) {
      second = first;
      first = j;
    } else if (second < 0 || blobs[j].area_px > blobs[second].area_px) {
      second = j;
    }
  }
  if (second < 0) {
    for (auto& o : out.ttp) {
      o = {};
      o.why = rt::TtpInvalid::kMissing;
    }
    return false;
  }
  const Blob& a = blobs[first];
  const Blob& b = blobs[second];
  const bool a_left = a.u < b.u || (a.u == b.u && a.v <= b.v);
  const Blob* order[2] = {a_left ? &a : &b, a_left ? &b : &a};
  for (unsigned i = 0; i < 2; ++i) {
    track_[i] = {};
    track_[i].initialised = true;
    track_[i].u = order[i]->u;
    track_[i].v = order[i]->v;
    track_[i].usual_area_px =
        cfg_.expected_area_px > 0.0 ? cfg_.expected_area_px : order[i]->area_px;
  }
  return true;
}

void TtpAssigner::update(const Blob* blobs, int n, int width, int height,
                         rt::Observation& out) noexcept {
  n = std::clamp(n, 0, kMaxBlobs);
  if (!tracking() && !initialise(blobs, n, out)) return;

  std::array<std::array<double, 2>, 2> pred{predicted(0), predicted(1)};
  const std::array<double, 2> g{gate(0), gate(1)};
  // Squared distance of blob j to TTP i's prediction, or -1 outside the gate.
  std::array<std::array<double, kMaxBlobs>, 2> d{};
  for (unsigned i = 0; i < 2; ++i) {
    for (int j = 0; j < n; ++j) {
      const Blob& b = blobs[j];
      const double dd = dist2(b.u, b.v, pred[i][0], pred[i][1]);
      const bool usable = b.area_px >= cfg_.min_blob_area_px && dd <= g[i] * g[i];
      d[i][static_cast<unsigned>(j)] = usable ? dd : -1.0;
    }
  }

  // One blob in both gates that is as large as both TTPs together, or that
  // covers both predicted positions (the discs lie on top of each other): merged.
  const double both_area = track_[0].usual_area_px + track_[1].usual_area_px;
  for (int j = 0; j < n; ++j) {
    const auto uj = static_cast<unsigned>(j);
    if (d[0][uj] < 0.0 || d[1][uj] < 0.0) continue;
    const double r2 = blobs[j].radius_px * blobs[j].radius_px;
    const bool covers_both = d[0][uj] <= r2 && d[1][uj] <= r2;
    const bool large = both_area > 0.0 && blobs[j].area_px >= cfg_.merge_area_fraction * both_area;
    if (covers_both || large) {
      for (int i = 0; i < 2; ++i)
        finish(i, &blobs[j], rt::TtpInvalid::kMerged, out.ttp[static_cast<unsigned>(i)]);
      return;
    }
  }

  // Joint assignment: least total squared distance; "none" costs the gate squared.
  int best0 = -1;
  int best1 = -1;
  double best_cost = g[0] * g[0] + g[1] * g[1];
  for (int a = -1; a < n; ++a) {
    const double c0 = a < 0 ? g[0] * g[0] : d[0][static_cast<unsigned>(a)];
    if (c0 < 0.0) continue;
    for (int b = -1; b < n; ++b) {
      if (b >= 0 && b == a) continue;
      const double c1 = b < 0 ? g[1] * g[1] : d[1][static_cast<unsigned>(b)];
      if (c1 < 0.0) continue;
      if (c0 + c1 < best_cost) {
        best_cost = c0 + c1;
        best0 = a;
        best1 = b;
      }
    }
  }
  const int chosen[2] = {best0, best1};
  for (int i = 0; i < 2; ++i) {
    const auto ui = static_cast<unsigned>(i);
    rt::TtpObservation& o = out.ttp[ui];
    if (chosen[i] < 0) {
      const bool gone = outside(pred[ui][0], pred[ui][1], width, height);
      finish(i, nullptr, gone ? rt::TtpInvalid::kOutsideImage : rt::TtpInvalid::kMissing, o);
      continue;
    }
    const Blob& b = blobs[chosen[i]];
    rt::TtpInvalid why = rt::TtpInvalid::kNone;
    if (b.touches_border) {
      why = rt::TtpInvalid::kOutsideImage;
    } else if ((track_[ui].usual_fill > 0.0 &&
                b.fill < cfg_.min_fill_fraction * track_[ui].usual_fill) ||
               (track_[ui].usual_area_px > 0.0 &&
                b.area_px < cfg_.min_area_fraction * track_[ui].usual_area_px)) {
      why = rt::TtpInvalid::kTooSmall;
    }
    finish(i, &b, why, o);
  }
}

// Writes TTP i's observation and moves its track: a valid blob becomes the new
// position (velocity and usual area follow); an invalid one leaves the track
// coasting on its prediction, since a covered or cut blob's centre is biased.
void TtpAssigner::finish(int i, const Blob* blob, rt::TtpInvalid why,
                         rt::TtpObservation& o) noexcept {
  TtpTrack& t = track_[static_cast<unsigned>(i)];
  const auto p = predicted(i);
  o = {};
  o.why = why;
  o.valid = why == rt::TtpInvalid::kNone;
  o.u = blob != nullptr && why != rt::TtpInvalid::kMerged ? blob->u : p[0];
  o.v = blob != nullptr && why != rt::TtpInvalid::kMerged ? blob->v : p[1];
  o.area_px = blob != nullptr ? blob->area_px : 0.0;
  if (!o.valid) {
    ++t.frames_invalid;
    // A blob that fails only the area or fill test while no occluder runs along
    // its outline is a TTP whose look has changed (the tissue stretched, the
    // view turned), not one being covered: let the usual values follow, so
    // that it becomes valid again instead of staying invalid for ever. Next to
    // a grasper the usual values stay put, so a slow cover cannot teach them.
    if (blob != nullptr && why == rt::TtpInvalid::kTooSmall &&
        blob->occluded_outline <= cfg_.max_occluded_outline) {
      learn_look(t, *blob);
    }
    return;
  }
  const double frames = t.frames_invalid + 1.0;
  if (t.radius_px > 0.0) {  // a previous valid position exists: velocity is defined
    const double a = cfg_.velocity_smoothing;
    t.vel_u += a * ((blob->u - t.u) / frames - t.vel_u);
    t.vel_v += a * ((blob->v - t.v) / frames - t.vel_v);
  }
  t.u = blob->u;
  t.v = blob->v;
  t.radius_px = std::max(blob->radius_px, 1e-6);
  learn_look(t, *blob);
  t.frames_invalid = 0;
}

void TtpAssigner::learn_look(TtpTrack& t, const Blob& b) const noexcept {
  const double a = cfg_.area_smoothing;
  t.usual_area_px =
      t.usual_area_px <= 0.0 ? b.area_px : t.usual_area_px + a * (b.area_px - t.usual_area_px);
  t.usual_fill = t.usual_fill <= 0.0 ? b.fill : t.usual_fill + a * (b.fill - t.usual_fill);
}

const char* validate(const TrackerConfig& c) noexcept {
  for (unsigned k = 0; k < 3; ++k) {
    const int top = k == 0 ? 180 : 256;
    if (c.hsv.low[k] < 0 || c.hsv.high[k] >= top || c.hsv.low[k] > c.hsv.high[k])
      return "hsv: each low must be <= high, H in [0,179], S and V in [0,255]";
    if (c.occluder.low[k] < 0 || c.occluder.high[k] >= top ||
        c.occluder.low[k] > c.occluder.high[k])
      return "occluder: each low must be <= high, H in [0,179], S and V in [0,255]";
  }
  if (c.blur_kernel < 1 || c.blur_kernel % 2 == 0 || c.blur_kernel > 31)
    return "blur_kernel: must be odd, in [1, 31]";
  if (!(c.blur_sigma >= 0.0) || c.blur_sigma > 20.0) return "blur_sigma: must be in [0, 20]";
  if (c.width < 0 || c.height < 0 || (c.width == 0) != (c.height == 0) || c.width > 16384 ||
      c.height > 16384)
    return "width/height: both 0 (first frame's) or both in [1, 16384]";
  const AssignmentConfig& a = c.assign;
  if (!(a.gate_px > 0.0) || !(a.max_gate_px >= a.gate_px) || !(a.gate_growth_px >= 0.0) ||
      !(a.initial_gate_px > 0.0))
    return "gate: gate_px > 0, gate_growth_px >= 0, max_gate_px >= gate_px, initial_gate_px > 0";
  if (!(a.min_blob_area_px >= 0.0)) return "min_blob_area_px: must be >= 0";
  if (!(a.min_area_fraction >= 0.0 && a.min_area_fraction <= 1.0))
    return "min_area_fraction: must be in [0, 1]";
  if (!(a.min_fill_fraction >= 0.0 && a.min_fill_fraction <= 1.0))
    return "min_fill_fraction: must be in [0, 1]";
  if (!(a.max_occluded_outline >= 0.0 && a.max_occluded_outline <= 1.0))
    return "max_occluded_outline: must be in [0, 1]";
  if (!(a.merge_area_fraction > 0.0)) return "merge_area_fraction: must be > 0";
  if (!(a.area_smoothing >= 0.0 && a.area_smoothing <= 1.0) ||
      !(a.velocity_smoothing >= 0.0 && a.velocity_smoothing <= 1.0))
    return "area_smoothing/velocity_smoothing: must be in [0, 1]";
  if (!(a.expected_area_px >= 0.0)) return "expected_area_px: must be >= 0";
  if (a.max_coast_frames < 0) return "max_coast_frames: must be >= 0";
  return nullptr;
}

}  // namespace tissueq::vision
