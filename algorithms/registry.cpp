#include "algorithms/registry.hpp"

#include "registry_includes.hpp"  // generated: every header of algorithms/{calibration,detection,fusion}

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

template <class Base, class Cls>
std::unique_ptr<Base> build(const ParamSet& ps, const char* name) {
  return std::make_unique<Cls>(Cls::param_table().parse(ps, name));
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
#define IMUBENCH_CALIBRATOR(NAME, CLS, DESC)                                                               \
  v.push_back(Entry{{#NAME, Family::calibrator, DESC, CLS::param_table().specs()}, nullptr, nullptr,        \
                    [](const ParamSet& p) { return build<Calibrator, CLS>(p, #NAME); }});
#define IMUBENCH_DETECTOR(NAME, CLS, DESC)                                                         \
  v.push_back(Entry{{#NAME, Family::detector, DESC, CLS::param_table().specs()}, nullptr,           \
                    [](const ParamSet& p) { return build<MotionDetector, CLS>(p, #NAME); }, nullptr});
#define IMUBENCH_FILTER(NAME, CLS, DESC)                                                                \
  v.push_back(Entry{{#NAME, Family::filter, DESC, CLS::param_table().specs()},                           \
                    [](const ParamSet& p) { return build<OrientationFilter, CLS>(p, #NAME); }, nullptr, nullptr});
#include "algorithms/registry.def"
#undef IMUBENCH_CALIBRATOR
#undef IMUBENCH_DETECTOR
#undef IMUBENCH_FILTER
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

std::string algorithm_names(Family f) {
  std::string s;
  for (const auto& e : entries())
    if (e.info.family == f) s += (s.empty() ? "" : ", ") + e.info.name;
  return s.empty() ? "none registered" : s;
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
