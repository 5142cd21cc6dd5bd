#include "experiments/datasets/mat_file.hpp"

#include <fmt/format.h>
#include <matio.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace imubench::datasets {
namespace {

struct VarDeleter {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using VarPtr = std::unique_ptr<matvar_t, VarDeleter>;

const char* class_name(matio_classes c) {
  switch (c) {
    case MAT_C_EMPTY: return "empty";
    case MAT_C_CELL: return "cell";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_OBJECT: return "object";
    case MAT_C_CHAR: return "char";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_DOUBLE: return "double";
    case MAT_C_SINGLE: return "single";
    case MAT_C_INT8: return "int8";
    case MAT_C_UINT8: return "uint8";
    case MAT_C_INT16: return "int16";
    case MAT_C_UINT16: return "uint16";
    case MAT_C_INT32: return "int32";
    case MAT_C_UINT32: return "uint32";
    case MAT_C_INT64: return "int64";
    case MAT_C_UINT64: return "uint64";
    case MAT_C_FUNCTION: return "function";
    default: return "unknown";
  }
}

template <typename T>
void copy_cols(const void* src, std::size_t rows, std::size_t cols, std::vector<double>& out) {
  // MATLAB stores column-major; we keep row-major.
  const T* p = static_cast<const T*>(src);
  for (std::size_t c = 0; c < cols; ++c)
    for (std::size_t r = 0; r < rows; ++r) out[r * cols + c] = static_cast<double>(p[c * rows + r]);
}

// matio reads a truncated v5 file without complaint (the missing bytes come back as zeros), so
// the top-level element tags are walked once: each must fit inside the file.
void check_v5_structure(const std::filesystem::path& path, const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const std::size_t file_size = static_cast<std::size_t>(std::filesystem::file_size(path, ec));
  char head[128];
  if (ec || !in.read(head, 128)) throw std::runtime_error(name + ": truncated MATLAB file (shorter than the 128-byte header)");
  // 'MI' written as a native uint16: the bytes read "IM" for a little-endian writer.
  const bool swap = (head[126] == 'I' && head[127] == 'M') != (std::endian::native == std::endian::little);
  auto u32 = [&](const char* p) {
    std::uint32_t v = 0;
    std::memcpy(&v, p, 4);
    return swap ? __builtin_bswap32(v) : v;
  };
  std::size_t off = 128;
  char tag[8];
  while (off < file_size) {
    if (off + 8 > file_size) throw std::runtime_error(fmt::format("{}: truncated MATLAB file (incomplete element tag at byte {})", name, off));
    in.seekg(static_cast<std::streamoff>(off));
    if (!in.read(tag, 8)) throw std::runtime_error(fmt::format("{}: cannot read the element tag at byte {}", name, off));
    const std::uint32_t type = u32(tag);
    if ((type >> 16) != 0) {  // small data element: 8 bytes in all
      off += 8;
      continue;
    }
    const std::size_t size = u32(tag + 4);
    if (off + 8 + size > file_size)
      throw std::runtime_error(fmt::format("{}: truncated MATLAB file (the element at byte {} declares {} bytes; the file ends at byte {})",
                                           name, off, size, file_size));
    off += 8 + (type == 15 /* miCOMPRESSED: unpadded */ ? size : (size + 7) / 8 * 8);
  }
}

// A v7.3 file is HDF5 after a 512-byte user block. Its superblock states where the file ends; a
// shorter file was cut (a partial copy or download), and HDF5 would print a screenful of
// diagnostics before failing, so it is refused here with one message.
void check_hdf5_length(const std::filesystem::path& path, const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto file_size = static_cast<std::uint64_t>(std::filesystem::file_size(path, ec));
  char sb[64] = {};
  if (ec || !in.seekg(512) || !in.read(sb, 8) || std::memcmp(sb, "\x89HDF\r\n\x1a\n", 8) != 0) return;  // not HDF5: matio decides
  in.read(sb + 8, 56);
  const auto got = static_cast<std::size_t>(8 + in.gcount());
  const int version = static_cast<unsigned char>(sb[8]);
  // Offsets of "size of offsets" and of the end-of-file address (superblock versions 0-1 and 2-3).
  const std::size_t size_at = version <= 1 ? 13 : 9;
  const std::size_t offsets = got > size_at ? static_cast<unsigned char>(sb[size_at]) : 0;
  const std::size_t eof_at = version == 0 ? 24 + 2 * offsets : version == 1 ? 28 + 2 * offsets : 12 + 2 * offsets;
  if (offsets != 8 || eof_at + 8 > got)
    throw std::runtime_error(name + ": truncated or corrupt MATLAB v7.3 file (incomplete HDF5 superblock)");
  std::uint64_t eof = 0;
  std::memcpy(&eof, sb + eof_at, 8);  // HDF5 is little-endian
  if (std::endian::native != std::endian::little) eof = __builtin_bswap64(eof);
  if (file_size < eof)
    throw std::runtime_error(
        fmt::format("{}: truncated MATLAB v7.3 file (its HDF5 superblock says {} bytes; the file has {})", name, eof, file_size));
}

std::size_t class_bytes(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return 8;
    case MAT_C_SINGLE:
    case MAT_C_INT32:
    case MAT_C_UINT32:
      return 4;
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_CHAR:
      return 2;
    default:
      return 1;
  }
}

// zlib's largest compression ratio (about 1032:1): a compressed variable cannot hold more data
// than this many times its file's size.
constexpr std::uint64_t kMaxInflation = 1032;

}  // namespace

