#include "algorithms/fusion/lms.hpp"

namespace imubench {

const ParamTable<Lms::Params>& Lms::param_table() {
  static const ParamTable<Params> t{IMUBENCH_LMS_FIELDS(Params)};
  return t;
}

const ParamTable<LmsR::Params>& LmsR::param_table() {
  static const ParamTable<Params> t{IMUBENCH_LMS_FIELDS(Params), IMUBENCH_DETREND_FIELD(Params)};
  return t;
}

}  // namespace imubench
