// `import imubench`: the registry with its parameter docs, any filter, detector or calibrator on
// NumPy arrays with parameters by name, and the studies' metrics (algorithms/core/*_metrics).
// Everything goes through algorithms/registry.hpp and algorithms/core, so a result equals the
// CLI's `imubench apply` bit for bit on the same samples (python/tests/test_imubench.py checks it).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <stdexcept>

#include "algorithms/calibration/session.hpp"
#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/core/orientation_metrics.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"
#include "experiments/datasets/generic_recording.hpp"

namespace py = pybind11;
using namespace imubench;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<Vec3> triad(const std::optional<Array>& a, std::size_t n, const char* name) {
  if (!a) return {};
  const auto r = a->unchecked<2>();
  if (r.ndim() != 2 || static_cast<std::size_t>(r.shape(0)) != n || r.shape(1) != 3)
    throw std::invalid_argument(std::string(name) + ": expected an array of shape (N, 3) with N = len(t)");
  std::vector<Vec3> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = Vec3(r(k, 0), r(k, 1), r(k, 2));
  return v;
}

// The series the CLI would build from the same columns (SI), fs from the median step unless given.
ImuSeries series(const Array& t, const std::optional<Array>& gyr, const std::optional<Array>& acc, const std::optional<Array>& mag,
                 std::optional<double> fs_hz, const std::optional<std::vector<std::string>>& label = std::nullopt) {
  ImuSeries s;
  const auto tt = t.unchecked<1>();
  for (py::ssize_t k = 0; k < tt.shape(0); ++k) s.t_s.push_back(tt(k));
  const std::size_t n = s.t_s.size();
  s.gyr_b = triad(gyr, n, "gyr");
  s.acc_b = triad(acc, n, "acc");
  s.mag_b = triad(mag, n, "mag");
  s.has_mag = mag.has_value();
  s.fs_hz = fs_hz ? *fs_hz : datasets::rate_from_times(s.t_s);
  if (label) {
    if (label->size() != n) throw std::invalid_argument("label: expected one string per sample");
    s.label = *label;
  }
  s.source = "python";
  return s;
}

ParamSet params_of(const py::kwargs& kw) {
  ParamSet ps;
  for (const auto& [k, v] : kw) {
    const std::string name = py::cast<std::string>(k);
    if (py::isinstance<py::bool_>(v))
      ps[name] = v.cast<bool>();
    else if (py::isinstance<py::int_>(v))
      ps[name] = v.cast<std::int64_t>();
    else if (py::isinstance<py::float_>(v))
      ps[name] = v.cast<double>();
    else if (py::isinstance<py::str>(v))
      ps[name] = v.cast<std::string>();
    else
      throw std::invalid_argument("parameter " + name + ": expected bool, int, float or str");
  }
  return ps;
}

py::object value(const ParamValue& v) {
  return std::visit([](const auto& x) { return py::cast(x); }, v);
}

py::array_t<double> column(const std::vector<double>& v) { return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data()); }

py::array_t<double> matrix(const Mat3& m) {
  py::array_t<double> a({3, 3});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return a;
}

std::vector<Quat> quaternions(const Array& q, const char* name) {
  const auto r = q.unchecked<2>();
  if (r.ndim() != 2 || r.shape(1) != 4) throw std::invalid_argument(std::string(name) + ": expected an array of shape (N, 4), w x y z");
  std::vector<Quat> out(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t k = 0; k < r.shape(0); ++k) out[static_cast<std::size_t>(k)] = Quat(r(k, 0), r(k, 1), r(k, 2), r(k, 3));
  return out;
}

std::vector<std::uint8_t> flags(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  const auto r = a.unchecked<1>();
  std::vector<std::uint8_t> out(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t k = 0; k < r.shape(0); ++k) out[static_cast<std::size_t>(k)] = r(k) != 0.0;
  return out;
}

}  // namespace

