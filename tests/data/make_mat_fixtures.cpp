#include "experiments/datasets/mat_file.hpp"
#include <fstream>
namespace ds = imubench::datasets;
// Regenerates the committed .mat fixtures of tests/data (not built by CMake):
//   g++ -std=c++20 -I. tests/data/make_mat_fixtures.cpp build/X/libimubench_datasets.a $(pkg-config --libs matio) -lfmt
//   ./a.out tests/data/
int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string d = argv[1];
  std::vector<ds::MatWriteVar> v = {
      {"imu_acc", ds::MatWriteVar::Kind::real, 4, 3, {0, 0, 9.81, 0, 0, 9.81, 0.1, 0, 9.8, 0, 0.1, 9.8}, {}},
      {"imu_gyr", ds::MatWriteVar::Kind::real, 4, 3, {0, 0, 0, 0.1, 0, 0, 0.2, 0, 0, 0, 0, 0}, {}},
      {"imu_mag", ds::MatWriteVar::Kind::real, 4, 3, {20, 0, -40, 20, 0, -40, 20, 0, -40, 20, 0, -40}, {}},
      {"movement", ds::MatWriteVar::Kind::logical, 4, 1, {0, 1, 1, 0}, {}},
      {"info", ds::MatWriteVar::Kind::text, 0, 0, {}, "fixture for imubench tests"}};
  ds::write_mat(d + "small_v5.mat", v, ds::MatVersion::v5);
  ds::write_mat(d + "small_v5z.mat", v, ds::MatVersion::v5_compressed);
  ds::write_mat(d + "small_v73.mat", v, ds::MatVersion::v73);
  std::ifstream in(d + "small_v5.mat", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(d + "broken_truncated.mat", std::ios::binary) << all.substr(0, 200);
  std::ofstream(d + "not_a_mat.mat") << "this is a text file, not MATLAB data\n";
}
