#include "experiments/datasets/calibration_model.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace imubench::datasets {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& msg) { throw std::runtime_error(file + ": " + msg); }

double number(const nlohmann::json& v, const std::string& file, const std::string& what) {
  if (!v.is_number()) fail(file, fmt::format("{} must be a number, found {}", what, v.dump()));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(file, fmt::format("{} is not finite", what));
  return x;
}

Mat3 matrix(const nlohmann::json& j, const std::string& file, const std::string& key) {
  if (!j.is_array() || j.size() != 3) fail(file, "\"" + key + "\" must be a 3x3 array of numbers");
  Mat3 m;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!j[i].is_array() || j[i].size() != 3) fail(file, "\"" + key + "\" must be a 3x3 array of numbers");
    for (std::size_t k = 0; k < 3; ++k)
      m(static_cast<int>(i), static_cast<int>(k)) = number(j[i][k], file, fmt::format("{}[{}][{}]", key, i, k));
  }
  return m;
}

}  // namespace

Vec3 CalibrationModelFile::correct(const Vec3& y, const Vec3& acc) const {
  Vec3 v = y - b;
  if (K_ga) v -= *K_ga * acc;
  return A_inv * v;
}

CalibrationModelFile parse_calibration_model(std::string_view text, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    fail(fmt::format("{}:{}", file, line), fmt::format("invalid JSON ({})", e.what()));
  } catch (const nlohmann::json::exception& e) {  // e.g. a number out of the double range
    fail(file, fmt::format("invalid JSON ({})", e.what()));
  }
  if (!j.is_object()) fail(file, "expected a JSON object (MODEL.json written by `imubench apply CALIBRATOR`)");
  CalibrationModelFile m;
  m.file = file;
  auto str = [&](const char* key, const char* fallback) {
    if (!j.contains(key)) {
      if (fallback != nullptr) return std::string(fallback);
      fail(file, std::string("missing key \"") + key + "\"");
    }
    if (!j[key].is_string()) fail(file, std::string("\"") + key + "\" must be a string");
    return j[key].get<std::string>();
  };
  try {
    m.sensor = sensor_kind_from(str("sensor", nullptr));
  } catch (const std::invalid_argument& e) {
    fail(file, std::string("\"sensor\": ") + e.what());
  }
  const std::string status = str("status", "");
  const bool valid = j.contains("valid") && j["valid"].is_boolean() && j["valid"].get<bool>();
  if (!valid || status.rfind("failed", 0) == 0)
    fail(file, fmt::format("the model is not valid (status {}{}); refusing to apply it", status.empty() ? "?" : status,
                           j.contains("message") && j["message"].is_string() ? ": " + j["message"].get<std::string>() : ""));
  m.unit_in = str("unit_in", "si");
  m.unit_out = str("unit_out", "si");
  if (!j.contains("A")) fail(file, "missing key \"A\"");
  if (!j.contains("b")) fail(file, "missing key \"b\"");
  m.A = matrix(j["A"], file, "A");
  if (!j["b"].is_array() || j["b"].size() != 3) fail(file, "\"b\" must be an array of 3 numbers");
  for (std::size_t i = 0; i < 3; ++i) m.b(static_cast<int>(i)) = number(j["b"][i], file, fmt::format("b[{}]", i));
  const Eigen::JacobiSVD<Mat3> svd(m.A);
  const Vec3 sv = svd.singularValues();
  if (!(sv(2) > 0.0) || sv(0) / sv(2) > kMaxModelCondition)
    fail(file,
         fmt::format("A is singular or ill-conditioned (singular values {:.6g}, {:.6g}, {:.6g}; condition number above {:g}); refusing to "
                     "invert it",
                     sv(0), sv(1), sv(2), kMaxModelCondition));
  m.A_inv = m.A.inverse();
  if (j.contains("extra")) {
    if (!j["extra"].is_object()) fail(file, "\"extra\" must be an object");
    for (const auto& [k, v] : j["extra"].items()) {
      if (k != "K_ga") fail(file, "extra term \"" + k + "\" is not supported (known: K_ga)");
      if (m.sensor != SensorKind::gyr)
        fail(file, "K_ga is a gyroscope term, but the model is for " + std::string(sensor_kind_name(m.sensor)));
      m.K_ga = matrix(v, file, "extra.K_ga");
    }
  }
  return m;
}

CalibrationModelFile read_calibration_model(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_calibration_model(ss.str(), path.string());
}

}  // namespace imubench::datasets
