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
/// A path as tables print it: relative to the workspace's root when inside it (no machine-specific
/// prefix in committed tables), else unchanged.
std::string display_path(const std::string& path);

}  // namespace imubench::engine
