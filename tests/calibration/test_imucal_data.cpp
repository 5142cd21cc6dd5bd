// Real-data regression (docs/studies/calibration.md#tests, item 4): ferraris1995 with compat =
// "imucal" on imucal's annotated_session.csv against the reference/example_cal.json shipped with
// imucal.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "algorithms/calibration/ferraris1995.hpp"
#include "algorithms/registry.hpp"
#include "support/test_support.hpp"

namespace imubench {
namespace {

// part,samples,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z -> sessions (acc first, as the file).
void read_session(const std::filesystem::path& path, CalibSession& gyr) {
  std::ifstream in(path);
  ASSERT_TRUE(in.good()) << path;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> labels;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f;
    std::vector<std::string> v;
    while (std::getline(ss, f, ',')) v.push_back(f);
    ASSERT_EQ(v.size(), 8u) << line;
    labels.push_back(v[0]);
    gyr.acc_y.emplace_back(std::stod(v[2]), std::stod(v[3]), std::stod(v[4]));
    gyr.y.emplace_back(std::stod(v[5]), std::stod(v[6]), std::stod(v[7]));
    gyr.t_s.push_back(static_cast<double>(gyr.t_s.size()) / 204.8);
  }
  std::size_t i = 0;
  while (i < labels.size()) {
    std::size_t j = i;
    while (j < labels.size() && labels[j] == labels[i]) ++j;
    if (labels[i].size() == 3) {
      StaticPose p;
      p.begin = i;
      p.end = j;
      p.label = labels[i];
      gyr.poses.push_back(p);
    } else {
      RotationSection r;
      r.begin = i;
      r.end = j;
      r.label = labels[i];
      gyr.rotations.push_back(r);
    }
    i = j;
  }
  gyr.kind = SensorKind::gyr;
  gyr.unit_in = "counts";
  gyr.ref_norm = 9.81;
}

// The seven fields of example_cal.json (a tiny reader for its fixed layout of numbers).
std::map<std::string, std::vector<double>> read_reference(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  std::map<std::string, std::vector<double>> out;
  for (const char* key : {"K_a", "R_a", "b_a", "K_g", "R_g", "K_ga", "b_g"}) {
    const std::string k = std::string("\"") + key + "\"";
    std::size_t p = s.find(k);
    if (p == std::string::npos) continue;
    p = s.find('[', p);
    int depth = 0;
    std::size_t e = p;
    for (; e < s.size(); ++e) {
      if (s[e] == '[') ++depth;
      if (s[e] == ']' && --depth == 0) break;
    }
    std::string body = s.substr(p, e - p + 1);
    for (char& c : body)
      if (c == '[' || c == ']' || c == ',' || c == '\n') c = ' ';
    std::stringstream bs(body);
    double x;
    while (bs >> x) out[key].push_back(x);
  }
  return out;
}

double max_rel(const Mat3& m, const std::vector<double>& ref) {
  double mx = 0.0, err = 0.0;
  for (double v : ref) mx = std::max(mx, std::abs(v));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) err = std::max(err, std::abs(m(i, j) - ref[static_cast<std::size_t>(3 * i + j)]));
  return err / mx;
}

double max_rel(const Vec3& v, const std::vector<double>& ref) {
  double mx = 0.0, err = 0.0;
  for (int i = 0; i < 3; ++i) {
    mx = std::max(mx, std::abs(ref[static_cast<std::size_t>(i)]));
    err = std::max(err, std::abs(v(i) - ref[static_cast<std::size_t>(i)]));
  }
  return err / mx;
}

TEST(ImucalFerrarisData, ReproducesExampleCalTo1e9) {
  IMUBENCH_REQUIRE_DATA("calibration/imucal-ferraris/annotated_session.csv");
  const auto dir = test::data_root() / "calibration/imucal-ferraris";
  CalibSession s;
  read_session(dir / "annotated_session.csv", s);
  ASSERT_EQ(s.y.size(), 9414u);
  const auto ref = read_reference(dir / "reference/example_cal.json");
  ASSERT_EQ(ref.size(), 7u);
  const CalibResult r = make_calibrator("ferraris1995", {{"sensor", std::string("gyr")}, {"compat", std::string("imucal")},
                                                          {"fs_hz", 204.8}})
                            ->calibrate(s);
  ASSERT_TRUE(r.ferraris.has_value()) << r.status.message;
  const FerrarisForm& f = *r.ferraris;
  const double tol = 1e-9;
  EXPECT_LT(max_rel(f.K_a, ref.at("K_a")), tol);
  EXPECT_LT(max_rel(f.R_a, ref.at("R_a")), tol);
  EXPECT_LT(max_rel(f.b_a, ref.at("b_a")), tol);
  EXPECT_LT(max_rel(f.K_g, ref.at("K_g")), tol);
  EXPECT_LT(max_rel(f.R_g, ref.at("R_g")), tol);
  EXPECT_LT(max_rel(f.K_ga, ref.at("K_ga")), tol);
  EXPECT_LT(max_rel(f.b_g, ref.at("b_g")), tol);
  std::printf("imucal regression: max rel K_a %.2e R_a %.2e b_a %.2e K_g %.2e R_g %.2e K_ga %.2e b_g %.2e\n",
              max_rel(f.K_a, ref.at("K_a")), max_rel(f.R_a, ref.at("R_a")), max_rel(f.b_a, ref.at("b_a")),
              max_rel(f.K_g, ref.at("K_g")), max_rel(f.R_g, ref.at("R_g")), max_rel(f.K_ga, ref.at("K_ga")),
              max_rel(f.b_g, ref.at("b_g")));
  // imucal's R_g is improper (Θ = -360 against positive rotations): kept in the form, model failed.
  EXPECT_TRUE(r.status.is_failed());
  EXPECT_EQ(r.status.code, "improper_axes");
  EXPECT_FALSE(r.model.valid);
}

TEST(ImucalFerrarisData, DefaultSignFromDataGivesAProperGyroModel) {
  IMUBENCH_REQUIRE_DATA("calibration/imucal-ferraris/annotated_session.csv");
  CalibSession s;
  read_session(test::data_root() / "calibration/imucal-ferraris/annotated_session.csv", s);
  const CalibResult r = make_calibrator("ferraris1995", {{"sensor", std::string("gyr")}})->calibrate(s);
  ASSERT_TRUE(r.status.is_ok()) << r.status.code << " " << r.status.message;
  EXPECT_TRUE(r.model.valid);
  EXPECT_GT(r.ferraris->R_g.determinant(), 0.99);
}

}  // namespace
}  // namespace imubench
