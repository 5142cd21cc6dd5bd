#include "algorithms/fusion/qrdrls.hpp"

namespace imubench {

const ParamTable<QrdRls::Params>& QrdRls::param_table() {
  static const ParamTable<Params> t{IMUBENCH_RLS_FIELDS(Params)};
  return t;
}

const ParamTable<QrdRlsR::Params>& QrdRlsR::param_table() {
  static const ParamTable<Params> t{IMUBENCH_RLS_FIELDS(Params), IMUBENCH_DETREND_FIELD(Params)};
  return t;
}

}  // namespace imubench
