// vqf against the authors' library (dlaidig/vqf, C++, defaults, double precision) on the nine BROAD
// trials: every sample, 9D and 6D, within 0.01 deg (the reference outputs are in
// ../shared/reference/vqf/, single-precision quaternions; see its README).
#include <gtest/gtest.h>

#include "algorithms/fusion/vqf.hpp"
#include "experiments/datasets/dataset.hpp"
#include "fusion/reference_outputs.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {
void check_against_authors(const std::string& mode, const std::string& var) {
  auto ds = datasets::make_dataset("broad");
  double worst = 0.0, mean_sum = 0.0;
  int n = 0;
  for (const auto& id : ds->recordings()) {
    const auto rec = ds->load(id);
    Vqf f(Vqf::param_table().parse({{"mode", mode}}, "vqf"));
    const FilterOutput out = f.run(rec.series, true, false);
    const Deviation d = deviation(out.q_eb, reference_quats("vqf", id, var));
    std::printf("vqf %s %s: max %.3g deg (sample %zu), mean %.3g deg over %zu samples\n", mode.c_str(), id.c_str(), d.max_deg,
                d.worst_sample, d.mean_deg, d.n);
    EXPECT_LT(d.max_deg, 0.01) << id << " sample " << d.worst_sample;
    worst = std::max(worst, d.max_deg), mean_sum += d.mean_deg, ++n;
  }
  EXPECT_EQ(n, 9);
  std::printf("vqf %s: largest deviation %.3g deg, mean of the trial means %.3g deg\n", mode.c_str(), worst, mean_sum / n);
}
}  // namespace

TEST(VqfReferenceData, Marg9dEqualsTheAuthorsLibraryWithin0p01DegEverySample) {
  IMUBENCH_REQUIRE_REFERENCE("vqf");
  check_against_authors("9d", "quat9d");
}

TEST(VqfReferenceData, Imu6dEqualsTheAuthorsLibraryWithin0p01DegEverySample) {
  IMUBENCH_REQUIRE_REFERENCE("vqf");
  check_against_authors("6d", "quat6d");
}
