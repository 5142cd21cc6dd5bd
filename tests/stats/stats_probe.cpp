// Reads a JSON array of requests on stdin and writes the answers of experiments/engine/statistics.hpp
// as a JSON array on stdout, for test_statistics_scipy.py to compare with scipy.stats.
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/engine/statistics.hpp"

using nlohmann::json;
using namespace imubench::engine;

namespace {

json answer(const json& q) {
  const std::string op = q.at("op");
  if (op == "bootstrap") {
    const auto ci = stats::bootstrap_mean_ci(q.at("x").get<std::vector<double>>(), q.at("seed").get<std::uint64_t>(),
                                             q.at("resamples").get<std::size_t>(), q.at("level").get<double>());
    return {ci.lo, ci.hi};
  }
  if (op == "wilcoxon") {
    const auto r = stats::wilcoxon_signed_rank(q.at("d").get<std::vector<double>>());
    return {{"statistic", r.statistic}, {"p", r.p}, {"n", r.n}, {"exact", r.exact}};
  }
  if (op == "holm") return stats::holm(q.at("p").get<std::vector<double>>());
  if (op == "ranks") return stats::average_ranks(q.at("x").get<std::vector<double>>());
  if (op == "median_iqr") {
    const auto s = stats::median_iqr(q.at("x").get<std::vector<double>>());
    return {s.median, s.q1, s.q3};
  }
  if (op == "friedman") {
    const auto f = stats::friedman_nemenyi(q.at("values").get<std::vector<std::vector<double>>>(), q.at("larger_is_better").get<bool>());
    return {{"chi2", f.chi2}, {"p", f.p}, {"average_rank", f.average_rank}, {"q_alpha", f.q_alpha}, {"cd", f.cd}};
  }
  if (op == "srange") return stats::studentized_range_quantile(q.at("p").get<double>(), q.at("k").get<std::size_t>());
  if (op == "kendall") return stats::kendall_tau_b(q.at("x").get<std::vector<double>>(), q.at("y").get<std::vector<double>>());
  throw std::invalid_argument("unknown op " + op);
}

}  // namespace

int main() {
  const std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
  json out = json::array();
  for (const auto& q : json::parse(text)) out.push_back(answer(q));
  std::cout << out.dump() << "\n";
  return 0;
}
