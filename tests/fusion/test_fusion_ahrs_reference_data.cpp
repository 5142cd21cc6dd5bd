// fusion_ahrs against x-io Technologies' Fusion library (FusionAhrs at its defaults: gain 0.5,
// rejection off, the approximate inverse square root; single precision) on the nine BROAD trials:
// every sample within 0.05 deg (the library's outputs are in ../shared/reference/fusion/; see its
// README for the inputs and the NWU -> ENU conversion).
#include <gtest/gtest.h>

#include "algorithms/fusion/fusion_ahrs.hpp"
#include "experiments/datasets/dataset.hpp"
#include "fusion/reference_outputs.hpp"

using namespace imubench;
using namespace imubench::test;

TEST(FusionAhrsReferenceData, DefaultsEqualXioLibraryWithin0p05DegEverySample) {
  IMUBENCH_REQUIRE_REFERENCE("fusion");
  auto ds = datasets::make_dataset("broad");
  double worst = 0.0, mean_sum = 0.0;
  int n = 0;
  for (const auto& id : ds->recordings()) {
    FusionAhrs f({});
    const FilterOutput out = f.run(ds->load(id).series, true, false);
    const Deviation d = deviation(out.q_eb, reference_quats("fusion", id, "quat"));
    std::printf("fusion_ahrs %s: max %.3g deg (sample %zu), mean %.3g deg over %zu samples\n", id.c_str(), d.max_deg, d.worst_sample,
                d.mean_deg, d.n);
    EXPECT_LT(d.max_deg, 0.05) << id << " sample " << d.worst_sample;
    worst = std::max(worst, d.max_deg), mean_sum += d.mean_deg, ++n;
  }
  EXPECT_EQ(n, 9);
  std::printf("fusion_ahrs: largest deviation %.3g deg, mean of the trial means %.3g deg\n", worst, mean_sum / n);
}

// The library's default normalisation is part of its behaviour: with the exact inverse square root
// the outputs depart from the library's by up to 0.1 deg (mean 0.01-0.02 deg per trial, measured),
// a hundred times the approximate form's mean deviation.
TEST(FusionAhrsReferenceData, ExactInverseSqrtDepartsFurtherFromTheLibrary) {
  IMUBENCH_REQUIRE_REFERENCE("fusion");
  auto ds = datasets::make_dataset("broad");
  const std::string id = ds->recordings().front();
  const auto rec = ds->load(id);
  const auto ref = reference_quats("fusion", id, "quat");
  FusionAhrs::Params exact;
  exact.inverse_sqrt = FusionAhrs::Params::InverseSqrt::exact;
  const Deviation a = deviation(FusionAhrs({}).run(rec.series, true, false).q_eb, ref);
  const Deviation e = deviation(FusionAhrs(exact).run(rec.series, true, false).q_eb, ref);
  std::printf("fusion_ahrs %s: approximate max %.3g mean %.3g, exact max %.3g mean %.3g deg\n", id.c_str(), a.max_deg, a.mean_deg,
              e.max_deg, e.mean_deg);
  EXPECT_GT(e.mean_deg, 2.0 * a.mean_deg);
}
