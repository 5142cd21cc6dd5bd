// frd (reconstruction, docs/studies/detection.md#filter-rectify-detect-frd): Butterworth sections
// at their cut-off and the zero-phase filtering.
#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/core/conventions.hpp"
#include "algorithms/detection/butterworth.hpp"
#include "algorithms/registry.hpp"
#include "detection/detection_signals.hpp"

namespace imubench {
namespace {

using detection::butterworth_sos;
using detection::sos_filtfilt;
using detection::sos_response;

TEST(Frd, SinglePassIsMinus3dBAtCutoffWithin005) {
  for (double fs : {40.0, 200.0, 285.714})
    for (int order : {1, 2, 3, 4, 6})
      for (double fc : {0.1, 0.3, 1.0, 5.0})
        for (const detection::Pass pass : {detection::Pass::low, detection::Pass::high}) {
          const std::string type = pass == detection::Pass::low ? "lowpass" : "highpass";
          const auto sos = butterworth_sos(order, fc, fs, pass);
          const double db = 20.0 * std::log10(std::abs(sos_response(sos, fc, fs)));
          EXPECT_NEAR(db, -3.0103, 0.05) << type << " order " << order << " fc " << fc << " fs " << fs;
          // pass band and stop band
          const double f_pass = pass == detection::Pass::low ? fc / 50 : std::min(0.45 * fs, fc * 50);
          EXPECT_NEAR(std::abs(sos_response(sos, f_pass, fs)), 1.0, 5e-3) << type;  // first order at 3.6 fc: 0.998
        }
}

TEST(Frd, ZeroPhaseKeepsAPassBandSinusoidInPlaceTo1e3) {
  const double fs = 40, f = 0.2;
  std::vector<double> x(2000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::sin(2 * kPi * f * static_cast<double>(k) / fs);
  const auto y = sos_filtfilt(butterworth_sos(2, 2.0, fs, detection::Pass::low), x);
  for (std::size_t k = 200; k < 1800; ++k) ASSERT_NEAR(y[k], x[k], 1e-3) << k;
}

TEST(Frd, ConstantInputGivesZeroScoreTo1e9) {
  const auto s = test::constant_gravity(400, Vec3(0, 0.3, 0.9));
  for (double v : make_detector("frd")->score(s)) ASSERT_NEAR(v, 0.0, 1e-9);
}

TEST(Frd, RejectsCutoffAboveNyquist) {
  const auto s = test::constant_gravity(100, Vec3(0, 0, 1), 4.0);
  EXPECT_THROW(make_detector("frd", {{"lp_hz", 3.0}})->score(s), std::invalid_argument);
}

}  // namespace
}  // namespace imubench
