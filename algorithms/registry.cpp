#include "algorithms/registry.hpp"

#include "registry_includes.hpp"  // generated: every header of algorithms/{calibration,detection,fusion}
#ifdef IMUBENCH_EXTRA_INCLUDES
#include IMUBENCH_EXTRA_INCLUDES  // generated: the headers of an extra registry (tests/extra_algorithms)
#endif

namespace imubench {

const char* family_name(Family f) {
  switch (f) {
    case Family::calibrator: return "calibrator";
    case Family::detector: return "detector";
    case Family::filter: return "filter";
  }
  return "?";
}

namespace {

/// A class that builds other algorithms (the gated filters' marker detector) gets a factory from
/// here instead of including the registry.
template <class Base, class Cls>
std::unique_ptr<Base> build(const ParamSet& ps, const char* name) {
  if constexpr (std::is_constructible_v<Cls, const typename Cls::Params&, const DetectorFactory&>)
    return std::make_unique<Cls>(Cls::param_table().parse(ps, name), detector_factory());
  else
    return std::make_unique<Cls>(Cls::param_table().parse(ps, name));
}

template <class Cls>
Descriptor describe(Family f) {
  Descriptor d;
  if constexpr (requires { Cls::describe(); }) d = Cls::describe();
  if (f == Family::calibrator)
    d.kind = AlgorithmKind::calibrator;
  else if (f == Family::detector)
    d.kind = AlgorithmKind::detector;
  else
    d.kind = std::is_base_of_v<LimbFilter, Cls> ? AlgorithmKind::limb_angle_filter : AlgorithmKind::attitude_filter;
  return d;
}

struct Entry {
  AlgorithmInfo info;
  std::unique_ptr<OrientationFilter> (*filter)(const ParamSet&) = nullptr;
  std::unique_ptr<MotionDetector> (*detector)(const ParamSet&) = nullptr;
  std::unique_ptr<Calibrator> (*calibrator)(const ParamSet&) = nullptr;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = [] {
    std::vector<Entry> v;
#define IMUBENCH_INFO(NAME, CLS, DESC, FAMILY) \
  { #NAME, FAMILY, DESC, CLS::param_table().specs(), describe < CLS>(FAMILY) }
#define IMUBENCH_CALIBRATOR(NAME, CLS, DESC)                                              \
  v.push_back(Entry{IMUBENCH_INFO(NAME, CLS, DESC, Family::calibrator), nullptr, nullptr, \
                    [](const ParamSet& p) { return build<Calibrator, CLS>(p, #NAME); }});
#define IMUBENCH_DETECTOR(NAME, CLS, DESC)                                     \
  v.push_back(Entry{IMUBENCH_INFO(NAME, CLS, DESC, Family::detector), nullptr, \
                    [](const ParamSet& p) { return build<MotionDetector, CLS>(p, #NAME); }, nullptr});
#define IMUBENCH_FILTER(NAME, CLS, DESC)                            \
  v.push_back(Entry{IMUBENCH_INFO(NAME, CLS, DESC, Family::filter), \
                    [](const ParamSet& p) { return build<OrientationFilter, CLS>(p, #NAME); }, nullptr, nullptr});
#include "algorithms/registry.def"
#ifdef IMUBENCH_EXTRA_REGISTRY
#include IMUBENCH_EXTRA_REGISTRY
#endif
#undef IMUBENCH_CALIBRATOR
#undef IMUBENCH_DETECTOR
#undef IMUBENCH_FILTER
#undef IMUBENCH_INFO
    return v;
  }();
  return list;
}

const Entry* find_entry(const std::string& name) {
  for (const auto& e : entries())
    if (e.info.name == name) return &e;
  return nullptr;
}

const Entry& require(const std::string& name, Family f) {
  const Entry* e = find_entry(name);
  if (e == nullptr || e->info.family != f)
    throw ParamError(std::string("unknown ") + family_name(f) + " '" + name + "' (known: " + algorithm_names(f) + ")");
  return *e;
}

}  // namespace

const std::vector<AlgorithmInfo>& algorithms() {
  static const std::vector<AlgorithmInfo> infos = [] {
    std::vector<AlgorithmInfo> v;
    for (const auto& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

const AlgorithmInfo* find_algorithm(const std::string& name) {
  const Entry* e = find_entry(name);
  return e ? &e->info : nullptr;
}

std::vector<const AlgorithmInfo*> algorithms_of(Family f) {
  std::vector<const AlgorithmInfo*> out;
  for (const auto& a : algorithms())
    if (a.family == f) out.push_back(&a);
  return out;
}

std::vector<const AlgorithmInfo*> algorithms_of(AlgorithmKind k) {
  std::vector<const AlgorithmInfo*> out;
  for (const auto& a : algorithms())
    if (a.descriptor.kind == k) out.push_back(&a);
  return out;
}

std::string algorithm_names(Family f) {
  std::string s;
  for (const auto& e : entries())
    if (e.info.family == f) s += (s.empty() ? "" : ", ") + e.info.name;
  return s.empty() ? "none registered" : s;
}

const DetectorFactory& detector_factory() {
  static const DetectorFactory f{[](const std::string& name, const ParamSet& ps) { return make_detector(name, ps); },
                                 [](const std::string& name) -> const std::vector<ParamSpec>* {
                                   const AlgorithmInfo* a = find_algorithm(name);
                                   return a != nullptr && a->family == Family::detector ? &a->params : nullptr;
                                 }};
  return f;
}

std::unique_ptr<OrientationFilter> make_filter(const std::string& name, const ParamSet& p) {
  return require(name, Family::filter).filter(p);
}
std::unique_ptr<MotionDetector> make_detector(const std::string& name, const ParamSet& p) {
  return require(name, Family::detector).detector(p);
}
std::unique_ptr<Calibrator> make_calibrator(const std::string& name, const ParamSet& p) {
  return require(name, Family::calibrator).calibrator(p);
}

void validate_params(const std::string& name, const ParamSet& p) {
  const Entry* e = find_entry(name);
  if (e == nullptr) throw ParamError("unknown algorithm '" + name + "'");
  // Building is cheap (constructors only compute coefficients); it runs the same parse.
  if (e->filter) (void)e->filter(p);
  else if (e->detector) (void)e->detector(p);
  else (void)e->calibrator(p);
}

}  // namespace imubench
