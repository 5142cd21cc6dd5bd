#include "experiments/cli/commands.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"
#include "experiments/cli/apply_calibrator.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/datasets/generic_recording.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"

namespace imubench::cli {

using engine::fmt_num;

namespace {

/// Writes to --out atomically, or to stdout.
void emit(const std::string& out, const std::string& text) {
  if (out.empty()) std::fwrite(text.data(), 1, text.size(), stdout);
  else engine::write_file_atomic(out, text);
}

datasets::RecordingOptions recording_options(const ApplyArgs& a, Family f) {
  datasets::RecordingOptions o;
  o.gyr_unit = datasets::parse_gyr_unit(a.gyr_unit);
  o.acc_unit = datasets::parse_acc_unit(a.acc_unit);
  o.mag_unit = datasets::parse_mag_unit(a.mag_unit);
  o.fs_hz = a.fs_hz;
  if (!a.mat_vars.empty()) o.mat_vars = datasets::parse_mat_vars(a.mat_vars);
  if (f == Family::calibrator) {  // a calibrator reads whichever triads are present; the session builder checks its own
    o.need_gyr = o.need_acc = o.need_mag = false;
  }
  return o;
}

/// The recording of --dataset: its exact id, or the one id that ends with the given text ("01").
datasets::Recording dataset_recording(const ApplyArgs& a) {
  const auto ds = datasets::make_dataset(a.dataset);
  const auto ids = ds->recordings();
  std::vector<std::string> hits;
  for (const auto& id : ids) {
    if (id == a.recording) return ds->load(id);
    if (id.size() > a.recording.size() && id.compare(id.size() - a.recording.size(), a.recording.size(), a.recording) == 0) hits.push_back(id);
  }
  if (hits.size() == 1) return ds->load(hits.front());
  throw std::invalid_argument(fmt::format("--recording '{}': {} of dataset {} (recordings: {})", a.recording,
                                          hits.empty() ? "no recording" : "ambiguous suffix", a.dataset, fmt::join(ids, ", ")));
}

/// Reference columns a dataset recording carries, appended to the output so a plot needs no second
/// reader: the reference angle (deg) and the reference-rate RMS that selects the rig's segments.
struct ReferenceColumns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
};

ReferenceColumns reference_columns(const datasets::Recording& r) {
  ReferenceColumns c;
  const ImuSeries& s = r.series;
  if (s.truth && s.truth->angle_rad.size() == s.size()) {
    c.names.push_back("angle_ref_deg");
    c.cols.emplace_back();
    for (double x : s.truth->angle_rad) c.cols.back().push_back(rad2deg(x));
  }
  if (const auto it = r.channels.find("rate_rms_deg_s"); it != r.channels.end() && it->second.size() == s.size()) {
    c.names.push_back(it->first);
    c.cols.push_back(it->second);
  }
  return c;
}

}  // namespace

int cmd_apply(const ApplyArgs& a) {
  const AlgorithmInfo* info = find_algorithm(a.algorithm);
  if (info == nullptr) {
    throw std::invalid_argument("unknown algorithm '" + a.algorithm + "' (filters: " + algorithm_names(Family::filter) +
                                "; detectors: " + algorithm_names(Family::detector) + "; calibrators: " +
                                algorithm_names(Family::calibrator) + ")");
  }
  datasets::Recording from_dataset;
  ReferenceColumns ref;
  ImuSeries loaded;
  if (a.dataset.empty()) {
    auto rec = datasets::read_recording(a.input, recording_options(a, info->family));
    for (const auto& w : rec.warnings) std::fprintf(stderr, "imubench: warning: %s\n", w.c_str());
    loaded = std::move(rec.series);
  } else {
    from_dataset = dataset_recording(a);
    loaded = from_dataset.series;
    ref = reference_columns(from_dataset);
  }
  const ImuSeries& s = loaded;
  const std::string source = a.dataset.empty() ? a.input : a.dataset + ":" + from_dataset.id;
  auto ref_header = [&] {
    std::string h;
    for (const auto& n : ref.names) (h += ',') += n;
    return h;
  };
  auto ref_fields = [&](std::size_t k) {
    std::string f;
    for (const auto& c : ref.cols) (f += ',') += fmt_num(c[k]);  // not "," + ...: GCC 12 -Wrestrict false positive
    return f;
  };

  if (info->family == Family::filter) {
    auto f = make_filter(a.algorithm, a.params);
    const FilterOutput out = f->run(s);
    // A dataset recording with a reference angle gets the angle the studies score, for 3-D filters too.
    const bool angle = (f->is_limb_angle() || !ref.names.empty()) && out.angle_rad.size() == s.size();
    std::string text = std::string(angle ? "t,qw,qx,qy,qz,angle_deg" : "t,qw,qx,qy,qz") + ref_header() + "\n";
    for (std::size_t k = 0; k < s.size(); ++k) {
      const Quat q = quat_canonical(out.q_eb[k]);
      text += fmt::format("{},{},{},{},{}", fmt_num(s.t_s[k]), fmt_num(q.w()), fmt_num(q.x()), fmt_num(q.y()), fmt_num(q.z()));
      if (angle) text += fmt::format(",{}", fmt_num(rad2deg(out.angle_rad[k])));
      text += ref_fields(k) + '\n';
    }
    emit(a.out, text);
    return 0;
  }
  if (info->family == Family::detector) {
    auto d = make_detector(a.algorithm, a.params);
    const DetectorOutput out = d->run(s);
    // --inputs: what a plot of input, score and marker needs besides the score (the thesis slides'
    // "input and output" figures), so it reads no recording itself.
    const bool with_ref = a.inputs && s.truth && s.truth->active.size() == s.size();
    std::string text = "t,score,active" + ref_header() + (a.inputs ? ",acc_norm_m_s2,gyr_norm_rad_s" : "") +
                       (with_ref ? ",active_ref" : "") + "\n";
    for (std::size_t k = 0; k < s.size(); ++k) {
      text += fmt::format("{},{},{}{}", fmt_num(s.t_s[k]), fmt_num(out.score[k]), out.active[k], ref_fields(k));
      if (a.inputs) text += fmt::format(",{},{}", fmt_num(s.acc_b[k].norm()), fmt_num(s.gyr_b[k].norm()));
      if (with_ref) text += fmt::format(",{}", static_cast<int>(s.truth->active[k]));
      text += '\n';
    }
    emit(a.out, text);
    return 0;
  }
  const CalibrationOutput out = apply_calibrator(a.algorithm, a.params, s, source);
  emit(a.out, out.model_json);
  return out.ok ? 0 : 1;
}

