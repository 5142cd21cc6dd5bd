#include "experiments/cli/apply_calibrator.hpp"

#include <stdexcept>

namespace imubench::cli {

CalibrationOutput apply_calibrator(const std::string& name, const ParamSet&, const ImuSeries&, const std::string& origin) {
  throw std::runtime_error(origin + ": apply " + name + ": calibrator sessions are not wired into the CLI yet");
}

}  // namespace imubench::cli
