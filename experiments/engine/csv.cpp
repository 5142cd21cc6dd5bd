#include "experiments/engine/csv.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace imubench::engine {

void append_num(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
  } else if (std::isinf(x)) {
    out += x > 0 ? "inf" : "-inf";
  } else {
    // fmt's "{}" for a double, compiled: the same shortest round-trip text without parsing the
    // format string per number (tests/engine/test_csv.cpp compares the two).
    fmt::format_to(std::back_inserter(out), FMT_COMPILE("{}"), x);
  }
}

std::string fmt_num(double x) {
  std::string s;
  append_num(s, x);
  return s;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    line += csv_field(fields[i]);
  }
  return line + '\n';
}

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable parse_csv(const std::string& text, const std::string& origin) {
  CsvTable t;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  int line = 1, row_line = 1;
  auto end_row = [&]() {
    row.push_back(field);
    field.clear();
    if (t.header.empty()) t.header = row;
    else if (row.size() != t.header.size())
      throw std::runtime_error(fmt::format("{}:{}: expected {} fields, found {}", origin, row_line, t.header.size(), row.size()));
    else t.rows.push_back(row);
    row.clear();
    any = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') { field += '"'; ++i; }
        else quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"') { quoted = true; any = true; }
    else if (c == ',') { row.push_back(field); field.clear(); any = true; }
    else if (c == '\r') {}
    else if (c == '\n') { end_row(); ++line; row_line = line; }
    else { field += c; any = true; }
  }
  if (quoted) throw std::runtime_error(fmt::format("{}:{}: unterminated quoted field", origin, row_line));
  if (any || !field.empty() || !row.empty()) end_row();
  if (t.header.empty()) throw std::runtime_error(origin + ":1: empty CSV file");
  return t;
}

CsvTable read_csv_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_csv(ss.str(), path);
}

}  // namespace imubench::engine