std::vector<double> MatMatrix::column(std::size_t c) const {
  std::vector<double> out(rows);
  for (std::size_t r = 0; r < rows; ++r) out[r] = data[r * cols + c];
  return out;
}

struct MatFile::Impl {
  mat_t* mat = nullptr;
  std::vector<std::string> names;  ///< scanned once at open: has() must not re-inflate the file
  /// Declared data bytes of each variable (saturated on overflow), and the most the file can hold.
  std::vector<std::uint64_t> declared_bytes, max_bytes;
  ~Impl() {
    if (mat != nullptr) Mat_Close(mat);
  }
  VarPtr read(const std::string& path, const std::string& name) const {
    // Mat_VarRead is positional inside the file in v5: rewind so reads are order-independent.
    Mat_Rewind(mat);
    matvar_t* v = Mat_VarRead(mat, name.c_str());
    if (v == nullptr) {
      throw std::runtime_error(fmt::format("{}: variable \"{}\" not found", path, name));
    }
    return VarPtr(v);
  }
};

MatFile::MatFile(const std::filesystem::path& path) : impl_(std::make_unique<Impl>()), path_(path.string()) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path_ + ": file not found");
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path_ + ": is a directory, not a MATLAB file");
  check_hdf5_length(path, path_);
  impl_->mat = Mat_Open(path_.c_str(), MAT_ACC_RDONLY);
  if (impl_->mat == nullptr)
    throw std::runtime_error(path_ + ": not a readable MATLAB .mat file (v5 or v7.3/HDF5 expected)");
  if (Mat_GetVersion(impl_->mat) == MAT_FT_MAT5) check_v5_structure(path, path_);
  const auto file_size = static_cast<std::uint64_t>(std::filesystem::file_size(path, ec));
  const bool v5 = Mat_GetVersion(impl_->mat) == MAT_FT_MAT5;
  Mat_Rewind(impl_->mat);
  while (matvar_t* v = Mat_VarReadNextInfo(impl_->mat)) {
    if (v->name != nullptr) {
      impl_->names.emplace_back(v->name);
      // The dimensions as declared, before anything is allocated for them: a damaged header can
      // declare 2^31 x 3 in an 80 KB file.
      std::uint64_t bytes = class_bytes(v->class_type);
      for (int d = 0; d < v->rank; ++d)
        bytes = __builtin_mul_overflow(bytes, static_cast<std::uint64_t>(v->dims[d]), &bytes) ? UINT64_MAX : bytes;
      impl_->declared_bytes.push_back(bytes);
      const bool packed = !v5 || v->compression != MAT_COMPRESSION_NONE;
      impl_->max_bytes.push_back(packed ? file_size * kMaxInflation : file_size);
    }
    Mat_VarFree(v);
  }
  Mat_Rewind(impl_->mat);
}

MatFile::~MatFile() = default;
MatFile::MatFile(MatFile&&) noexcept = default;
MatFile& MatFile::operator=(MatFile&&) noexcept = default;

std::string MatFile::version() const {
  switch (Mat_GetVersion(impl_->mat)) {
    case MAT_FT_MAT73: return "7.3";
    case MAT_FT_MAT5: return "5";
    case MAT_FT_MAT4: return "4";
    default: return "unknown";
  }
}

std::vector<std::string> MatFile::variables() const { return impl_->names; }

