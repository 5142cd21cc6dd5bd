// The choices several motion-intensity detectors share (docs/studies/detection.md#common-conventions):
// one enum each and one list of the texts configs use for it, bound by one call per detector.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "algorithms/core/params.hpp"

namespace imubench::detection {

/// The units a detector computes in: g and deg/s (the published thresholds' units) or m/s^2 and rad/s.
enum class Units { g_dps, si };
/// The scalar input of fsd/ltsd/mbgtd/mbcd/frd: |a|, |a|+|w|, |a||w| or |w|.
enum class ScalarInput { acc, sum, prod, gyr };
/// Window/buffer/frame-to-sample mapping: the clamped centred window, the authors' mapping, or
/// pyshoe's non-overlapping blocks (magnitude detectors only).
enum class Align { centre, authors, block };

template <class P, class Owner>
typename ParamTable<P>::Field units_choice(Units Owner::*member) {
  return choice<P>("units", member, {{"g_dps", Units::g_dps}, {"si", Units::si}}, "detector units: g and deg/s, or m/s^2 and rad/s");
}

template <class P, class Owner>
typename ParamTable<P>::Field input_choice(ScalarInput Owner::*member) {
  return choice<P>("input", member,
                   {{"acc", ScalarInput::acc}, {"sum", ScalarInput::sum}, {"prod", ScalarInput::prod}, {"gyr", ScalarInput::gyr}},
                   "scalar input |a|, |a|+|w|, |a||w|, |w|");
}

/// `what` names the unit mapped ("window", "buffer", "frame"); `block` offers pyshoe's blocks.
template <class P, class Owner>
typename ParamTable<P>::Field align_choice(Align Owner::*member, const std::string& what, bool block = false) {
  std::vector<std::pair<std::string, Align>> names{{"centre", Align::centre}, {"authors", Align::authors}};
  if (block) names.emplace_back("block", Align::block);
  return choice<P>("align", member, std::move(names), what + "-to-sample mapping (docs/studies/detection.md)");
}

}  // namespace imubench::detection
