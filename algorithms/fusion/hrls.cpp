#include "algorithms/fusion/hrls.hpp"

namespace imubench {

const ParamTable<Hrls::Params>& Hrls::param_table() {
  static const ParamTable<Params> t{IMUBENCH_RLS_FIELDS(Params)};
  return t;
}

const ParamTable<HrlsR::Params>& HrlsR::param_table() {
  static const ParamTable<Params> t{IMUBENCH_RLS_FIELDS(Params), IMUBENCH_DETREND_FIELD(Params)};
  return t;
}

}  // namespace imubench
