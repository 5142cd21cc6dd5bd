#include "algorithms/core/descriptor.hpp"

namespace imubench {

const char* kind_name(AlgorithmKind k) {
  switch (k) {
    case AlgorithmKind::limb_angle_filter:
      return "limb-angle filter";
    case AlgorithmKind::attitude_filter:
      return "attitude filter";
    case AlgorithmKind::detector:
      return "detector";
    case AlgorithmKind::calibrator:
      return "calibrator";
  }
  return "?";
}

}  // namespace imubench
