#include "experiments/datasets/csv_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace imubench::datasets {
namespace {

[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& msg) {
  throw std::runtime_error(fmt::format("{}:{}: {}", file, line, msg));
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits the text into records, one at a time, keeping physical line numbers.
class Splitter {
 public:
  Splitter(std::string_view text, const std::string& file, const CsvOptions& o) : t_(text), file_(file), o_(o) {}

  bool at_end() const { return pos_ >= t_.size(); }
  std::size_t line() const { return line_; }

  void skip_line() {
    while (pos_ < t_.size() && t_[pos_] != '\n') ++pos_;
    if (pos_ < t_.size()) ++pos_;
    ++line_;
  }

  // Puts the record's fields into out (its strings reused: no allocation per field once they have
  // grown to the fields' lengths); returns the record's first line.
  std::size_t next(std::vector<std::string>& out) {
    std::size_t n = 0;
    auto field = [&]() -> std::string& {
      if (n == out.size()) out.emplace_back();
      std::string& f = out[n++];
      f.clear();
      return f;
    };
    const std::size_t start_line = line_;
    if (o_.whitespace) {
      std::size_t e = pos_;
      while (e < t_.size() && t_[e] != '\n') ++e;
      std::string_view l = t_.substr(pos_, e - pos_);
      std::size_t i = 0;
      while (i < l.size()) {
        while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == '\r')) ++i;
        std::size_t j = i;
        while (j < l.size() && l[j] != ' ' && l[j] != '\t' && l[j] != '\r') ++j;
        if (j > i) field().assign(l.substr(i, j - i));
        i = j;
      }
      pos_ = e < t_.size() ? e + 1 : e;
      ++line_;
      out.resize(n);
      return start_line;
    }
    const char d = o_.delimiter;
    while (true) {
      std::string& f = field();
      if (pos_ < t_.size() && t_[pos_] == '"') {
        ++pos_;
        while (true) {
          if (pos_ >= t_.size()) fail(file_, start_line, "unterminated quoted field");
          const char c = t_[pos_];
          if (c == '"') {
            if (pos_ + 1 < t_.size() && t_[pos_ + 1] == '"') {
              f.push_back('"');
              pos_ += 2;
              continue;
            }
            ++pos_;
            break;
          }
          if (c == '\n') ++line_;
          f.push_back(c);
          ++pos_;
        }
        if (pos_ < t_.size() && t_[pos_] == '\r') ++pos_;
        if (pos_ < t_.size() && t_[pos_] != d && t_[pos_] != '\n')
          fail(file_, line_, "unexpected character after a closing quote");
      } else {
        const std::size_t b = pos_;
        while (pos_ < t_.size() && t_[pos_] != d && t_[pos_] != '\n') ++pos_;
        std::string_view raw = t_.substr(b, pos_ - b);
        if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
        f.assign(raw);
      }
      if (pos_ >= t_.size()) break;
      if (t_[pos_] == '\n') {
        ++pos_;
        break;
      }
      ++pos_;  // delimiter
    }
    ++line_;
    out.resize(n);
    return start_line;
  }

 private:
  std::string_view t_;
  const std::string& file_;
  const CsvOptions& o_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

bool blank(const std::vector<std::string>& f) { return f.empty() || (f.size() == 1 && trim(f[0]).empty()); }

}  // namespace

