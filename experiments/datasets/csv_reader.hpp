// RFC 4180 CSV reader for recordings: one header line (optionally after a few preamble lines),
// numeric and text columns by name, a configurable delimiter (the Wagyromag rig writes ';' with a
// trailing ';'; the imu_tk sessions are whitespace-separated without header). Every error names
// `FILE:LINE: message` (1-based physical lines; the header is line 1 unless preamble lines
// precede it), so a user can jump to the offending row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace imubench::datasets {

struct CsvOptions {
  char delimiter = ',';
  /// Runs of spaces/tabs separate fields (no quoting); `delimiter` is then ignored.
  bool whitespace = false;
  /// Lines before the header (e.g. the rig's `WAGYRO;10`).
  std::size_t skip_lines = 0;
  /// False: no header line; columns are named by `column_names` (or "c0", "c1", ...).
  bool has_header = true;
  std::vector<std::string> column_names;
  /// A row may end with one extra empty field (the rig's trailing ';').
  bool allow_trailing_delimiter = false;
  /// An empty numeric field reads as NaN instead of being an error.
  bool empty_as_nan = false;
};

/// A parsed CSV file: header, rows of fields kept as text, numbers converted on request.
class CsvTable {
 public:
  /// Reads and parses a file; throws std::runtime_error "FILE:LINE: message".
  static CsvTable read(const std::filesystem::path& path, const CsvOptions& options = {});
  /// Parses text already in memory; `file_name` is used in messages.
  static CsvTable parse(std::string_view text, const std::string& file_name, const CsvOptions& options = {});

  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return row_line_.size(); }
  std::size_t cols() const { return header_.size(); }
  /// 1-based physical line of the header (0 when there is none).
  std::size_t header_line() const { return header_line_; }
  /// 1-based physical line where data row r starts.
  std::size_t line_of_row(std::size_t r) const { return row_line_[r]; }

  bool has_column(std::string_view name) const;
  /// Throws "FILE:HEADERLINE: missing column "name"".
  std::size_t column_index(std::string_view name) const;

  std::string_view field(std::size_t row, std::size_t col) const;
  /// A numeric column; throws "FILE:LINE: column "name": non-numeric field "abc"".
  std::vector<double> numeric(std::string_view name) const;
  std::vector<double> numeric(std::size_t col) const;
  std::vector<std::string> text(std::string_view name) const;

  /// A message prefixed by the location of data row r (for callers' own checks).
  std::string where(std::size_t row) const;

 private:
  std::string file_;
  std::vector<std::string> header_;
  std::size_t header_line_ = 0;
  std::vector<std::size_t> row_line_;
  std::string cells_;                 ///< all field texts, unescaped, concatenated
  std::vector<std::uint32_t> start_;  ///< rows*cols + 1 offsets into cells_
  bool empty_as_nan_ = false;
};

/// Parses a whole field as a double (leading '+' and surrounding spaces allowed, "nan"/"inf"
/// accepted). Returns false when the text is not one number.
bool parse_double(std::string_view text, double& out);

}  // namespace imubench::datasets
