#include "algorithms/fusion/hrls.hpp"

namespace imubench {

template class AdaptiveMember<AdaptiveKind::hrls, false, HrlsParams>;
template class AdaptiveMember<AdaptiveKind::hrls, true, HrlsParams>;

}  // namespace imubench
