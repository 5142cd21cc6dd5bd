// MODEL.json as `correct` and `score` read it.
#include <string_view>

#include "experiments/datasets/calibration_model.hpp"
#include "tests/fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto m = imubench::datasets::parse_calibration_model(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    (void)m.correct(imubench::Vec3(1.0, 2.0, 3.0), imubench::Vec3(0.0, 0.0, 9.8));
  } catch (const std::exception&) {
  }
  return 0;
}
