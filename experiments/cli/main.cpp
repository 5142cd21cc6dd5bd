// The `imubench` command: list, run, merge, report, compare, synth, apply, correct, score, rig-calibration.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <malloc.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "algorithms/registry.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/engine/added_row.hpp"
#include "experiments/engine/compare.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/tuners.hpp"
#include "experiments/workspace/workspace.hpp"
#include "synth/synth.hpp"

using namespace imubench;

namespace {

std::string type_name(ParamType t) {
  switch (t) {
    case ParamType::boolean: return "bool";
    case ParamType::integer: return "int";
    case ParamType::real: return "real";
    case ParamType::choice: return "choice";
  }
  return "?";
}

int cmd_list(const std::string& what) {
  auto family = [&](Family f, const char* title) {
    std::printf("%s\n", title);
    for (const auto& a : algorithms()) {
      if (a.family != f) continue;
      std::printf("  %-18s %s\n", a.name.c_str(), a.description.c_str());
      for (const auto& p : a.params) {
        std::string range;
        if (p.type == ParamType::choice) range = fmt::format("{{{}}}", fmt::join(p.choices, ", "));
        else if (p.type != ParamType::boolean) range = fmt::format("[{}, {}]", p.min, p.max);
        std::printf("      %-22s %-6s default %-10s %-18s %s%s\n", p.name.c_str(), type_name(p.type).c_str(),
                    param_value_str(p.default_value).c_str(), range.c_str(), p.unit.empty() ? "" : ("(" + p.unit + ") ").c_str(),
                    p.doc.c_str());
      }
    }
  };
  const bool all = what.empty();
  if (all || what == "calibrators") family(Family::calibrator, "calibrators");
  if (all || what == "detectors") family(Family::detector, "detectors");
  if (all || what == "filters") family(Family::filter, "filters");
  if (all || what == "tuners") {
    std::printf("tuners\n");
    for (const auto& [n, d] : engine::tuner_list()) std::printf("  %-18s %s\n", n.c_str(), d.c_str());
  }
  if (all || what == "synth") {
    std::printf("synth keys\n");
    for (const auto& k : synth::list_keys()) std::printf("  %-48s = %-14s %s\n", k.key.c_str(), k.default_value.c_str(), k.doc.c_str());
  }
  return 0;
}

// "k/N" with 1 <= k <= N: two plain decimal numbers, nothing else (no sign, no fraction, one slash).
std::pair<std::size_t, std::size_t> parse_shard(const std::string& s) {
  auto number = [&](std::string_view part) {
    std::size_t v = 0;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || r.ec != std::errc() || r.ptr != part.data() + part.size() || !std::isdigit(static_cast<unsigned char>(part[0])))
      throw std::invalid_argument("--shard '" + s + "': expected k/N with whole numbers 1 <= k <= N, e.g. 2/4");
    return v;
  };
  const auto slash = s.find('/');
  if (slash == std::string::npos) throw std::invalid_argument("--shard '" + s + "': expected k/N, e.g. 2/4");
  const std::string_view v(s);
  const std::size_t k = number(v.substr(0, slash)), n = number(v.substr(slash + 1));
  if (n < 1 || k < 1 || k > n) throw std::invalid_argument("--shard '" + s + "': need 1 <= k <= N (1-based)");
  return {k, n};
}

// The input flags apply, correct and score share (generic_recording.hpp says what each does).
void add_input_flags(CLI::App* cmd, cli::InputArgs& in, bool with_mat = true) {
  cmd->add_option("--gyr-unit", in.gyr_unit, "rad_s | dps | counts (default: the column's unit suffix, else rad_s)")
      ->check(CLI::IsMember({"rad_s", "dps", "counts"}));
  cmd->add_option("--acc-unit", in.acc_unit, "m_s2 | g | counts (default: the suffix, else m_s2)")
      ->check(CLI::IsMember({"m_s2", "g", "counts"}));
  cmd->add_option("--mag-unit", in.mag_unit, "ut | gauss | nt | counts (default: the suffix, else ut)")
      ->check(CLI::IsMember({"ut", "gauss", "nt", "counts"}));
  cmd->add_option("--time-unit", in.time_unit, "s | ms | us | ns: unit of the time column (default: its suffix, else s)")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}));
  cmd->add_option("--columns", in.columns, "CSV column of each role, e.g. t=timestamp,gyr_x=gx,gyr_y=gy,gyr_z=gz");
  cmd->add_option("--delimiter", in.delimiter, "CSV delimiter: one character, or tab, space, comma, semicolon (default ,)");
  cmd->add_option("--fs", in.fs_hz, "sampling rate (Hz) when the input has no time column (it must agree with one)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--nonfinite", in.nonfinite,
                  "error | skip | hold: a NaN/inf sample is an error (default), dropped, or held at the previous value")
      ->check(CLI::IsMember({"error", "skip", "hold"}));
  cmd->add_flag("--trust-units", in.trust_units, "skip the unit plausibility checks (|w| range, median |a| and |m|)");
  if (with_mat) cmd->add_option("--mat-vars", in.mat_vars, "gyr=..,acc=..,mag=..,t=.. variable names of a .mat input");
}

