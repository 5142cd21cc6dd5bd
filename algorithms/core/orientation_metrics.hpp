// Orientation metrics (docs/studies/orientation.md#common-conventions, #broad).
//   1-D: RMSE in degrees of an angle estimate against a reference over samples n ≥ n0 (warm-up),
//        NaN reference samples skipped.
//   3-D: the BROAD errors (Laidig et al. 2021): q_e = q_est ⊗ q_ref⁻¹, total / heading / inclination
//        RMS in degrees over the samples with movement = 1 (all samples when the mask is empty),
//        NaN reference samples skipped; optional removal of a constant heading offset for 6D filters.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "algorithms/core/types.hpp"

namespace imubench {

/// RMSE (deg) of est_rad against ref_rad over k ≥ n0; NaN references skipped; NaN when no sample counts.
double angle_rmse_deg(const std::vector<double>& est_rad, const std::vector<double>& ref_rad, std::size_t n0);

struct OrientationRmse {
  double total_deg = 0.0, heading_deg = 0.0, inclination_deg = 0.0;
  std::size_t samples = 0;
};

/// BROAD RMS errors over samples k ≥ n0 with mask[k] != 0 (empty mask: all). When remove_heading_offset,
/// the circular mean δ of the signed heading error 2 atan2(z_e, w_e) (w_e ≥ 0) is removed first:
/// q_est ← q_z(−δ) ⊗ q_est (6D filters; acausal, docs/studies/orientation.md#broad).
OrientationRmse broad_rmse(const std::vector<Quat>& q_est, const std::vector<Quat>& q_ref,
                           const std::vector<std::uint8_t>& mask, bool remove_heading_offset = false,
                           std::size_t n0 = 0);

}  // namespace imubench
