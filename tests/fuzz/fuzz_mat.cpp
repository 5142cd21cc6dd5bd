// The .mat reader (matio under it): every variable of the file, and the generic recording.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "experiments/datasets/generic_recording.hpp"
#include "experiments/datasets/mat_file.hpp"
#include "tests/fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ds = imubench::datasets;
  // matio reads files only: one scratch file per process.
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("imubench_fuzz_" + std::to_string(::getpid()) + ".mat");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const ds::MatFile f(path);
    for (const auto& v : f.variables()) {
      try {
        (void)f.matrix(v);
      } catch (const std::exception&) {
      }
      try {
        (void)f.string(v);
      } catch (const std::exception&) {
      }
    }
  } catch (const std::exception&) {
  }
  ds::RecordingOptions o;
  o.fs_hz = 100.0;
  o.need_gyr = false;
  try {
    (void)ds::read_generic_mat(path, o);
  } catch (const std::exception&) {
  }
  return 0;
}