bool MatFile::has(const std::string& name) const {
  return std::find(impl_->names.begin(), impl_->names.end(), name) != impl_->names.end();
}

MatMatrix MatFile::matrix(const std::string& name) const {
  if (!has(name)) {
    std::string known;
    for (const auto& n : variables()) {
      if (!known.empty()) known += ", ";
      known += n;
    }
    throw std::runtime_error(fmt::format("{}: variable \"{}\" not found (the file has: {})", path_, name, known));
  }
  check_size(name);
  VarPtr v = impl_->read(path_, name);
  if (v->rank != 2)
    throw std::runtime_error(fmt::format("{}: variable \"{}\" has {} dimensions, expected a 2-D matrix", path_, name, v->rank));
  if (v->isComplex)
    throw std::runtime_error(fmt::format("{}: variable \"{}\" is complex, expected real numbers", path_, name));
  MatMatrix m;
  m.rows = v->dims[0];
  m.cols = v->dims[1];
  m.data.assign(m.rows * m.cols, 0.0);
  if (m.data.empty()) return m;
  // matio's buffer as read, not the header's claim: a damaged file can hold fewer bytes than its dimensions say.
  const bool numeric = v->class_type >= MAT_C_DOUBLE && v->class_type <= MAT_C_UINT64;
  if (v->data == nullptr || (numeric && v->nbytes < m.data.size() * class_bytes(v->class_type)))
    throw std::runtime_error(fmt::format("{}: variable \"{}\" could not be read (corrupt file?)", path_, name));
  switch (v->class_type) {
    case MAT_C_DOUBLE: copy_cols<double>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_SINGLE: copy_cols<float>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_INT8: copy_cols<std::int8_t>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_UINT8: copy_cols<std::uint8_t>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_INT16: copy_cols<std::int16_t>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_UINT16: copy_cols<std::uint16_t>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_INT32: copy_cols<std::int32_t>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_UINT32: copy_cols<std::uint32_t>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_INT64: copy_cols<std::int64_t>(v->data, m.rows, m.cols, m.data); break;
    case MAT_C_UINT64: copy_cols<std::uint64_t>(v->data, m.rows, m.cols, m.data); break;
    default:
      throw std::runtime_error(fmt::format("{}: variable \"{}\" is of class {}, expected a numeric or logical array",
                                           path_, name, class_name(v->class_type)));
  }
  return m;
}

void MatFile::check_size(const std::string& name) const {
  const auto i = static_cast<std::size_t>(std::find(impl_->names.begin(), impl_->names.end(), name) - impl_->names.begin());
  if (impl_->declared_bytes[i] > impl_->max_bytes[i])
    throw std::runtime_error(fmt::format(
        "{}: variable \"{}\" declares {} bytes of data, more than the file can hold (at most {}); the file is corrupt", path_, name,
        impl_->declared_bytes[i] == UINT64_MAX ? std::string("over 2^64") : std::to_string(impl_->declared_bytes[i]), impl_->max_bytes[i]));
}

MatMatrix MatFile::matrix_cols(const std::string& name, std::size_t cols, bool allow_transpose) const {
  MatMatrix m = matrix(name);
  if (m.cols == cols && m.rows > 0) return m;
  if (allow_transpose && m.rows == cols && m.cols > 0) {
    MatMatrix t;
    t.rows = m.cols;
    t.cols = m.rows;
    t.data.resize(m.data.size());
    for (std::size_t r = 0; r < m.rows; ++r)
      for (std::size_t c = 0; c < m.cols; ++c) t.data[c * t.cols + r] = m.data[r * m.cols + c];
    return t;
  }
  throw std::runtime_error(fmt::format("{}: variable \"{}\" has shape {}x{}, expected Nx{}", path_, name, m.rows, m.cols, cols));
}

std::vector<double> MatFile::vector(const std::string& name) const {
  MatMatrix m = matrix(name);
  if (m.rows != 1 && m.cols != 1)
    throw std::runtime_error(fmt::format("{}: variable \"{}\" has shape {}x{}, expected a vector (1xN or Nx1)", path_, name, m.rows, m.cols));
  return m.data;
}

double MatFile::scalar(const std::string& name) const {
  MatMatrix m = matrix(name);
  if (m.data.size() != 1)
    throw std::runtime_error(fmt::format("{}: variable \"{}\" has shape {}x{}, expected a scalar", path_, name, m.rows, m.cols));
  return m.data[0];
}

