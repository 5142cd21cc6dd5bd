#include "algorithms/fusion/rls.hpp"

namespace imubench {

template class AdaptiveMember<AdaptiveKind::rls, false, RlsParams>;
template class AdaptiveMember<AdaptiveKind::rls, true, RlsParams>;

}  // namespace imubench
