// Device presets (spec-synth §4.5) as TOML text merged under the user's [synth.sensor.*] and
// [synth.temperature] keys. Wagyromag numbers come from ../shared/data/wagyromag-rig/calibration.json
// (gains, zeros) and the rest-noise measurements of §4.6; mems16 from the PyShoe/BROAD rests.
#include "synth/presets.hpp"

namespace imubench::synth {

namespace {

constexpr const char* kIdeal = R"(
[sensor.acc]
scale_err = 0.0
nonorth_deg = 0.0
misalign_deg = 0.0
acc_bias0_m_s2 = 0.0
acc_noise_sd_mg = 0.0
[sensor.gyr]
scale_err = 0.0
nonorth_deg = 0.0
misalign_deg = 0.0
gyr_bias0_dps = 0.0
gyr_noise_sd_dps = 0.0
[sensor.mag]
scale_err = 0.0
nonorth_deg = 0.0
misalign_deg = 0.0
soft_iron = 0.0
hard_iron_ut = 0.0
mag_noise_sd_ut = 0.0
[temperature]
temp_ambient_c = 25.0
temp_self_heat_c = 0.0
temp_rw_c_rts = 0.0
temp_noise_c = 0.0
)";

// sigma = 0.01 g, 1 dps, 0.25 uT at 40 Hz, written as densities (sigma / sqrt(40)).
constexpr const char* kThesisWhite = R"(
[sensor.acc]
scale_err = 0.0
nonorth_deg = 0.0
misalign_deg = 0.0
acc_bias0_m_s2 = 0.0
acc_noise_density_mg_rthz = 1.5811388300841898
[sensor.gyr]
scale_err = 0.0
nonorth_deg = 0.0
misalign_deg = 0.0
gyr_bias0_dps = 0.0
gyr_noise_density_dps_rthz = 0.15811388300841897
[sensor.mag]
scale_err = 0.0
nonorth_deg = 0.0
misalign_deg = 0.0
soft_iron = 0.0
hard_iron_ut = 0.0
mag_noise_density_ut_rthz = 0.039528470752104744
[temperature]
temp_ambient_c = 25.0
temp_self_heat_c = 0.0
temp_rw_c_rts = 0.0
temp_noise_c = 0.0
)";

constexpr const char* kWagyromag = R"(
[sensor.acc]
acc_range_g = 3.0
acc_gain_counts_per_m_s2 = [4.609551678867587, 4.507983073350209, 4.458488883039266]
acc_zero_counts = [805.5, 804.5, 809.0]
acc_count_min = 0
acc_count_max = 1023
acc_noise_sd_mg = 7.9
[sensor.gyr]
gyr_range_dps = 2000.0
gyr_gain_counts_per_dps = [0.0808097044502288, 0.0781311725956602, 0.20198038137372784]
gyr_zero_counts = [765.0, 765.0, 383.0]
gyr_count_min = 0
gyr_count_max = 1023
gyr_noise_sd_dps = 1.0
gyr_temp_coeff_dps_per_c = 1.2
gyr_temp_coeff_sign = "positive"
[sensor.mag]
mag_range_gauss = 4.0
mag_gain_counts_per_gauss = [1205.9220749711233, 1370.9553014631679, 1183.7110369792977]
mag_zero_counts = 0.0
mag_count_min = -2048
mag_count_max = 2047
mag_noise_sd_ut = 0.25
[temperature]
temp_self_heat_c = 10.0
temp_self_heat_tau_s = 480.0
temp_lsb_c = 0.32
)";

