#include "algorithms/core/param_lanes.hpp"

#include <atomic>

namespace imubench {

namespace {
IsaLevel highest_level() {
  for (IsaLevel l : {IsaLevel::x86_64_v4, IsaLevel::x86_64_v3})
    if (cpu_runs(l)) return l;
  return IsaLevel::baseline;
}

std::atomic<int>& level_slot() {
  static std::atomic<int> level{static_cast<int>(highest_level())};
  return level;
}
}  // namespace

IsaLevel param_lane_level() { return static_cast<IsaLevel>(level_slot().load(std::memory_order_relaxed)); }

void set_param_lane_level(IsaLevel level) {
  const IsaLevel top = highest_level();
  level_slot().store(static_cast<int>(static_cast<int>(level) > static_cast<int>(top) ? top : level), std::memory_order_relaxed);
}

}  // namespace imubench
