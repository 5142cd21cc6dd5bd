// MODEL.json as `correct` and `score` read it (issue 16, reproducer 10): a singular or non-finite
// model is refused, JSON errors name the file and line, K_ga is applied; and the earth frames of
// the CLI's quaternion input and output.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "experiments/datasets/calibration_model.hpp"
#include "experiments/datasets/earth_frame.hpp"

namespace ds = imubench::datasets;
using imubench::Quat;
using imubench::Vec3;

namespace {

std::string model(const std::string& A, const std::string& b = "[0.1, -0.2, 0.3]", const std::string& tail = "") {
  return R"({"sensor": "acc", "valid": true, "status": "ok", "unit_in": "si", "unit_out": "m_s2", "A": )" + A + R"(, "b": )" + b + tail +
         "}";
}

std::string error_of(const std::string& text) {
  try {
    (void)ds::parse_calibration_model(text, "m.json");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

}  // namespace

TEST(CalibrationModel, CorrectsWithTheInverseAndKga) {
  const auto m = ds::parse_calibration_model(model("[[2, 0, 0], [0, 4, 0], [0, 0, 0.5]]"), "m.json");
  const Vec3 u = m.correct(Vec3(2.1, 3.8, 0.8), Vec3::Zero());
  EXPECT_NEAR(u.x(), 1.0, 1e-15);
  EXPECT_NEAR(u.y(), 1.0, 1e-15);
  EXPECT_NEAR(u.z(), 1.0, 1e-15);
  const std::string g = R"({"sensor": "gyr", "valid": true, "status": "ok", "A": [[1,0,0],[0,1,0],[0,0,1]], "b": [0,0,0],
                           "extra": {"K_ga": [[0.01,0,0],[0,0,0],[0,0,0]]}})";
  const auto mg = ds::parse_calibration_model(g, "g.json");
  ASSERT_TRUE(mg.K_ga.has_value());
  EXPECT_NEAR(mg.correct(Vec3(1.0, 0, 0), Vec3(10.0, 0, 0)).x(), 0.9, 1e-15);
}

TEST(CalibrationModel, SingularNonFiniteFailedAndMalformedModelsAreRefused) {
  EXPECT_HAS(error_of(model("[[1, 0, 0], [0, 1, 0], [0, 0, 0]]")), "m.json: A is singular or ill-conditioned");
  EXPECT_HAS(error_of(model("[[1, 0, 0], [0, 1, 0], [0, 0, 1e-12]]")), "condition number above 1e+08");
  EXPECT_HAS(error_of(model("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]", "[0, 1e999, 0]")), "m.json: invalid JSON");
  EXPECT_HAS(error_of(model("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]", "[0, NaN, 0]")), "m.json:1: invalid JSON");
  EXPECT_HAS(error_of(model("[[1, 0, 0], [0, \"x\", 0], [0, 0, 1]]")), "A[1][1] must be a number");
  EXPECT_HAS(error_of(model("[[1, 0, 0], [0, 1, 0]]")), "\"A\" must be a 3x3 array");
  EXPECT_HAS(error_of("{\n  \"sensor\": \"acc\",\n  \"A\": [1, 2,\n}"), "m.json:4: invalid JSON");
  EXPECT_HAS(error_of(R"({"sensor": "acc", "valid": false, "status": "failed{too_few_poses}", "A": [], "b": []})"),
             "the model is not valid (status failed{too_few_poses})");
  EXPECT_HAS(error_of(model("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]", "[0, 0, 0]", R"(, "extra": {"temp_bias": [1]})")),
             "extra term \"temp_bias\" is not supported");
  EXPECT_HAS(error_of(R"({"sensor": "baro", "valid": true, "A": [], "b": []})"), "\"sensor\": unknown sensor 'baro'");
}

TEST(EarthFrame, NedAndNwuAreFixedRotationsOfEnu) {
  // A body with its x axis pointing north (yaw 90 deg in ENU): in NED x points along +x (north), in
  // NWU too; the gravity direction (ENU -z, NED +z) follows.
  const Quat q_eb = imubench::quat_from_euler_zyx(0.0, 0.0, imubench::kPi / 2);
  for (auto f : {ds::EarthFrame::ned, ds::EarthFrame::nwu}) {
    const Quat q = ds::from_enu(q_eb, f);
    EXPECT_NEAR((q * Vec3::UnitX() - Vec3::UnitX()).norm(), 0.0, 1e-15) << ds::frame_name(f);
    EXPECT_NEAR(imubench::quat_angle_between(ds::to_enu(q, f), q_eb), 0.0, 1e-15);
  }
  EXPECT_NEAR((ds::from_enu(Quat::Identity(), ds::EarthFrame::ned) * Vec3::UnitZ() + Vec3::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((ds::enu_to(ds::EarthFrame::nwu) * Vec3::UnitX() + Vec3::UnitY()).norm(), 0.0, 1e-15);  // east is -y (west)
  EXPECT_EQ(ds::parse_earth_frame("ned"), ds::EarthFrame::ned);
  EXPECT_THROW((void)ds::parse_earth_frame("xyz"), std::invalid_argument);
}
