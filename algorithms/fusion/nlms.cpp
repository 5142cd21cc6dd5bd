#include "algorithms/fusion/nlms.hpp"

namespace imubench {

template class AdaptiveMember<AdaptiveKind::nlms, false, NlmsParams>;
template class AdaptiveMember<AdaptiveKind::nlms, true, NlmsParams>;

}  // namespace imubench
