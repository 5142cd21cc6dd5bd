#include "algorithms/fusion/rls.hpp"

namespace imubench {

const ParamTable<Rls::Params>& Rls::param_table() {
  static const ParamTable<Params> t{IMUBENCH_RLS_FIELDS(Params)};
  return t;
}

const ParamTable<RlsR::Params>& RlsR::param_table() {
  static const ParamTable<Params> t{IMUBENCH_RLS_FIELDS(Params), IMUBENCH_DETREND_FIELD(Params)};
  return t;
}

}  // namespace imubench