// CLI11 reports an unknown first word as a missing subcommand; name it instead.
bool unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == argv[1]) return false;
  std::string known;
  for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) known += (known.empty() ? "" : ", ") + sub->get_name();
  std::fprintf(stderr, "imubench: error: unknown subcommand '%s' (known: %s; imubench --help)\n", argv[1], known.c_str());
  return true;
}

// run --with NAME and the flags that describe its row (experiments/engine/added_row.hpp).
void add_with_flags(CLI::App* run, engine::AddedRow& with) {
  run->add_option("--with", with.name, "add a row for this registered algorithm, run on the base run's work items (docs/statistics.md)");
  auto row_flag = [&](CLI::Option* o) { o->needs(run->get_option("--with")); };
  row_flag(run->add_option("--label", with.label, "--with: the row's label (default: the algorithm's name)"));
  row_flag(run->add_option("--param", with.params, "--with: k=v fixed parameter (repeatable)"));
  row_flag(
      run->add_option("--grid", with.grid, "--with: k=v1,v2,.. | k=linspace:a:b:n | k=logspace:a:b:n | k=range:a:b:step (repeatable)"));
  row_flag(run->add_option("--tuner", with.tuner, "--with: a continuous tuner from the best grid point (imubench list tuners)"));
  row_flag(run->add_option("--tune", with.tune, "--with: k=lo:hi (or k for its whole range), a parameter the tuner moves (repeatable)"));
  row_flag(run->add_option("--base", with.base, "--with: the base run folder (default: the workspace's run of the config)")
               ->check(CLI::ExistingDirectory));
}

CLI::App* add_apply(CLI::App& app, cli::ApplyArgs& aa, std::vector<std::string>& params) {
  auto* apply = app.add_subcommand("apply", "run one registered algorithm on a recording (CSV, .mat or a dataset's recording)");
  apply->add_option("algorithm", aa.algorithm, "registry name (imubench list)")->required();
  apply->add_option("input", aa.input, "recording: generic CSV t,gyr_x..z,acc_x..z[,mag_x..z] or MATLAB .mat")->check(CLI::ExistingFile);
  apply->add_option("--dataset", aa.dataset, "read the recording through a dataset adapter instead (e.g. wagyromag_rig)");
  apply->add_option("--recording", aa.recording, "recording id of --dataset, or a unique prefix or suffix of one (e.g. 01)");
  apply->add_flag("--inputs", aa.inputs,
                  "detectors: append |a| (m/s^2), |w| (rad/s) and the reference marker (active_ref) when the recording has one");
  apply->add_option("--param", params, "k=v parameter (repeatable)");
  apply->add_option("--out", aa.out, "output file (default stdout)");
  apply->add_option("--frame", aa.frame, "earth frame of the output quaternions: enu (default) | ned | nwu")
      ->check(CLI::IsMember({"enu", "ned", "nwu"}));
  apply->add_flag("--euler", aa.euler, "filters: also write roll_deg, pitch_deg, yaw_deg (ZYX, in --frame)");
  add_input_flags(apply, aa.in);
  return apply;
}

int apply_with_params(cli::ApplyArgs& aa, const std::vector<std::string>& params) {
  for (const auto& p : params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--param '" + p + "': expected k=v");
    aa.params[p.substr(0, eq)] = parse_param_text(p.substr(eq + 1));
  }
  if (aa.input.empty() == aa.dataset.empty()) throw std::invalid_argument("apply: give either an input file or --dataset (not both)");
  if (!aa.dataset.empty() && aa.recording.empty()) throw std::invalid_argument("apply: --dataset needs --recording");
  if (aa.dataset.empty() && !aa.recording.empty()) throw std::invalid_argument("apply: --recording needs --dataset");
  return cli::cmd_apply(aa);
}

