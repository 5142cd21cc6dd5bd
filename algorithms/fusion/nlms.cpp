#include "algorithms/fusion/nlms.hpp"

namespace imubench {

const ParamTable<Nlms::Params>& Nlms::param_table() {
  static const ParamTable<Params> t{IMUBENCH_LMS_FIELDS(Params)};
  return t;
}

const ParamTable<NlmsR::Params>& NlmsR::param_table() {
  static const ParamTable<Params> t{IMUBENCH_LMS_FIELDS(Params), IMUBENCH_DETREND_FIELD(Params)};
  return t;
}

}  // namespace imubench
