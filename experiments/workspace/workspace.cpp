#include "experiments/workspace/workspace.hpp"

#include <cstdlib>
#include <stdexcept>

#include <toml++/toml.h>

namespace fs = std::filesystem;

namespace imubench {

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : nullptr;
}

std::optional<fs::path> marked_ancestor(fs::path dir) {
  std::error_code ec;
  dir = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  for (; !dir.empty(); dir = dir.parent_path()) {
    if (fs::is_regular_file(dir / kWorkspaceFile, ec)) return dir;
    if (dir == dir.root_path()) break;
  }
  return std::nullopt;
}

/// A key of the workspace file: a relative path (from the root) or the default.
fs::path path_key(const toml::table& t, const char* key, const fs::path& file, const char* fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  const auto s = n->value<std::string>();
  if (!s || s->empty())
    throw std::runtime_error(file.string() + ":" + std::to_string(n->source().begin.line) + ": " + key +
                             ": must be a non-empty path (relative to the workspace root)");
  return *s;
}

}  // namespace

Workspace Workspace::discover(const fs::path& anchor) {
  std::error_code ec;
  fs::path start = anchor.empty() ? fs::current_path(ec) : anchor;
  if (!anchor.empty() && !fs::is_directory(start, ec)) start = fs::absolute(start, ec).parent_path();
  Workspace ws;
  if (const char* e = env("IMUBENCH_WORKSPACE"))
    ws.root = fs::weakly_canonical(fs::absolute(e, ec), ec);
  else if (auto m = marked_ancestor(start))
    ws.root = *m;
  else if (auto c = marked_ancestor(fs::current_path(ec)))
    ws.root = *c;
  else
    ws.root = fs::current_path(ec);

  toml::table t;
  const fs::path file = ws.root / kWorkspaceFile;
  if (fs::is_regular_file(file, ec)) {
    try {
      t = toml::parse_file(file.string());
    } catch (const toml::parse_error& err) {
      throw std::runtime_error(file.string() + ":" + std::to_string(err.source().begin.line) + ": " + std::string(err.description()));
    }
    for (const auto& [k, v] : t)
      if (k.str() != "data_root" && k.str() != "reference" && k.str() != "results")
        throw std::runtime_error(file.string() + ":" + std::to_string(v.source().begin.line) + ": " + std::string(k.str()) +
                                 ": unknown key (allowed: data_root, reference, results)");
  }
  ws.reference = ws.root / path_key(t, "reference", file, "reference");
  ws.results = ws.root / path_key(t, "results", file, "results");
  if (const char* e = env("IMUBENCH_DATA"))
    ws.data_root = fs::path(e);
  else if (t.contains("data_root"))
    ws.data_root = (ws.root / path_key(t, "data_root", file, "")).lexically_normal();
  return ws;
}

namespace {
std::optional<Workspace>& installed() {
  static std::optional<Workspace> ws;
  return ws;
}
}  // namespace

const Workspace& Workspace::current() {
  if (!installed()) installed() = discover();
  return *installed();
}

void Workspace::install(Workspace ws) { installed() = std::move(ws); }

std::string display_path(const std::string& path, const Workspace& ws) {
  std::error_code ec;
  const auto abs = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const auto root = fs::weakly_canonical(ws.root, ec);
  const auto rel = abs.lexically_relative(root);
  if (ec || rel.empty() || *rel.begin() == "..") return path;
  return rel.generic_string();
}

}  // namespace imubench