CLI::App* add_correct(CLI::App& app, cli::CorrectArgs& ca) {
  auto* correct = app.add_subcommand("correct", "apply saved calibrations (MODEL.json, one per sensor) to a recording");
  correct->add_option("input", ca.input, "recording (generic CSV or .mat)")->required()->check(CLI::ExistingFile);
  correct->add_option("--model", ca.models, "MODEL.json written by `imubench apply CALIBRATOR` (repeatable: acc, gyr, mag)")
      ->required()
      ->check(CLI::ExistingFile);
  correct->add_option("--out", ca.out, "output CSV (default stdout); triad columns carry their units (gyr_x_rad_s, acc_x_m_s2, mag_x_ut)");
  add_input_flags(correct, ca.in);
  return correct;
}

CLI::App* add_score(CLI::App& app, cli::ScoreArgs& sc) {
  auto* score = app.add_subcommand("score", "score an estimate made by any tool: orientation, 1-D angle, detection or calibration metrics");
  score->add_option("estimate", sc.estimate, "CSV with qw,qx,qy,qz | angle_deg | active[,score] columns, or a MODEL.json")
      ->required()
      ->check(CLI::ExistingFile);
  score
      ->add_option("--truth", sc.truth,
                   "reference CSV (qw..qz, angle_ref_deg, active_ref, movement; or a synth CSV), or a session for a MODEL.json")
      ->check(CLI::ExistingFile);
  score->add_option("--dataset", sc.dataset, "score against a dataset recording's truth (e.g. broad, wagyromag_rig)");
  score->add_option("--recording", sc.recording, "recording id of --dataset, or a unique prefix or suffix");
  score->add_option("--json", sc.json_out, "also write the metrics as JSON to this file (- for stdout)");
  score->add_option("--frame", sc.frame, "earth frame of the estimate's quaternions: enu (default) | ned | nwu")
      ->check(CLI::IsMember({"enu", "ned", "nwu"}));
  score->add_option("--truth-frame", sc.truth_frame, "earth frame of the --truth quaternions (default enu)")
      ->check(CLI::IsMember({"enu", "ned", "nwu"}));
  score->add_option("--warmup-s", sc.warmup_s, "seconds at the start not scored (default: the dataset's rule, else 0)")
      ->check(CLI::NonNegativeNumber);
  score->add_flag("--remove-heading-offset", sc.remove_heading_offset, "remove the mean heading error first (6D filters, BROAD's rule)");
  add_input_flags(score, sc.in, false);
  return score;
}

struct CompareArgs {
  std::string a, b, metric, json;
};

CLI::App* add_compare(CLI::App& app, CompareArgs& c) {
  auto* cmd = app.add_subcommand("compare", "paired differences of the rows two runs share, with intervals and p-values");
  cmd->add_option("run_a", c.a, "run folder A")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("run_b", c.b, "run folder B (the difference is B - A)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--metric", c.metric, "metric to compare (default: the runs' headline metric)");
  cmd->add_option("--json", c.json, "also write the comparison as JSON to this file (- : to stdout, instead of the table)");
  return cmd;
}

int cmd_compare(const CompareArgs& a) {
  const engine::Comparison c = engine::compare_runs(a.a, a.b, a.metric);
  if (a.json != "-") std::fputs(engine::comparison_markdown(c).c_str(), stdout);
  if (!a.json.empty()) cli::write_output(a.json == "-" ? "" : a.json, engine::comparison_json(c));
  return 0;
}

