// `imubench rig-calibration`: the Wagyromag rig's own calibration (calibration.json, the author's
// Ka/Ra/ba, Kg/Rg/bg, S/T/b) shown in the y = S·T·M·u + b form of docs/studies/calibration.md#sensor-model (LQ of A),
// with no fit: results/real/wagyromag_rig_calibration.{md,csv,tex}.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "algorithms/core/conventions.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/datasets/wagyromag_rig.hpp"

namespace imubench::cli {

int cmd_rig_calibration(const std::string& out_dir) {
  const datasets::WagyromagCalibration cal = datasets::wagyromag_calibration();
  struct Row {
    const char* triad;
    const char* unit_u;
    const SensorModel* m;
  };
  const Row rows[3] = {{"acc", "m/s^2", &cal.acc}, {"gyr", "deg/s", &cal.gyr}, {"mag", "G", &cal.mag}};
  std::filesystem::create_directories(out_dir);
  const std::string stem = out_dir + "/wagyromag_rig_calibration";
  std::ofstream csv(stem + ".csv"), md(stem + ".md"), tex(stem + ".tex");
  if (!csv || !md || !tex) throw std::runtime_error("cannot write " + stem + ".{csv,md,tex}");
  csv << "triad,unit_u,s_x,s_y,s_z,alpha_deg,beta_deg,gamma_deg,phi_deg,theta_deg,psi_deg,b_x,b_y,b_z,status\n";
  md << "# Wagyromag rig: the author's calibration in the S T M form (no fit)\n\n"
     << "y (counts) = S·T·M·u + b; S in counts per unit of u, T's angles between the sensing axes "
        "(90 = orthogonal), M = Rz(psi) Ry(theta) Rx(phi); from `calibration.json` by LQ of A "
        "(docs/studies/calibration.md#decomposition).\n\n"
     << "| triad | u | s_x | s_y | s_z | alpha | beta | gamma | phi | theta | psi | b_x | b_y | b_z | status |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  tex << "\\begin{tabular}{llrrrrrrrrrrrr}\n\\hline\ntriad & u & $s_x$ & $s_y$ & $s_z$ & $\\alpha$ & $\\beta$ & $\\gamma$ & "
         "$\\phi$ & $\\theta$ & $\\psi$ & $b_x$ & $b_y$ & $b_z$ \\\\\n\\hline\n";
  for (const Row& r : rows) {
    SensorModel::Parts p{};
    const Status st = r.m->parts(p);
    const std::string code = st.is_failed() ? st.code : "ok";
    const double v[12] = {p.s.x(), p.s.y(), p.s.z(), rad2deg(p.alpha), rad2deg(p.beta), rad2deg(p.gamma),
                          rad2deg(p.phi), rad2deg(p.theta), rad2deg(p.psi), r.m->b.x(), r.m->b.y(), r.m->b.z()};
    csv << r.triad << "," << r.unit_u;
    md << "| " << r.triad << " | " << r.unit_u;
    tex << r.triad << " & " << r.unit_u;
    for (double x : v) {
      csv << fmt::format(",{}", x);
      md << fmt::format(" | {:.5g}", x);
      tex << fmt::format(" & {:.5g}", x);
    }
    csv << "," << code << "\n";
    md << " | " << code << " |\n";
    tex << " \\\\\n";
  }
  md << "\nAngles in degrees; b in counts. The magnetometer's T is the author's unit-diagonal T_lit (docs/studies/calibration.md#form), "
        "here re-expressed with unit rows; acc and gyro R are Ferraris form (unit rows).\n";
  tex << "\\hline\n\\end{tabular}\n";
  return 0;
}

}  // namespace imubench::cli
