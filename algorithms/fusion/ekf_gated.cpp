#include "algorithms/fusion/ekf_gated.hpp"

namespace imubench {

const ParamTable<EkfGated::Params>& EkfGated::param_table() {
  static const ParamTable<Params> t{IMUBENCH_EKF_COMMON_FIELDS(Params), IMUBENCH_EKF_GATED_FIELDS(Params),
                                    IMUBENCH_MARKER_FIELDS(Params)};
  return t;
}

}  // namespace imubench