int run_main(int argc, char** argv) {
  // Keep freed memory in the process: the spectral detectors' per-signal caches (~2 MB) would
  // otherwise be returned to the kernel and faulted in again for every signal (5x slower ltsd).
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64-bit
  CLI::App app{"imubench: benchmark harness for magnetic and inertial sensor signal processing"};
  app.require_subcommand(1);

  std::string list_what;
  auto* list = app.add_subcommand("list", "names, parameters, defaults and references of the registered algorithms");
  list->add_option("what", list_what, "calibrators | detectors | filters | tuners | synth")
      ->check(CLI::IsMember({"calibrators", "detectors", "filters", "tuners", "synth"}));

  engine::RunOptions ro;
  std::string run_config, shard = "1/1", progress = "auto";
  std::size_t trials = 0;
  auto* run = app.add_subcommand("run", "run an experiment config");
  run->add_option("config", run_config, "experiment config (TOML)")->required()->check(CLI::ExistingFile);
  auto* run_out =
      run->add_option("--out", ro.out, "output folder (default results/runs/NAME); a run folder there is replaced (--resume: continued)");
  run->add_option("--threads", ro.threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  run->add_option("--trials", trials, "override the Monte Carlo trial count")->check(CLI::PositiveNumber);
  run->add_option("--shard", shard, "run the deterministic slice k of N (1-based): work item i belongs to shard (i mod N) + 1");
  run->add_flag("--resume", ro.resume, "skip work items whose results exist");
  run->add_flag("--quick", ro.quick, "apply the config's [quick] overrides");
  run->add_flag("--quiet", ro.quiet, "no progress line");
  run->add_option("--progress", progress, "auto | plain | none")->check(CLI::IsMember({"auto", "plain", "none"}));
  engine::AddedRow with;
  add_with_flags(run, with);

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  auto* merge = app.add_subcommand("merge", "combine shard outputs into exactly what one process would have written");
  merge->add_option("dirs", merge_dirs, "shard output folders")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", merge_out, "merged output folder")->required();

  std::vector<std::string> order_configs;
  auto* order = app.add_subcommand("order", "print config files so that each follows the configs it needs (`needs`)");
  order->add_option("configs", order_configs, "config files")->required()->check(CLI::ExistingFile);

  CompareArgs ca_args;
  auto* compare = add_compare(app, ca_args);

  std::string report_dir;
  auto* report = app.add_subcommand("report", "re-render the summary and tables of a run folder");
  report->add_option("dir", report_dir, "run folder")->required()->check(CLI::ExistingDirectory);

  cli::SynthArgs sa;
  auto* syn = app.add_subcommand("synth", "write one synthesized signal with all its truth columns");
  syn->add_option("config", sa.config, "experiment or synth config (TOML)")->required()->check(CLI::ExistingFile);
  syn->add_option("--out", sa.out, "output CSV (a FILE.json sidecar is written beside it)")->required();
  syn->add_option("--cell", sa.cell, "source cell (default 0)");
  syn->add_option("--trial", sa.trial, "trial index (default 0)");

  cli::ApplyArgs aa;
  std::vector<std::string> params;
  auto* apply = add_apply(app, aa, params);

  cli::CorrectArgs ca;
  auto* correct = add_correct(app, ca);

  cli::ScoreArgs sc;
  auto* score = add_score(app, sc);

  std::string rig_out = "results/real";
  auto* rig = app.add_subcommand("rig-calibration", "the Wagyromag rig's own calibration in the S T M form (no fit)");
  rig->add_option("--out", rig_out, "output folder (default results/real)");

  if (unknown_subcommand(app, argc, argv)) return 2;
  CLI11_PARSE(app, argc, argv);
  try {
    if (*list) return cmd_list(list_what);
    if (*order) {
      for (const auto& c : engine::dependency_order(order_configs)) std::printf("%s\n", c.c_str());
      return 0;
    }
    // The workspace (reference tables, runs, data root) of what a command works on.
    if (*run) Workspace::install(Workspace::discover(run_config));
    if (*merge) Workspace::install(Workspace::discover(merge_dirs.front()));
    if (*report) Workspace::install(Workspace::discover(report_dir));
    if (*compare) Workspace::install(Workspace::discover(ca_args.a));
    if (*run) {
      if (run_out->count() > 0 && ro.out.empty()) throw std::invalid_argument("--out is empty: give a folder");
      std::tie(ro.shard_k, ro.shard_n) = parse_shard(shard);
      ro.progress = progress;
      if (trials > 0) ro.trials = trials;
      const std::string out = with.name.empty() ? engine::run_experiment(run_config, ro) : engine::run_with_row(run_config, with, ro);
      if (!ro.quiet) std::fprintf(stderr, "run written to %s\n", out.c_str());
      return 0;
    }
    if (*merge) {
      engine::merge_runs(merge_dirs, merge_out);
      return 0;
    }
    if (*report) {
      engine::report_run(report_dir);
      return 0;
    }
    if (*compare) return cmd_compare(ca_args);
    if (*syn) return cli::cmd_synth(sa);
    if (*apply) return apply_with_params(aa, params);
    if (*correct) return cli::cmd_correct(ca);
    if (*score) return cli::cmd_score(sc);
    if (*rig) return cli::cmd_rig_calibration(rig_out);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imubench: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace

// Output to stdout is an output too: a full device or a closed pipe is an error, not exit 0.
int main(int argc, char** argv) {
  const int rc = run_main(argc, argv);
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "imubench: error: writing to standard output failed (%s)\n", std::strerror(errno));
    return rc != 0 ? rc : 2;
  }
  return rc;
}
