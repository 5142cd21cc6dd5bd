#include "algorithms/detection/magnitude_window.hpp"

#include "algorithms/core/conventions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace imubench::detection {

Descriptor magnitude_descriptor() {
  Descriptor d;
  for (std::int64_t w : {5, 150}) d.bench.push_back({"window=" + std::to_string(w), {{"window", w}}});
  return d;
}

namespace {

constexpr std::size_t kRestart = 4096;

// Running sums over one window; accelerations are accumulated as a - c (c = first sample) so that
// the variance term does not cancel against gravity.
struct WindowSums {
  Vec3 sd = Vec3::Zero();  // sum of (a - c)
  double sdd = 0.0;        // sum of |a - c|^2
  double samd = 0.0;       // sum of (|a| - g)^2
  double sww = 0.0;        // sum of |w|^2
};

}  // namespace

std::vector<double> magnitude_window_values(const DetectorSignals& s, const MagnitudeConfig& c) {
  const std::size_t len = s.size();
  if (len == 0) return {};
  if (c.window < 2) throw std::invalid_argument("magnitude detector: window must be >= 2");
  const std::size_t w = effective_window(c.window, len);
  const Vec3 c0 = s.acc[0];
  std::vector<Vec3> d(len);
  std::vector<double> dd(len), amd(len), ww(len);
  for (std::size_t k = 0; k < len; ++k) {
    d[k] = s.acc[k] - c0;
    dd[k] = d[k].squaredNorm();
    const double e = s.acc[k].norm() - c.gravity;
    amd[k] = e * e;
    ww[k] = s.gyr[k].squaredNorm();
  }
  auto recompute = [&](std::size_t start) {
    WindowSums ws;
    for (std::size_t k = start; k < start + w; ++k) {
      ws.sd += d[k];
      ws.sdd += dd[k];
      ws.samd += amd[k];
      ws.sww += ww[k];
    }
    return ws;
  };
  const double wd = static_cast<double>(w);
  const std::size_t m = len - w + 1;
  std::vector<double> v(m);
  WindowSums ws = recompute(0);
  for (std::size_t st = 0; st < m; ++st) {
    if (st > 0) {
      if (st % kRestart == 0) {
        ws = recompute(st);
      } else {
        const std::size_t out = st - 1, in = st + w - 1;
        ws.sd += d[in] - d[out];
        ws.sdd += dd[in] - dd[out];
        ws.samd += amd[in] - amd[out];
        ws.sww += ww[in] - ww[out];
      }
    }
    // Sum |a - abar|^2 = sum|d|^2 - |sum d|^2 / W (shift invariant).
    const double spread = std::max(0.0, ws.sdd - ws.sd.squaredNorm() / wd);
    double val = 0.0;
    switch (c.kind) {
      case MagnitudeKind::amvd: val = spread / (c.var_acc * wd); break;
      case MagnitudeKind::amd: val = std::max(0.0, ws.samd) / (c.var_acc * wd); break;
      case MagnitudeKind::ared: val = std::max(0.0, ws.sww) / (c.var_gyr * wd); break;
      case MagnitudeKind::shod: {
        // sum|a - g abar/|abar||^2 = sum|a|^2 - 2g|sum a| + W g^2
        //                          = spread + (|sum a| - W g)^2 / W   (no gravity cancellation)
        const double sa = (ws.sd + wd * c0).norm();
        const double e = sa - wd * c.gravity;
        const double q = spread + e * e / wd;
        val = (q / c.var_acc + std::max(0.0, ws.sww) / c.var_gyr) / wd;
        break;
      }
    }
    v[st] = val;
  }
  return v;
}

namespace {

// The authors' per-sample form: windows of N = W+1 samples start at i = 0 .. L-N; sample k keeps
// the value of the window starting at min(k, L-N); no summation over the window.
std::vector<double> olivares2015_score(const DetectorSignals& s, const MagnitudeConfig& c) {
  const std::size_t len = s.size();
  const std::size_t n = std::min(c.window + 1, len);
  const double nd = static_cast<double>(n);
  const std::size_t last = len - n;
  std::vector<double> out(len);
  // Window means abar_i are only needed for amvd/shod; computed by a sliding sum of a - c.
  std::vector<Vec3> mean;
  if (c.kind == MagnitudeKind::amvd || c.kind == MagnitudeKind::shod) {
    const Vec3 c0 = s.acc[0];
    mean.resize(last + 1);
    Vec3 sum = Vec3::Zero();
    for (std::size_t k = 0; k < n; ++k) sum += s.acc[k] - c0;
    for (std::size_t i = 0; i <= last; ++i) {
      if (i > 0) {
        if (i % kRestart == 0) {
          sum.setZero();
          for (std::size_t k = i; k < i + n; ++k) sum += s.acc[k] - c0;
        } else {
          sum += (s.acc[i + n - 1] - c0) - (s.acc[i - 1] - c0);
        }
      }
      mean[i] = sum / nd + c0;
    }
  }
  for (std::size_t k = 0; k < len; ++k) {
    const std::size_t i = std::min(k, last);
    double val = 0.0;
    switch (c.kind) {
      case MagnitudeKind::amvd: val = (s.acc[k] - mean[i]).squaredNorm() / (nd * c.var_acc); break;
      case MagnitudeKind::amd: {
        const double e = s.acc[k].norm() - c.g_unit;
        val = e * e / (nd * c.var_acc);
        break;
      }
      case MagnitudeKind::ared: val = s.gyr[k].squaredNorm() / nd; break;
      case MagnitudeKind::shod: {
        const double mn = mean[i].norm();
        const Vec3 dir = mn > 0.0 ? Vec3(mean[i] * (c.g_unit / mn)) : Vec3::Zero();
        val = ((s.acc[k] - dir).squaredNorm() / c.var_acc + s.gyr[k].squaredNorm() / c.var_gyr) / nd;
        break;
      }
    }
    out[k] = val;
  }
  return out;
}

}  // namespace

std::vector<double> magnitude_score(const DetectorSignals& s, const MagnitudeConfig& c) {
  const std::size_t len = s.size();
  if (len == 0) return {};
  if (c.form == MagnitudeForm::olivares2015) return olivares2015_score(s, c);
  const std::vector<double> v = magnitude_window_values(s, c);
  return map_windows(v, effective_window(c.window, len), len, c.align);
}

std::vector<double> magnitude_detector_score(const ImuSeries& series, MagnitudeKind k, const MagnitudeParams& p) {
  static const char* const names[] = {"amvd", "amd", "ared", "shod"};
  const auto s = to_detector_units(series, p.units, names[static_cast<int>(k)]);
  MagnitudeConfig c;
  c.kind = k;
  c.window = static_cast<std::size_t>(p.window);
  c.form = p.form;
  c.align = p.align;
  c.var_acc = p.var_acc;
  c.var_gyr = p.var_gyr;
  if (k == MagnitudeKind::amd || k == MagnitudeKind::shod) {  // the detectors that subtract g
    c.gravity = gravity_in_units(p.gravity_m_s2, p.units);
    c.g_unit = gravity_in_units(kStandardGravity, p.units);
  }
  return magnitude_score(s, c);
}

}  // namespace imubench::detection
