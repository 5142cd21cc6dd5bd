// The algorithm registry, generated from registry.def: names, families, parameter specs, factories.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/filter.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

enum class Family { calibrator, detector, filter };
const char* family_name(Family f);

struct AlgorithmInfo {
  std::string name;
  Family family;
  std::string description;
  std::vector<ParamSpec> params;
  Descriptor descriptor;  ///< the class's describe(), its kind set from the interface it implements
};

/// Every registered algorithm, in registry.def order.
const std::vector<AlgorithmInfo>& algorithms();
/// nullptr when unknown.
const AlgorithmInfo* find_algorithm(const std::string& name);
/// Lists the names of a family (for error messages).
std::string algorithm_names(Family f);

/// Factories: throw ParamError for an unknown name or invalid parameters (the message names them).
std::unique_ptr<OrientationFilter> make_filter(const std::string& name, const ParamSet& params = {});
std::unique_ptr<MotionDetector> make_detector(const std::string& name, const ParamSet& params = {});
std::unique_ptr<Calibrator> make_calibrator(const std::string& name, const ParamSet& params = {});
/// The registered algorithms of one family / one kind, in registry order.
std::vector<const AlgorithmInfo*> algorithms_of(Family f);
std::vector<const AlgorithmInfo*> algorithms_of(AlgorithmKind k);
/// The registered detectors as the factory the gated filters get (tests and callers that build a
/// GatedMarker themselves use it too).
const DetectorFactory& detector_factory();
/// Validates a parameter set against an algorithm's specs without building it.
void validate_params(const std::string& name, const ParamSet& params);

}  // namespace imubench
