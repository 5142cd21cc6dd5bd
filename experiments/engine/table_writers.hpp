// The writers of a table model (table_model.hpp): csv (every number at full precision), md (the
// reader's table with its footnote) and tex. Each format has its own layout of the same model.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/engine/table_model.hpp"

namespace imubench::engine {

std::string table_csv(const TableModel& t);
std::string table_markdown(const TableModel& t);
std::string table_tex(const TableModel& t);
/// LaTeX-escapes _ % & #.
std::string tex_escape(const std::string& s);
/// OUT/tables/STEM.{csv,md,tex} of every table, STEM_ranks.csv where the table has rank blocks,
/// STEM_kendall.csv where it has a Kendall τ against the thesis, and OUT/tables/publish.csv: one
/// line per file of tables/ and the results folder scripts/reproduce.sh publishes it to (thesis |
/// real | beyond).
void write_tables(const std::filesystem::path& run_dir, const std::vector<TableModel>& tables);
/// One line of publish.csv.
std::string publish_line(const std::string& file, const std::string& publish);

}  // namespace imubench::engine
