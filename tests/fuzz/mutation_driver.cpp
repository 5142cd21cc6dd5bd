// Seeded mutation driver for the fuzz targets (when clang's libFuzzer is not used): every seed file
// as is, then mutants of them (byte flips, insertions, deletions, repeated chunks, splices with
// another seed, tokens that readers get wrong: nan, inf, 1e999, quotes, delimiters, huge sizes),
// from a fixed seed, until the iteration count or the time limit. Same seed, same inputs.
//   DRIVER SEED_FILE_OR_DIR... [--iterations N] [--seconds S] [--seed X]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_target.hpp"

namespace {

std::uint64_t splitmix64(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

const char* const kTokens[] = {"nan",
                               "inf",
                               "-inf",
                               "1e999",
                               "5e-324",
                               "0x1p3",
                               "\"",
                               "\"\"",
                               ",",
                               ";",
                               "\n",
                               "\r\n",
                               "\t",
                               "",
                               "-",
                               "+",
                               "e",
                               "2147483647",
                               "4294967295",
                               "-1",
                               "\xff\xff\xff\x7f",
                               "\x00\x00\x00\x00",
                               "[",
                               "]",
                               "{",
                               "}",
                               ":",
                               "null",
                               "true",
                               "\"A\"",
                               "1e308",
                               "MATLAB",
                               "\x89HDF\r\n\x1a\n",
                               "=",  // TOML (the config target)
                               "[[",
                               "]]",
                               "\"\"\"",
                               "'",
                               "#",
                               ".",
                               "1e9",
                               "{ logspace = [0, 3, 100000000] }",
                               "{ range = [1.0, nan, 1.0] }",
                               "[quick]",
                               "[[sweep]]",
                               "needs = [\"x\"]"};

std::string mutate(const std::string& in, const std::vector<std::string>& seeds, std::uint64_t& rng) {
  std::string s = in;
  const int steps = 1 + static_cast<int>(splitmix64(rng) % 4);
  for (int i = 0; i < steps; ++i) {
    const std::size_t pos = s.empty() ? 0 : splitmix64(rng) % (s.size() + 1);
    switch (splitmix64(rng) % 7) {
      case 0:
        if (!s.empty()) s[std::min(pos, s.size() - 1)] ^= static_cast<char>(1u << (splitmix64(rng) % 8));
        break;
      case 1:
        if (!s.empty()) s[std::min(pos, s.size() - 1)] = static_cast<char>(splitmix64(rng) & 0xFF);
        break;
      case 2:
        s.insert(pos, kTokens[splitmix64(rng) % (sizeof(kTokens) / sizeof(*kTokens))]);
        break;
      case 3:
        if (!s.empty()) s.erase(pos, 1 + splitmix64(rng) % 16);
        break;
      case 4:
        if (!s.empty()) {
          const std::size_t len = 1 + splitmix64(rng) % 64;
          s.insert(pos, s.substr(std::min(pos, s.size() - 1), len));
        }
        break;
      case 5: {  // splice: our head, another seed's tail
        const std::string& o = seeds[splitmix64(rng) % seeds.size()];
        if (!o.empty()) s = s.substr(0, pos) + o.substr(splitmix64(rng) % o.size());
        break;
      }
      default:
        s.resize(pos);
        break;  // truncate
    }
  }
  return s.size() > (1u << 20) ? s.substr(0, 1u << 20) : s;
}

void run(const std::string& s) { LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()); }

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> seeds;
  long iterations = 20000;
  double seconds = 5.0;
  std::uint64_t rng = 0x1A2B3C4D5E6F7788ull;
  auto load = [&](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--iterations" && i + 1 < argc)
      iterations = std::stol(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc)
      seconds = std::stod(argv[++i]);
    else if (a == "--seed" && i + 1 < argc)
      rng = std::stoull(argv[++i]);
    else if (std::filesystem::is_directory(a)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(a))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) load(f);
    } else {
      load(a);
    }
  }
  if (seeds.empty()) {
    std::fprintf(stderr, "mutation_driver: no seed files\n");
    return 2;
  }
  for (const auto& s : seeds) run(s);
  const auto start = std::chrono::steady_clock::now();
  long done = 0;
  for (; done < iterations; ++done) {
    if (done % 64 == 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > seconds) break;
    run(mutate(seeds[splitmix64(rng) % seeds.size()], seeds, rng));
  }
  std::printf("mutation_driver: %zu seeds, %ld mutants, no crash\n", seeds.size(), done);
  return 0;
}
