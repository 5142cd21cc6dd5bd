#include "algorithms/fusion/gated_marker.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "algorithms/registry.hpp"

namespace imubench {

const std::vector<std::string>& marker_detector_choices() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> v;
#define IMUBENCH_CALIBRATOR(NAME, CLS, DESC)
#define IMUBENCH_FILTER(NAME, CLS, DESC)
#define IMUBENCH_DETECTOR(NAME, CLS, DESC) v.emplace_back(#NAME);
#include "algorithms/registry.def"
#undef IMUBENCH_CALIBRATOR
#undef IMUBENCH_FILTER
#undef IMUBENCH_DETECTOR
    v.emplace_back("oracle");
    return v;
  }();
  return c;
}

GatedMarker::GatedMarker(const MarkerParams& p) : p_(p), key_(p.detector) {
  if (p_.detector == "oracle") return;
  const AlgorithmInfo* info = find_algorithm(p_.detector);
  if (info == nullptr || info->family != Family::detector)
    throw ParamError("marker: unknown detector '" + p_.detector + "'");
  double th = p_.detector_threshold;
  if (std::isnan(th) && p_.detector == "fsd") th = 6.0;
  for (const auto& s : info->params) {
    if (s.name == "threshold" && !std::isnan(th)) detector_params_["threshold"] = th;
    if (s.name == "align") detector_params_["align"] = p_.align;
  }
  validate_params(p_.detector, detector_params_);
  key_ = p_.detector;
  for (const auto& [name, value] : detector_params_) key_ += " " + name + "=" + param_value_str(value);
}

std::shared_ptr<const MarkerSeq> GatedMarker::compute(const ImuSeries& s) const {
  if (p_.detector == "oracle") {
    if (!s.truth || s.truth->intensity.size() != s.size())
      throw std::invalid_argument("gated filter: detector = oracle needs the synthesizer's intensity class "
                                  "(truth.intensity) for every sample of '" + s.source + "'");
    return std::make_shared<const MarkerSeq>(s.truth->intensity);
  }
  auto m = std::make_shared<const MarkerSeq>(make_detector(p_.detector, detector_params_)->run(s).active);
  if (m->size() != s.size())
    throw std::runtime_error("gated filter: detector '" + p_.detector + "' returned a marker of the wrong length");
  return m;
}

void GatedMarker::prepare(const ImuSeries& s) {
  k_ = 0, missing_ = 0;
  if (preset_ && preset_->size() == s.size())
    marker_ = std::move(preset_);
  else
    marker_ = compute(s);
  preset_.reset();
  m_ = marker_->data(), n_ = marker_->size();
}

double GatedMarker::intense_fraction() const {
  if (n_ == 0) return 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < n_; ++k) n += m_[k] != 0;
  return static_cast<double>(n) / static_cast<double>(n_);
}

}  // namespace imubench
