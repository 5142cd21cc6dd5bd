#include "experiments/engine/lane_batches.hpp"

#include <algorithm>
#include <map>

namespace imubench::engine {

std::vector<std::vector<std::size_t>> lane_batches(const std::vector<ParamSet>& points, const std::vector<std::string>& lane_params,
                                                   std::size_t width) {
  std::vector<std::vector<std::size_t>> batches;
  std::map<ParamSet, std::size_t> open;  // the points' parameters outside the lanes -> the batch being filled
  for (std::size_t g = 0; g < points.size(); ++g) {
    if (lane_params.empty() || width < 2) {
      batches.push_back({g});
      continue;
    }
    ParamSet fixed = points[g];
    for (const std::string& name : lane_params) fixed.erase(name);
    const auto it = open.find(fixed);
    if (it != open.end() && batches[it->second].size() < width) {
      batches[it->second].push_back(g);
      continue;
    }
    open[fixed] = batches.size();
    batches.push_back({g});
  }
  return batches;
}

}  // namespace imubench::engine
