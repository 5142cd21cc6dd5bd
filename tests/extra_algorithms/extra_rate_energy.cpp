#include "tests/extra_algorithms/extra_rate_energy.hpp"

namespace imubench {

const ParamTable<ExtraRateEnergy::Params>& ExtraRateEnergy::param_table() {
  static const ParamTable<Params> t{integer("window", &Params::window, 1, 100000, "samples", "centred window W"),
                                    real("threshold", &Params::threshold, 0.0, 1e12, "(rad/s)^2", "decision threshold on the mean |w|^2")};
  return t;
}

std::vector<double> ExtraRateEnergy::score(const ImuSeries& s) const {
  require_si(s, "extra_rate_energy");
  const std::size_t n = s.size(), w = static_cast<std::size_t>(p_.window), half = w / 2;
  std::vector<double> prefix(n + 1, 0.0), out(n);
  for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + s.gyr_b[k].squaredNorm();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t lo = k >= half ? k - half : 0, hi = std::min(n, lo + w);
    out[k] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

}  // namespace imubench
