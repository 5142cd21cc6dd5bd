#include "algorithms/detection/detection_input.hpp"

#include "algorithms/core/conventions.hpp"

namespace imubench::detection {

double acc_scale(Units units) { return units == Units::g_dps ? 1.0 / kStandardGravity : 1.0; }

double gyr_scale(Units units) { return units == Units::g_dps ? kRadToDeg : 1.0; }

double gravity_in_units(double gravity_m_s2, Units units) { return gravity_m_s2 * acc_scale(units); }

DetectorSignals to_detector_units(const ImuSeries& series, Units units, const char* who) {
  require_si(series, who);
  const double ka = acc_scale(units), kg = gyr_scale(units);
  DetectorSignals s;
  s.acc.resize(series.size());
  s.gyr.resize(series.size());
  for (std::size_t k = 0; k < series.size(); ++k) {
    s.acc[k] = series.acc_b[k] * ka;
    s.gyr[k] = series.gyr_b[k] * kg;
  }
  return s;
}

std::vector<double> scalar_input(const DetectorSignals& s, ScalarInput input) {
  std::vector<double> x(s.size());
  switch (input) {
    case ScalarInput::acc:
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = s.acc[k].norm();
      break;
    case ScalarInput::gyr:
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = s.gyr[k].norm();
      break;
    case ScalarInput::sum:
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = s.acc[k].norm() + s.gyr[k].norm();
      break;
    case ScalarInput::prod:
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = s.acc[k].norm() * s.gyr[k].norm();
      break;
  }
  return x;
}

std::vector<double> map_windows(const std::vector<double>& v, std::size_t w, std::size_t len, Align align) {
  std::vector<double> out(len, 0.0);
  if (len == 0) return out;
  switch (align) {
    case Align::centre:
      for (std::size_t n = 0; n < len; ++n) out[n] = v[centre_start(n, w, len)];
      break;
    case Align::authors: {
      const std::size_t last = len - w;
      for (std::size_t n = 0; n < len; ++n) out[n] = v[n < last ? n : last];
      break;
    }
    case Align::block:
      for (std::size_t b = 0; (b + 1) * w <= len; ++b)
        for (std::size_t n = b * w; n < (b + 1) * w; ++n) out[n] = v[b * w];
      break;
  }
  return out;
}

}  // namespace imubench::detection
