// metric.agreement_rest (the pyshoe_vicon_opt_detection table): at each grid point's per-signal
// optimum against the reference, the marker's agreement with 1 − a stored rest channel equals the
// fraction computed here from the detector itself (a magnitude detector at its exact optimum, fsd
// at its refined threshold); a channel the recording lacks is a config error naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/registry.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/runner.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using namespace imubench;
using namespace imubench::engine;

namespace {

std::string config(const std::string& recording, const std::string& channel) {
  return "name = \"agree\"\nstudy = \"detection\"\n[source]\nkind = \"dataset\"\ndataset = \"pyshoe_vicon\"\nrecordings = [\"" + recording +
         "\"]\n[metric]\nname = \"accuracy\"\nagreement_rest = \"" + channel +
         "\"\n[[algorithm]]\nname = \"shod\"\nlabel = \"SHOD\"\nparams = { gravity_m_s2 = 9.8029 }\ngrid = { window = [5, 20] }\n"
         "[[algorithm]]\nname = \"fsd\"\nlabel = \"FSD\"\ngrid = { window = [10], hop = [5], threshold = [0.0, 4.0, 8.0] }\n";
}

std::string run(const std::string& text, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("imubench_agree_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "agree.toml") << text;
  RunOptions o;
  o.out = (dir / "run").string();
  o.quiet = true;
  o.threads = 2;
  return run_experiment((dir / "agree.toml").string(), o);
}

TEST(DetectionAgreementData, AgreementIsTheMarkersMatchWithOneMinusTheRestChannel) {
  IMUBENCH_REQUIRE_DATA("pyshoe-vicon");
  const auto ds = datasets::make_dataset("pyshoe_vicon");
  const std::string id = ds->recordings().front();
  const datasets::Recording rec = ds->load(id);
  const auto& zv = rec.channels.at("zv_vicon_opt");
  std::vector<std::uint8_t> active(zv.size());
  for (std::size_t k = 0; k < zv.size(); ++k) active[k] = zv[k] < 0.5 ? 1 : 0;

  const CsvTable t = read_csv_file((fs::path(run(config(id, "zv_vicon_opt"), "ok")) / "trials.csv").string());
  const int label = t.column("label"), params = t.column("params"), metric = t.column("metric"), value = t.column("value");
  std::map<std::string, std::map<std::string, double>> m;  // label -> metric (the per-signal optimum's row)
  std::map<std::string, std::string> ps;
  for (const auto& r : t.rows) {
    m[r[label]][r[metric]] = std::stod(r[value]);
    ps[r[label]] = r[params];
  }
  ASSERT_TRUE(m["SHOD"].count("agreement"));
  ASSERT_TRUE(m["FSD"].count("agreement"));
  auto point = [&](const std::string& text) {
    ParamSet p;
    std::size_t pos = 0;
    while (pos < text.size()) {
      const auto semi = text.find(';', pos);
      const std::string kv = text.substr(pos, semi == std::string::npos ? std::string::npos : semi - pos);
      p[kv.substr(0, kv.find('='))] = parse_param_text(kv.substr(kv.find('=') + 1));
      if (semi == std::string::npos) break;
      pos = semi + 1;
    }
    return p;
  };
  // SHOD: marker = score > the optimum's threshold, compared sample by sample.
  const auto shod = make_detector("shod", point(ps["SHOD"]));
  const std::vector<double> score = shod->score(rec.series);
  std::size_t same = 0;
  for (std::size_t k = 0; k < score.size(); ++k) same += (score[k] > m["SHOD"]["threshold"]) == (active[k] != 0);
  EXPECT_NEAR(m["SHOD"]["agreement"], static_cast<double>(same) / static_cast<double>(score.size()), 1e-15);
  // FSD: the gated recursion at its refined threshold, counted against the second marker.
  ParamSet fp = point(ps["FSD"]);
  const auto fsd = make_detector("fsd", fp);
  const Confusion c = fsd->prepare(rec.series)->sweep(active, {m["FSD"]["threshold"]}).front();
  EXPECT_NEAR(m["FSD"]["agreement"], accuracy(c), 1e-15);
  // A different reference than the one the optimum was chosen on: not the accuracy.
  EXPECT_NE(m["SHOD"]["agreement"], m["SHOD"]["accuracy"]);
}

TEST(DetectionAgreementData, AMissingChannelNamesTheKey) {
  IMUBENCH_REQUIRE_DATA("pyshoe-vicon");
  const std::string id = datasets::make_dataset("pyshoe_vicon")->recordings().front();
  try {
    run(config(id, "zv_nothing"), "missing");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("metric.agreement_rest: recording '" + id + "' has no channel 'zv_nothing'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
