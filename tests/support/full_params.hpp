#pragma once
// The regressor's full parameter vector π, read back by name (kFullParamNames: "Ixx_3", "m_0",
// "fv_pos_2", ...): the ten inertial parameters of each body (m, m c, I about its frame's origin)
// into BodyParams, a joint's (rotor inertia, friction) into the reference's fields.

#include <Eigen/Dense>

#include <cstddef>
#include <string>
#include <vector>

#include "reference/numeric_rnea.hpp"

namespace gendyn_test {

struct FullParam {
  std::string kind;   // "Ixx", "m", "Ia", "fv_pos", ...
  std::size_t index;  // the name's suffix
};

inline FullParam parse_full_param(const std::string& name) {
  const std::size_t us = name.rfind('_');
  return {name.substr(0, us), static_cast<std::size_t>(std::stoul(name.substr(us + 1)))};
}

struct BodyParams {
  explicit BodyParams(std::size_t bodies) : m(bodies, 0.0), h(bodies, Eigen::Vector3d::Zero()), io(bodies, Eigen::Matrix3d::Zero()) {}
  std::vector<double> m;
  std::vector<Eigen::Vector3d> h;   // m c
  std::vector<Eigen::Matrix3d> io;  // about the body frame's origin

  // Sets body `body`'s parameter `kind` to v; false if `kind` is not an inertial parameter.
  bool set(const std::string& kind, std::size_t body, double v) {
    if (kind == "m") m[body] = v;
    else if (kind == "mx") h[body](0) = v;
    else if (kind == "my") h[body](1) = v;
    else if (kind == "mz") h[body](2) = v;
    else if (kind == "Ixx") io[body](0, 0) = v;
    else if (kind == "Iyy") io[body](1, 1) = v;
    else if (kind == "Izz") io[body](2, 2) = v;
    else if (kind == "Ixy") io[body](0, 1) = io[body](1, 0) = v;
    else if (kind == "Ixz") io[body](0, 2) = io[body](2, 0) = v;
    else if (kind == "Iyz") io[body](1, 2) = io[body](2, 1) = v;
    else return false;
    return true;
  }
};

// Sets a joint's parameter `kind` (Ia, fv_pos, fv_neg, fc_pos, fc_neg, fband) to v; false if
// `kind` is not one.
inline bool set_joint_param(const std::string& kind, double v, double& rotor, ref::RefFriction& f) {
  if (kind == "Ia") rotor = v;
  else if (kind == "fv_pos") f.viscous_pos = v;
  else if (kind == "fv_neg") f.viscous_neg = v;
  else if (kind == "fc_pos") f.coulomb_pos = v;
  else if (kind == "fc_neg") f.coulomb_neg = v;
  else if (kind == "fband") f.band_slope = v;
  else return false;
  return true;
}

}  // namespace gendyn_test
