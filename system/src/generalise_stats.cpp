// The generalisation benchmark's statistics: the exact binomial interval,
// the camera's obliquity, success per bin, medians.
#include <algorithm>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>

#include "tissueq/system/generalise.hpp"

namespace tissueq::system {

Interval clopper_pearson(std::size_t successes, std::size_t n, double confidence) noexcept {
  if (n == 0 || successes > n || !(confidence > 0.0 && confidence < 1.0)) return {};
  const double alpha = 1.0 - confidence;
  const auto k = static_cast<double>(successes);
  const auto m = static_cast<double>(n);
  Interval ci;
  try {
    // lo = B^-1(alpha/2; k, n-k+1), hi = B^-1(1-alpha/2; k+1, n-k).
    ci.lo = successes == 0 ? 0.0 : boost::math::ibeta_inv(k, m - k + 1.0, alpha / 2.0);
    ci.hi = successes == n ? 1.0 : boost::math::ibeta_inv(k + 1.0, m - k, 1.0 - alpha / 2.0);
  } catch (const std::exception&) {
    return {};  // not reached for valid k, n (Boost's policy throws on domain errors)
  }
  return ci;
}

double camera_obliquity_deg(const sim::CameraSpec& c) noexcept {
  const double dx = c.look_at_m[0] - c.position_m[0];
  const double dy = c.look_at_m[1] - c.position_m[1];
  const double dz = c.look_at_m[2] - c.position_m[2];
  const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(len > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  // The angle between the view direction and -normal (looking down at z = 0).
  const double cosine = std::clamp(-dz / len, -1.0, 1.0);
  return std::acos(cosine) * 180.0 / M_PI;
}

std::vector<double> bin_edges(double lo, double hi, double width) {
  std::vector<double> e{lo};
  if (!(width > 0.0)) return {lo, std::max(lo, hi)};
  for (int i = 1;; ++i) {
    const double x = lo + width * i;
    e.push_back(x);
    if (x >= hi) break;
  }
  return e;
}

std::vector<SuccessBin> bin_success(const std::vector<double>& x, const std::vector<bool>& success,
                                    const std::vector<double>& edges) {
  std::vector<SuccessBin> bins;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    SuccessBin b;
    b.lo = edges[i];
    b.hi = edges[i + 1];
    bins.push_back(b);
  }
  for (std::size_t j = 0; j < x.size() && j < success.size(); ++j) {
    if (std::isnan(x[j]) || bins.empty()) continue;
    for (std::size_t i = 0; i < bins.size(); ++i) {
      const bool last = i + 1 == bins.size();
      if (x[j] >= bins[i].lo && (x[j] < bins[i].hi || (last && x[j] == bins[i].hi))) {
        ++bins[i].n;
        if (success[j]) ++bins[i].successes;
        break;
      }
    }
  }
  for (SuccessBin& b : bins) b.ci = clopper_pearson(b.successes, b.n);
  return bins;
}

std::optional<double> median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 == 1 ? v[h] : (v[h - 1] + v[h]) / 2.0;
}

}  // namespace tissueq::system