int cmd_correct(const CorrectArgs& a) {
  const auto model = nlohmann::json::parse(engine::read_file(a.model));
  const std::string sensor = model.at("sensor").get<std::string>();
  if (!model.value("valid", false) || model.value("status", std::string("failed")).rfind("failed", 0) == 0)
    throw std::runtime_error(a.model + ": the model is not valid (status " + model.value("status", std::string("?")) + "); refusing to apply it");
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  for (int i = 0; i < 3; ++i) {
    b(i) = model.at("b").at(i).get<double>();
    for (int j = 0; j < 3; ++j) A(i, j) = model.at("A").at(i).at(j).get<double>();
  }
  const Eigen::Matrix3d C = A.inverse();
  Eigen::Matrix3d K_ga = Eigen::Matrix3d::Zero();
  bool has_kga = false;
  if (model.contains("extra") && model["extra"].is_object()) {
    for (const auto& [k, v] : model["extra"].items()) {
      if (k == "K_ga") {
        has_kga = true;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) K_ga(i, j) = v.at(i).at(j).get<double>();
      } else {
        throw std::runtime_error(a.model + ": extra term '" + k + "' is not supported by correct yet");
      }
    }
  }
  const engine::CsvTable t = engine::read_csv_file(a.input);
  std::array<int, 3> col{}, acc{};
  for (int i = 0; i < 3; ++i) {
    const std::string name = sensor + "_" + "xyz"[i];
    col[i] = t.column(name);
    if (col[i] < 0) throw std::runtime_error(a.input + ":1: column '" + name + "' is missing (the model is for " + sensor + ")");
    acc[i] = t.column(std::string("acc_") + "xyz"[i]);
    if (has_kga && acc[i] < 0) throw std::runtime_error(a.input + ":1: the gyroscope model's K_ga needs acc_x..z columns");
  }
  std::string out = engine::csv_line(t.header);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    auto row = t.rows[r];
    auto num = [&](int c) {
      try {
        std::size_t used = 0;
        const double v = std::stod(row[static_cast<std::size_t>(c)], &used);
        if (used != row[static_cast<std::size_t>(c)].size()) throw std::invalid_argument("");
        return v;
      } catch (const std::exception&) {
        throw std::runtime_error(fmt::format("{}:{}: column '{}' is not a number: '{}'", a.input, r + 2, t.header[static_cast<std::size_t>(c)],
                                             row[static_cast<std::size_t>(c)]));
      }
    };
    Eigen::Vector3d y(num(col[0]), num(col[1]), num(col[2]));
    if (has_kga) y -= K_ga * Eigen::Vector3d(num(acc[0]), num(acc[1]), num(acc[2]));
    const Eigen::Vector3d u = C * (y - b);
    for (int i = 0; i < 3; ++i) row[static_cast<std::size_t>(col[i])] = fmt_num(u(i));
    out += engine::csv_line(row);
  }
  emit(a.out, out);
  return 0;
}

}  // namespace imubench::cli
