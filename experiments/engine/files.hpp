// Output files are written to a temporary name and renamed, so an interrupted run never leaves a
// half-written file (and --resume can trust every file it finds).
#pragma once

#include <filesystem>
#include <string>

namespace imubench::engine {

void write_file_atomic(const std::filesystem::path& path, const std::string& content);
std::string read_file(const std::filesystem::path& path);
/// FNV-1a 64 of a string, as 16 hex digits (config and manifest hashes).
std::string hash_hex(const std::string& s);

}  // namespace imubench::engine
