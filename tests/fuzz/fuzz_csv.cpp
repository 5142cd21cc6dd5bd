// The CSV reader and the generic recording on top of it (apply, correct, score, folder datasets).
#include <string>
#include <string_view>

#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/generic_recording.hpp"
#include "tests/fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  namespace ds = imubench::datasets;
  try {
    const auto t = ds::CsvTable::parse(text, "fuzz.csv");
    for (std::size_t c = 0; c < t.cols(); ++c) {
      try {
        (void)t.numeric(c);
      } catch (const std::exception&) {
      }
    }
  } catch (const std::exception&) {
  }
  for (int policy = 0; policy < 3; ++policy) {
    ds::RecordingOptions o;
    o.nonfinite = static_cast<ds::NonFinite>(policy);
    o.need_gyr = policy != 1;
    o.fs_hz = policy == 2 ? 100.0 : 0.0;
    o.check_units = policy != 0;
    try {
      (void)ds::parse_generic_csv(text, "fuzz.csv", o);
    } catch (const std::exception&) {
    }
  }
  return 0;
}
