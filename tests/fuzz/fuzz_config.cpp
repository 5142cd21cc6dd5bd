// A config as `imubench run` reads it, up to the first trial: parsed and validated (parse_config,
// with and without the [quick] overrides), then planned (make_plan: the source cells, the study, the
// tuners' spaces, the reference tables). A mutant may be refused with any std::exception; it must
// not crash, hang or allocate without bound (config.cpp bounds grids and sweeps before allocating).
// The workspace is the source tree with no data root, so a dataset source is refused, never read.
#include <string>

#include "experiments/engine/config.hpp"
#include "experiments/engine/plan.hpp"
#include "tests/fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  imubench::Workspace ws;
  ws.root = IMUBENCH_SOURCE_DIR;
  ws.reference = ws.root / "reference";
  ws.results = ws.root / "build" / "fuzz-results";  // read only (needs); never written
  for (const bool quick : {false, true}) {
    imubench::engine::LoadOptions options;
    options.quick = quick;
    try {
      (void)imubench::engine::make_plan(imubench::engine::parse_config(text, "fuzz.toml", options), ws);
    } catch (const std::exception&) {
    }
  }
  return 0;
}