PYBIND11_MODULE(imubench, m) {
  m.doc() = "imubench: filters, detectors and calibrators for magnetic and inertial sensors, and their metrics";

  m.def(
      "algorithms",
      [](std::optional<std::string> family) {
        py::list out;
        for (const auto& a : imubench::algorithms()) {
          if (family && *family != family_name(a.family)) continue;
          py::list params;
          for (const auto& p : a.params) {
            py::dict d;
            d["name"] = p.name;
            d["type"] = p.type == ParamType::boolean   ? "bool"
                        : p.type == ParamType::integer ? "int"
                        : p.type == ParamType::real    ? "real"
                                                       : "choice";
            d["default"] = value(p.default_value);
            d["min"] = p.min;
            d["max"] = p.max;
            d["choices"] = p.choices;
            d["unit"] = p.unit;
            d["doc"] = p.doc;
            params.append(d);
          }
          py::dict d;
          d["name"] = a.name;
          d["family"] = family_name(a.family);
          d["description"] = a.description;
          d["params"] = params;
          out.append(d);
        }
        return out;
      },
      py::arg("family") = py::none(), "Registered algorithms (family: 'filter', 'detector' or 'calibrator') with their parameters.");

  m.def(
      "filter",
      [](const std::string& name, const Array& t, const Array& gyr, const Array& acc, std::optional<Array> mag, std::optional<double> fs_hz,
         const py::kwargs& kw) {
        const ImuSeries s = series(t, gyr, acc, mag, fs_hz);
        const FilterOutput out = make_filter(name, params_of(kw))->run(s);
        py::array_t<double> q({static_cast<py::ssize_t>(out.q_eb.size()), py::ssize_t{4}});
        auto r = q.mutable_unchecked<2>();
        for (std::size_t k = 0; k < out.q_eb.size(); ++k) {
          const Quat c = quat_canonical(out.q_eb[k]);  // w >= 0, as `imubench apply` writes it
          r(k, 0) = c.w(), r(k, 1) = c.x(), r(k, 2) = c.y(), r(k, 3) = c.z();
        }
        std::vector<double> angle_deg;
        for (double a : out.angle_rad) angle_deg.push_back(rad2deg(a));
        py::dict d;
        d["q"] = q;
        d["angle_deg"] = column(angle_deg);
        return d;
      },
      py::arg("name"), py::arg("t"), py::arg("gyr"), py::arg("acc"), py::arg("mag") = py::none(), py::arg("fs_hz") = py::none(),
      "Run a filter: t (N,) s, gyr (N,3) rad/s, acc (N,3) m/s^2, mag (N,3) uT; parameters by name. Returns q (N,4: w x y z, "
      "q_eb, ENU) and angle_deg (N,).");

  m.def(
      "detect",
      [](const std::string& name, const Array& t, const Array& gyr, const Array& acc, std::optional<Array> mag, std::optional<double> fs_hz,
         const py::kwargs& kw) {
        const ImuSeries s = series(t, gyr, acc, mag, fs_hz);
        const DetectorOutput out = make_detector(name, params_of(kw))->run(s);
        std::vector<double> active(out.active.begin(), out.active.end());
        py::dict d;
        d["score"] = column(out.score);
        d["active"] = column(active);
        return d;
      },
      py::arg("name"), py::arg("t"), py::arg("gyr"), py::arg("acc"), py::arg("mag") = py::none(), py::arg("fs_hz") = py::none(),
      "Run a detector (inputs as filter()). Returns score (N,) and active (N,: 0/1).");

  m.def(
      "calibrate",
      [](const std::string& name, const Array& t, std::optional<Array> gyr, std::optional<Array> acc, std::optional<Array> mag,
         std::optional<std::vector<std::string>> label, std::optional<double> fs_hz, const py::kwargs& kw) {
        const ImuSeries s = series(t, gyr, acc, mag, fs_hz, label);
        auto cal = make_calibrator(name, params_of(kw));
        const CalibResult r = cal->calibrate(session_from_series(s, cal->sensor()));
        py::dict d;
        d["sensor"] = sensor_kind_name(cal->sensor());
        d["A"] = matrix(r.model.A);
        d["b"] = column({r.model.b(0), r.model.b(1), r.model.b(2)});
        d["valid"] = r.model.valid && !r.status.is_failed();
        d["status"] = r.status.str();
        d["message"] = r.status.message;
        py::dict extra;
        for (const auto& [k, v] : r.extra) extra[py::str(k)] = column(v);
        d["extra"] = extra;
        return d;
      },
      py::arg("name"), py::arg("t"), py::arg("gyr") = py::none(), py::arg("acc") = py::none(), py::arg("mag") = py::none(),
      py::arg("label") = py::none(), py::arg("fs_hz") = py::none(),
      "Run a calibrator on a session (poses from `label`, else detected static intervals). Returns A, b (y = A u + b), valid, status.");

  m.def(
      "score_orientation",
      [](const Array& q_est, const Array& q_ref, std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>> mask,
         bool remove_heading_offset, std::size_t n0) {
        const auto e = quaternions(q_est, "q_est"), r = quaternions(q_ref, "q_ref");
        if (e.size() != r.size()) throw std::invalid_argument("q_est and q_ref have different lengths");
        const OrientationRmse o = broad_rmse(e, r, mask ? flags(*mask) : std::vector<std::uint8_t>{}, remove_heading_offset, n0);
        py::dict d;
        d["total_rmse_deg"] = o.total_deg;
        d["heading_rmse_deg"] = o.heading_deg;
        d["inclination_rmse_deg"] = o.inclination_deg;
        d["samples"] = o.samples;
        return d;
      },
      py::arg("q_est"), py::arg("q_ref"), py::arg("mask") = py::none(), py::arg("remove_heading_offset") = false, py::arg("n0") = 0,
      "BROAD errors (Laidig et al. 2021) of q_est against q_ref (both (N,4) w x y z, q_eb ENU) over mask != 0 from sample n0.");

  m.def(
      "score_angle",
      [](const Array& est_deg, const Array& ref_deg, std::size_t n0) {
        std::vector<double> e, r;
        for (double x : std::vector<double>(est_deg.data(), est_deg.data() + est_deg.size())) e.push_back(deg2rad(x));
        for (double x : std::vector<double>(ref_deg.data(), ref_deg.data() + ref_deg.size())) r.push_back(deg2rad(x));
        if (e.size() != r.size()) throw std::invalid_argument("est_deg and ref_deg have different lengths");
        return angle_rmse_deg(e, r, n0);
      },
      py::arg("est_deg"), py::arg("ref_deg"), py::arg("n0") = 0, "RMSE (deg) of a 1-D angle from sample n0; NaN references skipped.");

  m.def(
      "score_detection",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& active,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& reference, std::optional<Array> score) {
        const auto a = flags(active), r = flags(reference);
        const DetectionMetrics dm = detection_metrics(confusion(a, r));
        py::dict d;
        d["accuracy"] = dm.accuracy;
        d["f1"] = dm.f1;
        d["tpr"] = dm.tpr;
        d["fpr"] = dm.fpr;
        d["correlation"] = dm.correlation;
        if (score) d["auc"] = auc_mann_whitney(std::vector<double>(score->data(), score->data() + score->size()), r);
        return d;
      },
      py::arg("active"), py::arg("reference"), py::arg("score") = py::none(),
      "Accuracy, F1, TPR, FPR, correlation of a 0/1 marker against the reference; AUC (Mann-Whitney) of a score.");
}
