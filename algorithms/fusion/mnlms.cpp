#include "algorithms/fusion/mnlms.hpp"

namespace imubench {

const ParamTable<Mnlms::Params>& Mnlms::param_table() {
  static const ParamTable<Params> t{IMUBENCH_LMS_FIELDS(Params)};
  return t;
}

const ParamTable<MnlmsR::Params>& MnlmsR::param_table() {
  static const ParamTable<Params> t{IMUBENCH_LMS_FIELDS(Params), IMUBENCH_DETREND_FIELD(Params)};
  return t;
}

}  // namespace imubench
