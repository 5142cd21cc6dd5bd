#include "experiments/cli/commands.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"
#include "experiments/cli/apply_calibrator.hpp"
#include "experiments/datasets/calibration_model.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/datasets/earth_frame.hpp"
#include "experiments/datasets/generic_recording.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"

namespace imubench::cli {

using engine::fmt_num;

namespace {

datasets::RecordingOptions recording_options(const ApplyArgs& a, Family f) {
  datasets::RecordingOptions o = a.in.options();
  if (f == Family::calibrator) {  // a calibrator reads whichever triads are present; the session builder checks its own
    o.need_gyr = o.need_acc = o.need_mag = false;
  }
  return o;
}

void print_warnings(const datasets::LoadedRecording& r) {
  for (const auto& w : r.warnings) std::fprintf(stderr, "imubench: warning: %s\n", w.c_str());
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

void write_output(const std::string& out, const std::string& text) {
  if (out.empty())
    std::fwrite(text.data(), 1, text.size(), stdout);
  else
    engine::write_file_atomic(out, text);
}

datasets::Recording load_dataset_recording(const std::string& dataset, const std::string& recording) {
  const auto ds = datasets::make_dataset(dataset);
  const auto ids = ds->recordings();
  std::vector<std::string> hits;
  for (const auto& id : ids) {
    if (id == recording) return ds->load(id);
    const bool prefix = id.rfind(recording, 0) == 0;
    const bool suffix = id.size() > recording.size() && id.compare(id.size() - recording.size(), recording.size(), recording) == 0;
    if (!recording.empty() && (prefix || suffix)) hits.push_back(id);
  }
  if (hits.size() == 1) return ds->load(hits.front());
  throw std::invalid_argument(fmt::format("--recording '{}': {} of dataset {} (recordings: {})", recording,
                                          hits.empty() ? "no recording" : "ambiguous prefix or suffix", dataset, fmt::join(ids, ", ")));
}

datasets::RecordingOptions InputArgs::options() const {
  datasets::RecordingOptions o;
  if (!gyr_unit.empty()) o.gyr_unit = datasets::parse_gyr_unit(gyr_unit);
  if (!acc_unit.empty()) o.acc_unit = datasets::parse_acc_unit(acc_unit);
  if (!mag_unit.empty()) o.mag_unit = datasets::parse_mag_unit(mag_unit);
  if (!time_unit.empty()) o.time_unit = datasets::parse_time_unit(time_unit);
  o.fs_hz = fs_hz;
  if (!mat_vars.empty()) o.mat_vars = datasets::parse_mat_vars(mat_vars);
  if (!columns.empty()) o.columns = datasets::parse_columns(columns);
  o.delimiter = datasets::parse_delimiter(delimiter);
  o.nonfinite = datasets::parse_nonfinite(nonfinite);
  o.check_units = !trust_units;
  return o;
}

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
    print_warnings(rec);
    loaded = std::move(rec.series);
  } else {
    from_dataset = load_dataset_recording(a.dataset, a.recording);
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
  // Rows are appended number by number (engine::append_num): no temporary string per field.
  auto append = [](std::string& text, std::initializer_list<double> xs) {
    for (const double x : xs) engine::append_num(text += ',', x);
  };
  auto append_ref = [&](std::string& text, std::size_t k) {
    for (const auto& c : ref.cols) engine::append_num(text += ',', c[k]);
  };

  if (info->family == Family::filter) {
    auto f = make_filter(a.algorithm, a.params);
    const FilterOutput out = f->run(s);
    // A dataset recording with a reference angle gets the angle the studies score, for 3-D filters too.
    const bool angle =
        (info->descriptor.kind == AlgorithmKind::limb_angle_filter || !ref.names.empty()) && out.angle_rad.size() == s.size();
    const datasets::EarthFrame frame = datasets::parse_earth_frame(a.frame);
    std::string text = std::string(angle ? "t,qw,qx,qy,qz,angle_deg" : "t,qw,qx,qy,qz") + (a.euler ? ",roll_deg,pitch_deg,yaw_deg" : "") +
                       ref_header() + "\n";
    for (std::size_t k = 0; k < s.size(); ++k) {
      const Quat q = quat_canonical(datasets::from_enu(out.q_eb[k], frame));
      engine::append_num(text, s.t_s[k]);
      append(text, {q.w(), q.x(), q.y(), q.z()});
      if (angle) append(text, {rad2deg(out.angle_rad[k])});
      if (a.euler) {
        const Vec3 e = quat_to_euler_zyx(q);
        append(text, {rad2deg(e.x()), rad2deg(e.y()), rad2deg(e.z())});
      }
      append_ref(text, k);
      text += '\n';
    }
    write_output(a.out, text);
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
      engine::append_num(text, s.t_s[k]);
      append(text, {out.score[k]});
      fmt::format_to(std::back_inserter(text), ",{}", out.active[k]);
      append_ref(text, k);
      if (a.inputs) append(text, {s.acc_b[k].norm(), s.gyr_b[k].norm()});
      if (with_ref) text += fmt::format(",{}", static_cast<int>(s.truth->active[k]));
      text += '\n';
    }
    write_output(a.out, text);
    return 0;
  }
  const CalibrationOutput out = apply_calibrator(a.algorithm, a.params, s, source);
  write_output(a.out, out.model_json);
  if (!out.ok) std::fprintf(stderr, "imubench: error: %s: calibration failed: %s\n", a.algorithm.c_str(), out.reason.c_str());
  return out.ok ? 0 : 1;
}

int cmd_correct(const CorrectArgs& a) {
  // One model per sensor; each must match the unit its input is read in (raw counts or SI).
  std::array<std::optional<datasets::CalibrationModelFile>, 3> models;  // by SensorKind
  for (const auto& path : a.models) {
    auto m = datasets::read_calibration_model(path);
    auto& slot = models[static_cast<std::size_t>(m.sensor)];
    if (slot)
      throw std::invalid_argument(
          fmt::format("--model {}: a {} model is already given ({})", path, sensor_kind_name(m.sensor), slot->file));
    slot = std::move(m);
  }
  const auto& acc_model = models[static_cast<std::size_t>(SensorKind::acc)];
  const auto& gyr_model = models[static_cast<std::size_t>(SensorKind::gyr)];
  const auto& mag_model = models[static_cast<std::size_t>(SensorKind::mag)];
  datasets::RecordingOptions o = a.in.options();
  o.need_acc = acc_model.has_value() || (gyr_model && gyr_model->K_ga);
  o.need_gyr = gyr_model.has_value();
  o.need_mag = mag_model.has_value();
  const auto rec = datasets::read_recording(a.input, o);
  print_warnings(rec);
  const ImuSeries& s = rec.series;
  auto check_unit = [&](const std::optional<datasets::CalibrationModelFile>& m, TriadUnits read_as, const char* flag) {
    if (!m) return;
    const bool counts = m->unit_in == "counts";
    if (counts != (read_as == TriadUnits::counts))
      throw std::invalid_argument(
          fmt::format("{}: the {} model takes {} input, but {} is read in {} ({})", m->file, sensor_kind_name(m->sensor),
                      counts ? "raw counts" : "SI", a.input, counts ? "SI" : "counts",
                      counts ? std::string(flag) + " counts reads raw counts" : std::string("give the unit with ") + flag));
  };
  check_unit(acc_model, s.units.acc, "--acc-unit");
  check_unit(gyr_model, s.units.gyr, "--gyr-unit");
  check_unit(mag_model, s.units.mag, "--mag-unit");

  // Header: the triads with their units as suffixes (what `apply` reads back without flags).
  struct Triad {
    const char* name;
    const std::vector<Vec3>* v;
    const std::optional<datasets::CalibrationModelFile>* model;
    std::string unit;
  };
  auto si_or_counts = [](TriadUnits u, const char* si) { return std::string(u == TriadUnits::counts ? "counts" : si); };
  std::vector<Triad> triads;
  if (rec.has_gyr) triads.push_back({"gyr", &s.gyr_b, &gyr_model, gyr_model ? gyr_model->unit_out : si_or_counts(s.units.gyr, "rad_s")});
  if (rec.has_acc) triads.push_back({"acc", &s.acc_b, &acc_model, acc_model ? acc_model->unit_out : si_or_counts(s.units.acc, "m_s2")});
  if (s.has_mag) triads.push_back({"mag", &s.mag_b, &mag_model, mag_model ? mag_model->unit_out : si_or_counts(s.units.mag, "ut")});
  std::vector<std::string> header{"t"};
  for (const auto& tr : triads)
    for (const char* ax : {"_x_", "_y_", "_z_"}) header.push_back(std::string(tr.name) + ax + tr.unit);
  if (!s.temp_c.empty()) header.push_back("temp_c");
  if (!s.label.empty()) header.push_back("label");
  for (const auto& n : rec.other_names) header.push_back(n);
  std::string out = engine::csv_line(header);
  std::vector<std::string> row;
  for (std::size_t k = 0; k < s.size(); ++k) {
    row.assign(1, fmt_num(s.t_s[k]));
    for (const auto& tr : triads) {
      const Vec3 v = *tr.model ? (*tr.model)->correct((*tr.v)[k], rec.has_acc ? s.acc_b[k] : Vec3::Zero()) : (*tr.v)[k];
      for (int i = 0; i < 3; ++i) row.push_back(fmt_num(v(i)));
    }
    if (!s.temp_c.empty()) row.push_back(fmt_num(s.temp_c[k]));
    if (!s.label.empty()) row.push_back(s.label[k]);
    for (const auto& c : rec.other) row.push_back(c[k]);
    out += engine::csv_line(row);
  }
  write_output(a.out, out);
  return 0;
}

}  // namespace imubench::cli
