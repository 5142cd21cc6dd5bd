#include <gtest/gtest.h>
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"
using namespace imubench; using namespace imubench::test;
TEST(X, Diff) {
  SignalOptions o; o.fs_hz = 40.0; o.duration_s = 60.0; o.acc_noise_m_s2 = 0.2; o.gyr_noise_rad_s = deg2rad(0.5);
  o.gyr_bias_rad_s = Vec3(0, deg2rad(0.3), 0); o.mag = false;
  auto th = [](double t) { return deg2rad(20.0 * std::sin(0.6 * t) + (t > 30 ? 30.0 * std::sin(6.0 * t) : 0.0)); };
  auto dth = [](double t) { return deg2rad(12.0 * std::cos(0.6 * t) + (t > 30 ? 180.0 * std::cos(6.0 * t) : 0.0)); };
  ImuSeries s = make_rotation_series([&](double t) { return Quat(Eigen::AngleAxisd(th(t), Vec3::UnitY())); }, [&](double t) { return Vec3(0, dth(t), 0); }, o);
  for (int L : {1,5,20}) for (double lam : {0.99,1.0}) {
    ParamSet ps{{"L", std::int64_t{L}}, {"lambda", lam}, {"delta", 10.0}};
    auto r = make_filter("rls", ps)->run(s), h = make_filter("hrls", ps)->run(s), q = make_filter("qrdrls", ps)->run(s);
    double mrh=0,mrq=0,mhq=0; std::size_t at=0;
    for (size_t k=0;k<s.size();++k){ double a=std::abs(r.angle_rad[k]-h.angle_rad[k]); if(a>mrh){mrh=a;at=k;} mrq=std::max(mrq,std::abs(r.angle_rad[k]-q.angle_rad[k])); mhq=std::max(mhq,std::abs(h.angle_rad[k]-q.angle_rad[k]));}
    printf("L=%d lam=%g rh=%.3g rq=%.3g hq=%.3g at=%zu\n",L,lam,rad2deg(mrh),rad2deg(mrq),rad2deg(mhq),at);
  }
}
