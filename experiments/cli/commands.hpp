// The commands that read or write a user's recording: synth, apply, correct.
#pragma once

#include <string>

#include "algorithms/core/params.hpp"

namespace imubench::cli {

struct SynthArgs {
  std::string config, out;
  std::size_t cell = 0, trial = 0;
};
int cmd_synth(const SynthArgs& a);

struct ApplyArgs {
  std::string algorithm, input, out;
  std::string dataset, recording;  ///< instead of input: one recording through a dataset adapter
  ParamSet params;
  std::string gyr_unit = "rad_s", acc_unit = "m_s2", mag_unit = "ut", mat_vars;
  double fs_hz = 0.0;
  bool inputs = false;  ///< detectors: append |a|, |w| (SI) and the recording's reference marker
};
int cmd_apply(const ApplyArgs& a);

struct CorrectArgs {
  std::string input, model, out;
  std::string gyr_unit = "rad_s", acc_unit = "m_s2", mag_unit = "ut";
};
int cmd_correct(const CorrectArgs& a);

/// Writes OUT_DIR/wagyromag_rig_calibration.{md,csv,tex}: the rig's own calibration in the §2 form.
int cmd_rig_calibration(const std::string& out_dir);

}  // namespace imubench::cli
