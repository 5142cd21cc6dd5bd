// The commands that read or write a user's recording: synth, apply, correct, score.
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/params.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/datasets/generic_recording.hpp"

namespace imubench::cli {

/// Writes to `out` atomically, or to stdout when it is empty.
void write_output(const std::string& out, const std::string& text);
/// The recording of a dataset: its exact id, or the one id that starts or ends with the given text ("01").
datasets::Recording load_dataset_recording(const std::string& dataset, const std::string& recording);

struct SynthArgs {
  std::string config, out;
  std::size_t cell = 0, trial = 0;
};
int cmd_synth(const SynthArgs& a);

/// How a user's recording is read (the flags apply, correct and score share).
struct InputArgs {
  std::string gyr_unit, acc_unit, mag_unit, time_unit;  ///< empty: the header's unit suffix, else SI
  std::string columns, delimiter = ",", mat_vars, nonfinite = "error";
  double fs_hz = 0.0;
  bool trust_units = false;
  datasets::RecordingOptions options() const;
};

struct ApplyArgs {
  std::string algorithm, input, out;
  std::string dataset, recording;  ///< instead of input: one recording through a dataset adapter
  ParamSet params;
  InputArgs in;
  std::string frame = "enu";  ///< earth frame of the output quaternions
  bool euler = false;         ///< filters: append roll_deg, pitch_deg, yaw_deg (ZYX, in `frame`)
  bool inputs = false;        ///< detectors: append |a|, |w| (SI) and the recording's reference marker
};
int cmd_apply(const ApplyArgs& a);

struct CorrectArgs {
  std::string input, out;
  std::vector<std::string> models;  ///< one MODEL.json per sensor (acc, gyr, mag)
  InputArgs in;
};
int cmd_correct(const CorrectArgs& a);

struct ScoreArgs {
  std::string estimate, truth, dataset, recording, json_out;
  std::string frame = "enu", truth_frame = "enu";  ///< earth frames of the estimate's and the truth's quaternions
  double warmup_s = -1.0;                          ///< samples before it are not scored; < 0: the dataset's own rule (else 0)
  bool remove_heading_offset = false;
  InputArgs in;  ///< how a truth recording (calibration session) is read
};
int cmd_score(const ScoreArgs& a);

/// Writes OUT_DIR/wagyromag_rig_calibration.{md,csv,tex}: the rig's own calibration in the y = S·T·M·u + b form (docs/conventions.md).
int cmd_rig_calibration(const std::string& out_dir);

}  // namespace imubench::cli
