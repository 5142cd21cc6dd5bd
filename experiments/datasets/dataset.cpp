#include "experiments/datasets/dataset.hpp"

#include <functional>
#include <stdexcept>
#include <utility>

#include "experiments/datasets/broad.hpp"
#include "experiments/datasets/calibration_sessions.hpp"
#include "experiments/datasets/data_root.hpp"
#include "experiments/datasets/folder_dataset.hpp"
#include "experiments/datasets/pyshoe_vicon.hpp"
#include "experiments/datasets/wagyromag_rig.hpp"

namespace imubench::datasets {
namespace {

using Factory = std::function<std::unique_ptr<Dataset>()>;

const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> f = {
      {"wagyromag_rig", [] { return make_wagyromag_rig_dataset(false); }},
      {"wagyromag_rig_inmed2014", [] { return make_wagyromag_rig_dataset(false, RigFirstRow::drop); }},
      {"wagyromag_rig_raw", [] { return make_wagyromag_rig_dataset(true); }},
      {"broad", [] { return make_broad_dataset(); }},
      {"pyshoe_vicon", [] { return make_pyshoe_vicon_dataset(); }},
      {"imucal_ferraris", [] { return make_imucal_ferraris_dataset(); }},
      {"imu_tk_xsens", [] { return make_imu_tk_xsens_dataset(); }},
      {"sunsided_sphere", [] { return make_sunsided_sphere_dataset(); }},
      {"ck_tumble", [] { return make_ck_tumble_dataset(); }},
  };
  return f;
}

}  // namespace

std::unique_ptr<Dataset> make_dataset(const std::string& name) {
  if (name.rfind(kFolderDatasetPrefix, 0) == 0) {
    const std::filesystem::path p = name.substr(std::string(kFolderDatasetPrefix).size());
    if (p.empty()) throw std::invalid_argument("dataset \"" + name + "\": give a folder, folder:PATH");
    return make_folder_dataset(p.is_absolute() ? p : require_data_root("dataset " + name) / p);
  }
  for (const auto& [n, f] : factories())
    if (n == name) return f();
  std::string known;
  for (const auto& n : dataset_names()) {
    if (!known.empty()) known += ", ";
    known += n;
  }
  throw std::invalid_argument("unknown dataset \"" + name + "\" (known: " + known + ", or folder:PATH with a dataset.toml)");
}

std::vector<std::string> dataset_names() {
  std::vector<std::string> out;
  for (const auto& [n, f] : factories()) out.push_back(n);
  return out;
}

}  // namespace imubench::datasets
