// A small wrapper over matio: MATLAB v5 (compressed or not) and v7.3 (HDF5) files, numeric and
// logical variables as row-major double matrices, char variables as strings. Every error names the
// file and the variable (missing, wrong shape, not numeric), so a user can fix the input at once.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace imubench::datasets {

/// A real 2-D matrix, row-major (element (r, c) at data[r * cols + c]).
struct MatMatrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;
  double operator()(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
  std::vector<double> column(std::size_t c) const;
};

class MatFile {
 public:
  /// Opens read-only; throws std::runtime_error "PATH: ..." when the file is missing or not a MAT file.
  explicit MatFile(const std::filesystem::path& path);
  ~MatFile();
  MatFile(const MatFile&) = delete;
  MatFile& operator=(const MatFile&) = delete;
  MatFile(MatFile&&) noexcept;
  MatFile& operator=(MatFile&&) noexcept;

  const std::string& path() const { return path_; }
  /// "5" or "7.3" (or "4").
  std::string version() const;
  std::vector<std::string> variables() const;
  bool has(const std::string& name) const;

  /// Numeric (any integer/float class) or logical variable, 2-D and real, as doubles.
  MatMatrix matrix(const std::string& name) const;
  /// As matrix(), requiring `cols` columns (any rows); an M×N variable with rows == cols and
  /// N != cols is transposed when `allow_transpose` (MATLAB users store 3×N as often as N×3).
  MatMatrix matrix_cols(const std::string& name, std::size_t cols, bool allow_transpose = true) const;
  /// A 1×N or N×1 variable.
  std::vector<double> vector(const std::string& name) const;
  /// A 1×1 variable.
  double scalar(const std::string& name) const;
  /// A char variable (rows of a char matrix joined with '\n', trailing blanks of each row kept).
  std::string string(const std::string& name) const;

 private:
  /// Throws when the variable's declared dimensions need more bytes than the file can hold.
  void check_size(const std::string& name) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

/// One variable to write (tests and fixtures; the CLI never writes .mat).
struct MatWriteVar {
  enum class Kind { real, logical, text };
  std::string name;
  Kind kind = Kind::real;
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;  ///< row-major, rows*cols (real, logical)
  std::string text;          ///< Kind::text: a 1×N char array
};

enum class MatVersion { v5, v5_compressed, v73 };

/// Writes the variables to a new file; throws naming the path on failure.
void write_mat(const std::filesystem::path& path, const std::vector<MatWriteVar>& vars, MatVersion version);

}  // namespace imubench::datasets
