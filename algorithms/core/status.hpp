// Outcome of an algorithm run: ok, warning or failed, with a machine-readable code and a message.
// A failure is never hidden behind a default result (e.g. an identity calibration).
#pragma once

#include <string>

namespace imubench {

struct Status {
  enum class Level { ok, warning, failed };
  Level level = Level::ok;
  std::string code;     ///< e.g. "too_few_poses", "non_pd_quadric", "no_convergence"
  std::string message;  ///< human-readable reason

  static Status ok_status() { return {}; }
  static Status warning(std::string code, std::string message) { return {Level::warning, std::move(code), std::move(message)}; }
  static Status failed(std::string code, std::string message) { return {Level::failed, std::move(code), std::move(message)}; }
  bool is_ok() const { return level == Level::ok; }
  bool is_failed() const { return level == Level::failed; }
  /// "ok", "warning:CODE" or "failed:CODE" (the `status` column of trials.csv).
  std::string str() const { return level == Level::ok ? "ok" : (level == Level::warning ? "warning:" : "failed:") + code; }
};

}  // namespace imubench
