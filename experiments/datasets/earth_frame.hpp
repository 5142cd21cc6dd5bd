// The earth frames users' tools speak, converted at the border: imubench computes in ENU (x east,
// y north, z up; docs/conventions.md). NED (x north, y east, z down) and NWU (x north, y west,
// z up) differ from ENU by a fixed rotation of the earth axes; the body frame (the sensor's own
// axes) is the same in all three, so q_fb = q_fe ⊗ q_eb.
#pragma once

#include <string>

#include "algorithms/core/types.hpp"

namespace imubench::datasets {

enum class EarthFrame { enu, ned, nwu };
/// "enu" | "ned" | "nwu"; throws std::invalid_argument naming the known ones.
EarthFrame parse_earth_frame(const std::string& s);
const char* frame_name(EarthFrame f);
/// q_fe: the rotation taking ENU coordinates to frame f's (v_f = q_fe v_enu).
Quat enu_to(EarthFrame f);
/// An ENU attitude q_eb in frame f, and back.
Quat from_enu(const Quat& q_eb, EarthFrame f);
Quat to_enu(const Quat& q_fb, EarthFrame f);

}  // namespace imubench::datasets
