// CSV as the architecture states: RFC 4180, comma-separated, '\n' line ends, one header line, a
// field quoted only when it contains a comma, quote or newline; numbers in the shortest
// round-trip form; an empty field means not applicable, `nan` means failed.
#pragma once

#include <string>
#include <vector>

namespace imubench::engine {

/// Shortest round-trip text of a double ("nan" for NaN, "inf", "-inf").
std::string fmt_num(double x);
/// Appends fmt_num(x) to out without a temporary string (the writers of long outputs).
void append_num(std::string& out, double x);
/// Quotes a field only when it needs it.
std::string csv_field(const std::string& s);
/// One CSV line (with '\n') from fields.
std::string csv_line(const std::vector<std::string>& fields);

/// A parsed CSV table of strings (for reference tables and run outputs).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  ///< -1 when absent
};
/// Parses RFC 4180 text; errors name `origin:LINE`.
CsvTable parse_csv(const std::string& text, const std::string& origin);
CsvTable read_csv_file(const std::string& path);

}  // namespace imubench::engine
