// `imubench apply CALIBRATOR SESSION.csv`: build a calibration session from a recording (its
// `label` column, else detected static intervals) and write MODEL.json.
#pragma once

#include <string>

#include "algorithms/core/params.hpp"
#include "algorithms/core/types.hpp"

namespace imubench::cli {

struct CalibrationOutput {
  std::string model_json;
  bool ok = false;
  std::string reason;  ///< status and message of a failed calibration (printed on stderr)
};

CalibrationOutput apply_calibrator(const std::string& name, const ParamSet& params, const ImuSeries& series, const std::string& origin);

}  // namespace imubench::cli