// Full scale over 10 bits: 6 g / 1024, 4000 dps / 1024, 8 Gauss / 1024.
constexpr const char* kWagyromagNominal = R"(
[sensor.acc]
acc_range_g = 3.0
acc_gain_counts_per_g = 170.66666666666666
acc_zero_counts = 512.0
acc_count_min = 0
acc_count_max = 1023
acc_noise_sd_mg = 7.9
[sensor.gyr]
gyr_range_dps = 2000.0
gyr_gain_counts_per_dps = 0.256
gyr_zero_counts = 512.0
gyr_count_min = 0
gyr_count_max = 1023
gyr_noise_sd_dps = 1.0
gyr_temp_coeff_dps_per_c = 1.2
gyr_temp_coeff_sign = "positive"
[sensor.mag]
mag_range_gauss = 4.0
mag_gain_counts_per_gauss = 128.0
mag_zero_counts = 0.0
mag_count_min = -512
mag_count_max = 511
mag_noise_sd_ut = 0.25
[temperature]
temp_self_heat_c = 10.0
temp_self_heat_tau_s = 480.0
temp_lsb_c = 0.32
)";

constexpr const char* kMems16 = R"(
[sensor.acc]
acc_range_g = 8.0
acc_gain_counts_per_g = 4096.0
acc_count_min = -32768
acc_count_max = 32767
acc_noise_density_mg_rthz = 0.35
acc_bias_rw_mg_rts = 0.02
[sensor.gyr]
gyr_range_dps = 2000.0
gyr_gain_counts_per_dps = 16.384
gyr_count_min = -32768
gyr_count_max = 32767
gyr_noise_density_dps_rthz = 0.008
gyr_bias_rw_dps_rts = 0.0005
gyr_bias_inst_dps = 0.003
gyr_temp_coeff_dps_per_c = 0.02
[sensor.mag]
mag_range_ut = 4900.0
mag_gain_counts_per_ut = 6.666666666666667
mag_count_min = -32768
mag_count_max = 32767
mag_noise_density_ut_rthz = 0.03
[temperature]
temp_self_heat_c = 3.0
temp_self_heat_tau_s = 300.0
)";

// spec-calibration §7: normal draws, unlisted terms off.
constexpr const char* kCalibThesis = R"(
[sensor.acc]
model_dist = "normal"
scale_err = 0.02
nonorth_deg = 0.5
misalign_deg = 1.0
acc_bias0_m_s2 = 0.2942
acc_noise_sd_mg = 5.0
acc_lsb_mg = 22.0
[sensor.gyr]
model_dist = "normal"
scale_err = 0.02
nonorth_deg = 0.5
misalign_deg = 1.0
gyr_bias0_dps = 1.0
gyr_noise_sd_dps = 0.1
gyr_temp_coeff_dps_per_c = 0.05
[sensor.mag]
model_dist = "normal"
scale_err = 0.05
nonorth_deg = 2.0
misalign_deg = 2.0
hard_iron_ut = 10.0
soft_iron = 0.0
mag_noise_sd_ut = 0.3
[temperature]
temp_ambient_c = 25.0
temp_self_heat_c = 0.0
temp_rw_c_rts = 0.0
temp_noise_c = 0.0
)";

// limb_pitch's thesis error sources: angle random walk and a dynamic gyro bias (spec §3.2).
constexpr const char* kLimbExtra = R"(
[sensor.gyr]
gyr_bias0_dps = [-2.0, 2.0]
gyr_bias_rw_dps_rts = 0.02
)";

}  // namespace

const char* const kPresetNames[] = {"ideal", "thesis_white", "wagyromag", "wagyromag_nominal", "mems16", "calib_thesis",
                                    nullptr};

toml::table preset_table(const std::string& name, const std::string& scenario) {
  const char* text = nullptr;
  if (name == "ideal") text = kIdeal;
  else if (name == "thesis_white") text = kThesisWhite;
  else if (name == "wagyromag") text = kWagyromag;
  else if (name == "wagyromag_nominal") text = kWagyromagNominal;
  else if (name == "mems16") text = kMems16;
  else if (name == "calib_thesis") text = kCalibThesis;
  if (!text) return {};
  toml::table t = toml::parse(text);
  if (name == "thesis_white" && scenario == "limb_pitch") {
    toml::table extra = toml::parse(kLimbExtra);
    for (auto& [k, v] : *extra["sensor"]["gyr"].as_table()) t["sensor"]["gyr"].as_table()->insert_or_assign(k, v);
  }
  return t;
}

}  // namespace imubench::synth
