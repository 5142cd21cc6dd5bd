// The grid points of one [[algorithm]] entry in parameter-lane batches
// (docs/architecture.md#parameter-lanes): points whose parameter sets differ only in the parameters
// the algorithm's descriptor lists as `lane_params` run through one OrientationFilter::run_lanes
// call. Grouping only changes which points are computed together: execute.cpp still writes every
// point's rows in grid order.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "algorithms/core/params.hpp"

namespace imubench::engine {

/// Each point index in exactly one batch; within a batch the indices ascend and the parameter sets
/// agree outside `lane_params`; at most `width` per batch; batches ordered by their first index.
/// Empty `lane_params` (or width < 2): one batch per point.
std::vector<std::vector<std::size_t>> lane_batches(const std::vector<ParamSet>& points, const std::vector<std::string>& lane_params,
                                                   std::size_t width);

}  // namespace imubench::engine
