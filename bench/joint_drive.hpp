#pragma once
// A joint's reflected rotor inertia and friction (the CRS lab model, docs/model_format.md) as the
// benchmarks' numeric baselines (rne.cpp, rne_tree.cpp) read them from the model and apply them.

#include "gendyn/model/robot_model.hpp"

namespace gendyn_bench {

struct JointDrive {
  double rotor = 0;  // N² J_m
  bool friction = false, band = false;
  double vp = 0, vn = 0, cp = 0, cn = 0, vb = 0, slope = 0;

  static JointDrive of(const gendyn::model::Joint& j) {
    JointDrive d;
    if (j.motor.present) d.rotor = j.motor.gear_ratio.value * j.motor.gear_ratio.value * j.motor.rotor_inertia.value;
    const gendyn::model::Friction& f = j.friction;
    d.friction = f.present;
    d.band = f.has_band;
    d.vp = f.viscous_pos.value;
    d.vn = f.viscous_neg.value;
    d.cp = f.coulomb_pos.value;
    d.cn = f.coulomb_neg.value;
    d.vb = f.band_velocity.value;
    d.slope = f.band_slope.value;
    return d;
  }

  // The friction torque at joint velocity v (0 without friction).
  double friction_at(double v) const noexcept {
    if (!friction) return 0.0;
    if (band) return v > vb ? vp * v + cp : (v < -vb ? vn * v + cn : slope * v);
    return v > 0.0 ? vp * v + cp : (v < 0.0 ? vn * v + cn : 0.0);
  }
};

}  // namespace gendyn_bench