std::string MatFile::string(const std::string& name) const {
  if (!has(name)) throw std::runtime_error(fmt::format("{}: variable \"{}\" not found", path_, name));
  check_size(name);
  VarPtr v = impl_->read(path_, name);
  if (v->class_type != MAT_C_CHAR)
    throw std::runtime_error(fmt::format("{}: variable \"{}\" is of class {}, expected char", path_, name, class_name(v->class_type)));
  if (v->rank != 2) throw std::runtime_error(fmt::format("{}: char variable \"{}\" is not 2-D", path_, name));
  const std::size_t rows = v->dims[0], cols = v->dims[1];
  if (rows * cols == 0) return {};
  const std::size_t unit = v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16 || v->data_type == MAT_T_INT16   ? 2
                           : v->data_type == MAT_T_UINT32 || v->data_type == MAT_T_UTF32 || v->data_type == MAT_T_INT32 ? 4
                                                                                                                        : 1;
  if (v->data == nullptr || v->nbytes < rows * cols * unit)
    throw std::runtime_error(fmt::format("{}: variable \"{}\" could not be read (corrupt file?)", path_, name));
  auto code_at = [&](std::size_t k) -> unsigned {
    switch (v->data_type) {
      case MAT_T_UINT16:
      case MAT_T_UTF16:
      case MAT_T_INT16: return static_cast<const std::uint16_t*>(v->data)[k];
      case MAT_T_UINT32:
      case MAT_T_UTF32:
      case MAT_T_INT32: return static_cast<const std::uint32_t*>(v->data)[k];
      default: return static_cast<const unsigned char*>(v->data)[k];
    }
  };
  std::string out;
  for (std::size_t r = 0; r < rows; ++r) {
    if (r > 0) out.push_back('\n');
    for (std::size_t c = 0; c < cols; ++c) {
      const unsigned code = code_at(c * rows + r);
      out.push_back(code < 128 ? static_cast<char>(code) : '?');
    }
  }
  return out;
}

void write_mat(const std::filesystem::path& path, const std::vector<MatWriteVar>& vars, MatVersion version) {
  const std::string p = path.string();
  mat_t* mat = Mat_CreateVer(p.c_str(), nullptr, version == MatVersion::v73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
  if (mat == nullptr) throw std::runtime_error(p + ": cannot create MATLAB file");
  const matio_compression comp = version == MatVersion::v5 ? MAT_COMPRESSION_NONE : MAT_COMPRESSION_ZLIB;
  for (const auto& w : vars) {
    size_t dims[2] = {w.rows, w.cols};
    matvar_t* v = nullptr;
    std::vector<double> col_major;
    std::vector<std::uint8_t> bytes;
    if (w.kind == MatWriteVar::Kind::text) {
      dims[0] = 1;
      dims[1] = w.text.size();
      bytes.assign(w.text.begin(), w.text.end());
      v = Mat_VarCreate(w.name.c_str(), MAT_C_CHAR, MAT_T_UINT8, 2, dims, bytes.data(), 0);
    } else {
      if (w.data.size() != w.rows * w.cols) {
        Mat_Close(mat);
        throw std::runtime_error(fmt::format("{}: variable \"{}\": data size does not match {}x{}", p, w.name, w.rows, w.cols));
      }
      if (w.kind == MatWriteVar::Kind::logical) {
        bytes.resize(w.data.size());
        for (std::size_t c = 0; c < w.cols; ++c)
          for (std::size_t r = 0; r < w.rows; ++r) bytes[c * w.rows + r] = w.data[r * w.cols + c] != 0.0 ? 1 : 0;
        v = Mat_VarCreate(w.name.c_str(), MAT_C_UINT8, MAT_T_UINT8, 2, dims, bytes.data(), MAT_F_LOGICAL);
      } else {
        col_major.resize(w.data.size());
        for (std::size_t c = 0; c < w.cols; ++c)
          for (std::size_t r = 0; r < w.rows; ++r) col_major[c * w.rows + r] = w.data[r * w.cols + c];
        v = Mat_VarCreate(w.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, col_major.data(), 0);
      }
    }
    if (v == nullptr || Mat_VarWrite(mat, v, comp) != 0) {
      if (v != nullptr) Mat_VarFree(v);
      Mat_Close(mat);
      throw std::runtime_error(fmt::format("{}: cannot write variable \"{}\"", p, w.name));
    }
    Mat_VarFree(v);
  }
  Mat_Close(mat);
}

}  // namespace imubench::datasets
