// Helpers shared by the dataset adapters (internal to imubench_datasets): listing a dataset
// folder, reading JSON with errors that name the file, building triads from matrices.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "algorithms/core/types.hpp"
#include "experiments/datasets/mat_file.hpp"

namespace imubench::datasets::detail {

/// The dataset folder under the data root; throws naming the folder when missing.
std::filesystem::path dataset_dir(const std::string& relative);
/// File stems in `dir` whose names end with `suffix` (e.g. ".mat"), sorted; throws when none.
std::vector<std::string> list_stems(const std::filesystem::path& dir, const std::string& suffix,
                                    const std::string& prefix = "");
/// A required file; throws "PATH: file not found".
std::filesystem::path require_file(const std::filesystem::path& path);
/// Parses a JSON file; throws "PATH: invalid JSON: ..." or "PATH: cannot open file".
nlohmann::json read_json(const std::filesystem::path& path);
/// Throws when `id` is not one of `ids` (naming the dataset and the known ids).
void require_id(const std::string& dataset, const std::vector<std::string>& ids, const std::string& id);
/// Rows of an N×3 matrix (columns first..first+2) as vectors, scaled.
std::vector<Vec3> rows3(const MatMatrix& m, std::size_t first = 0, double scale = 1.0);
/// t = k / fs.
std::vector<double> uniform_times(std::size_t n, double fs_hz);

}  // namespace imubench::datasets::detail
