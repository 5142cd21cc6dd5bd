// Output files are written to a temporary name and renamed, so an interrupted run never leaves a
// half-written file; every write error (a full device included) is an exception naming the file.
#pragma once

#include <filesystem>
#include <string>

namespace imubench::engine {

/// A regular file (or none) at `path` is replaced through PATH.tmpPID; a symlink writes its target; a
/// FIFO or a device is written to as it is, never replaced by a file; a folder is an error.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
std::string read_file(const std::filesystem::path& path);
/// FNV-1a 64 of a string, as 16 hex digits (config and manifest hashes).
std::string hash_hex(const std::string& s);
/// A path as tables print it: relative to the workspace's root when inside it (no machine-specific
/// prefix in committed tables), else unchanged.
std::string display_path(const std::string& path);

}  // namespace imubench::engine
