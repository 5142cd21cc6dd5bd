#include "algorithms/fusion/mnlms.hpp"

namespace imubench {

template class AdaptiveMember<AdaptiveKind::mnlms, false, MnlmsParams>;
template class AdaptiveMember<AdaptiveKind::mnlms, true, MnlmsParams>;

}  // namespace imubench
