#include "algorithms/fusion/lms.hpp"

namespace imubench {

template class AdaptiveMember<AdaptiveKind::lms, false, LmsParams>;
template class AdaptiveMember<AdaptiveKind::lms, true, LmsParams>;

}  // namespace imubench
