#include "algorithms/fusion/gated_marker.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace imubench {

GatedMarker::GatedMarker(const MarkerParams& p, DetectorFactory detectors)
    : p_(p), detectors_(std::move(detectors)), oracle_(p.detector == "oracle"), key_(p.detector) {
  if (oracle_) return;
  const std::vector<ParamSpec>* specs = detectors_.params(p_.detector);
  if (specs == nullptr) throw ParamError("marker: '" + p_.detector + "' is neither a registered detector nor oracle");
  double th = p_.detector_threshold;
  if (std::isnan(th) && p_.detector == "fsd") th = 6.0;
  for (const auto& s : *specs) {
    if (s.name == "threshold" && !std::isnan(th)) detector_params_["threshold"] = th;
    if (s.name == "align") detector_params_["align"] = choice_text(MarkerParams::align_names(), p_.align);
  }
  (void)detectors_.make(p_.detector, detector_params_);  // validates the settings
  key_ = p_.detector;
  for (const auto& [name, value] : detector_params_) key_ += " " + name + "=" + param_value_str(value);
}

std::shared_ptr<const MarkerSeq> GatedMarker::compute(const ImuSeries& s) const {
  if (oracle_) {
    if (!s.truth || s.truth->intensity.size() != s.size())
      throw std::invalid_argument("gated filter: detector = oracle needs the synthesizer's intensity class "
                                  "(truth.intensity) for every sample of '" + s.source + "'");
    return std::make_shared<const MarkerSeq>(s.truth->intensity);
  }
  auto m = std::make_shared<const MarkerSeq>(detectors_.make(p_.detector, detector_params_)->run(s).active);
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

SharedInput GatedMarker::shared_input() {
  return {"marker|" + key_, [this](const ImuSeries& s) -> std::shared_ptr<const void> { return compute(s); },
          [this](std::shared_ptr<const void> m) { preset(std::static_pointer_cast<const MarkerSeq>(std::move(m))); }};
}

double GatedMarker::intense_fraction() const {
  if (n_ == 0) return 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < n_; ++k) n += m_[k] != 0;
  return static_cast<double>(n) / static_cast<double>(n_);
}

}  // namespace imubench
