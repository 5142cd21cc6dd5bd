#include "experiments/cli/apply_calibrator.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "algorithms/calibration/session.hpp"
#include "algorithms/core/conventions.hpp"
#include "algorithms/registry.hpp"
#include "experiments/engine/coverage_thresholds.hpp"

namespace imubench::cli {

namespace {

nlohmann::json matrix(const Eigen::Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) j.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return j;
}

nlohmann::json param_json(const ParamValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

}  // namespace

CalibrationOutput apply_calibrator(const std::string& name, const ParamSet& params, const ImuSeries& series, const std::string& origin) {
  // `apply` refuses a poorly covered input (the coverage check) unless --param coverage_policy says otherwise.
  ParamSet ps = params;
  if (const AlgorithmInfo* info = find_algorithm(name); info && !ps.count("coverage_policy"))
    for (const auto& spec : info->params)
      if (spec.name == "coverage_policy") ps["coverage_policy"] = std::string("refuse");
  auto cal = make_calibrator(name, ps);
  CalibSession session = session_from_series(series, cal->sensor());
  session.coverage_thresholds = engine::load_coverage_thresholds(engine::published_coverage_thresholds_path(Workspace::current()));
  const CalibResult r = cal->calibrate(session);
  nlohmann::json j;
  j["sensor"] = sensor_kind_name(cal->sensor());
  j["unit_in"] = r.model.unit_in;
  j["unit_out"] = r.model.unit_out;
  j["A"] = matrix(r.model.A);
  j["b"] = {r.model.b(0), r.model.b(1), r.model.b(2)};
  SensorModel::Parts parts{};
  const Status split = r.model.valid ? r.model.parts(parts) : Status::failed("invalid", "no model");
  if (split.is_ok()) {
    j["S"] = {parts.s(0), parts.s(1), parts.s(2)};
    j["T_angles_deg"] = {rad2deg(parts.alpha), rad2deg(parts.beta), rad2deg(parts.gamma)};
    j["M_angles_deg"] = {rad2deg(parts.phi), rad2deg(parts.theta), rad2deg(parts.psi)};
  }
  j["identified"] = r.model.identified;
  j["valid"] = r.model.valid && !r.status.is_failed();
  j["status"] = r.status.str();
  j["message"] = r.status.message;
  j["method"] = name;
  j["input"] = origin;
  j["poses"] = session.poses.size();
  j["iterations"] = r.iterations;
  j["cost"] = r.cost;
  nlohmann::json p = nlohmann::json::object();
  for (const auto& [k, v] : ps) p[k] = param_json(v);
  j["params"] = p;
  nlohmann::json extra = nlohmann::json::object();
  for (const auto& [k, v] : r.extra) {
    if (k == "K_ga" && v.size() == 9) extra[k] = {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}};
    else extra[k] = v;
  }
  j["extra"] = extra;
  const bool ok = j["valid"].get<bool>();
  return {j.dump(2) + "\n", ok, ok ? "" : r.status.str() + (r.status.message.empty() ? "" : " (" + r.status.message + ")")};
}

}  // namespace imubench::cli