bool parse_double(std::string_view text, double& out) {
  std::string_view s = trim(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

CsvTable CsvTable::read(const std::filesystem::path& path, const CsvOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open file");
  // One read into a sized buffer: a stringstream round trip copies the file twice.
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::string text;
  if (!ec) {
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), static_cast<std::streamsize>(size));
    text.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  return parse(text, path.string(), options);
}

CsvTable CsvTable::parse(std::string_view text, const std::string& file_name, const CsvOptions& o) {
  CsvTable t;
  t.file_ = file_name;
  t.empty_as_nan_ = o.empty_as_nan;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  Splitter sp(text, t.file_, o);
  for (std::size_t i = 0; i < o.skip_lines; ++i) {
    if (sp.at_end()) fail(t.file_, sp.line(), "empty file (expected a header line)");
    sp.skip_line();
  }
  std::vector<std::string> f;
  if (o.has_header) {
    std::size_t line = 0;
    do {
      if (sp.at_end()) fail(t.file_, sp.line(), "empty file (expected a header line)");
      line = sp.next(f);
    } while (blank(f));
    if (o.allow_trailing_delimiter && f.size() > 1 && trim(f.back()).empty()) f.pop_back();
    t.header_line_ = line;
    for (const auto& h : f) {
      const auto name = std::string(trim(h));
      if (name.empty()) fail(t.file_, line, fmt::format("empty column name in the header (column {})", t.header_.size() + 1));
      for (const auto& prev : t.header_)
        if (prev == name) fail(t.file_, line, fmt::format("duplicate column \"{}\" in the header", name));
      t.header_.push_back(name);
    }
  } else if (!o.column_names.empty()) {
    t.header_ = o.column_names;
  }
  t.cells_.reserve(text.size());
  t.start_.reserve(text.size() / 4 + 1);
  t.start_.push_back(0);
  while (!sp.at_end()) {
    const std::size_t line = sp.next(f);
    if (blank(f)) continue;
    if (t.header_.empty()) {  // no header and no names: the first row fixes the count
      for (std::size_t c = 0; c < f.size(); ++c) t.header_.push_back(fmt::format("c{}", c));
    }
    std::size_t n = f.size();
    if (o.allow_trailing_delimiter && n == t.header_.size() + 1 && trim(f.back()).empty()) --n;
    if (n != t.header_.size())
      fail(t.file_, line, fmt::format("expected {} fields as in the {}, found {}", t.header_.size(),
                                      o.has_header ? "header" : "first row", f.size()));
    for (std::size_t c = 0; c < n; ++c) {
      t.cells_ += f[c];
      if (t.cells_.size() > std::numeric_limits<std::uint32_t>::max()) fail(t.file_, line, "file too large");
      t.start_.push_back(static_cast<std::uint32_t>(t.cells_.size()));
    }
    t.row_line_.push_back(line);
  }
  if (!o.has_header && t.row_line_.empty()) fail(t.file_, 1, "empty file (no data rows)");
  return t;
}

bool CsvTable::has_column(std::string_view name) const {
  for (const auto& h : header_)
    if (h == name) return true;
  return false;
}

std::size_t CsvTable::column_index(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  fail(file_, header_line_ == 0 ? 1 : header_line_, fmt::format("missing column \"{}\"", name));
}

std::string_view CsvTable::field(std::size_t row, std::size_t col) const {
  const std::size_t k = row * header_.size() + col;
  return std::string_view(cells_).substr(start_[k], start_[k + 1] - start_[k]);
}

std::vector<double> CsvTable::numeric(std::string_view name) const { return numeric(column_index(name)); }

std::vector<double> CsvTable::numeric(std::size_t col) const {
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) {
    const auto s = field(r, col);
    if (parse_double(s, out[r])) continue;
    if (trim(s).empty()) {
      if (empty_as_nan_) {
        out[r] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      fail(file_, row_line_[r], fmt::format("column \"{}\": empty field where a number is expected", header_[col]));
    }
    fail(file_, row_line_[r], fmt::format("column \"{}\": non-numeric field \"{}\"", header_[col], s));
  }
  return out;
}

std::vector<std::string> CsvTable::text(std::string_view name) const {
  const std::size_t c = column_index(name);
  std::vector<std::string> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = std::string(trim(field(r, c)));
  return out;
}

std::string CsvTable::where(std::size_t row) const { return fmt::format("{}:{}", file_, row_line_[row]); }

}  // namespace imubench::datasets
