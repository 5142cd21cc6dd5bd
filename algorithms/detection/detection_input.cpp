#include "algorithms/detection/detection_input.hpp"

#include <stdexcept>

#include "algorithms/core/conventions.hpp"

namespace imubench::detection {

double acc_scale(const std::string& units) {
  if (units == "g_dps") return 1.0 / kStandardGravity;
  if (units == "si") return 1.0;
  throw std::invalid_argument("detector units must be 'g_dps' or 'si', got '" + units + "'");
}

double gyr_scale(const std::string& units) {
  if (units == "g_dps") return kRadToDeg;
  if (units == "si") return 1.0;
  throw std::invalid_argument("detector units must be 'g_dps' or 'si', got '" + units + "'");
}

double gravity_in_units(double gravity_m_s2, const std::string& units) { return gravity_m_s2 * acc_scale(units); }

DetectorSignals to_detector_units(const ImuSeries& series, const std::string& units, const char* who) {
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

std::vector<double> scalar_input(const DetectorSignals& s, const std::string& input) {
  std::vector<double> x(s.size());
  if (input == "acc") {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = s.acc[k].norm();
  } else if (input == "gyr") {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = s.gyr[k].norm();
  } else if (input == "sum") {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = s.acc[k].norm() + s.gyr[k].norm();
  } else if (input == "prod") {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = s.acc[k].norm() * s.gyr[k].norm();
  } else {
    throw std::invalid_argument("detector input must be acc, sum, prod or gyr, got '" + input + "'");
  }
  return x;
}

std::vector<double> map_windows(const std::vector<double>& v, std::size_t w, std::size_t len, const std::string& align) {
  std::vector<double> out(len, 0.0);
  if (len == 0) return out;
  if (align == "centre") {
    for (std::size_t n = 0; n < len; ++n) out[n] = v[centre_start(n, w, len)];
  } else if (align == "authors") {
    const std::size_t last = len - w;
    for (std::size_t n = 0; n < len; ++n) out[n] = v[n < last ? n : last];
  } else if (align == "block") {
    for (std::size_t b = 0; (b + 1) * w <= len; ++b)
      for (std::size_t n = b * w; n < (b + 1) * w; ++n) out[n] = v[b * w];
  } else {
    throw std::invalid_argument("align must be centre, authors or block, got '" + align + "'");
  }
  return out;
}

}  // namespace imubench::detection
