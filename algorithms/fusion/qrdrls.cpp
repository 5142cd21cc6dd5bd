#include "algorithms/fusion/qrdrls.hpp"

namespace imubench {

template class AdaptiveMember<AdaptiveKind::qrdrls, false, QrdRlsParams>;
template class AdaptiveMember<AdaptiveKind::qrdrls, true, QrdRlsParams>;

}  // namespace imubench
