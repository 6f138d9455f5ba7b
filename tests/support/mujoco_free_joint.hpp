#pragma once
// MuJoCo's free joint and gendyn's floating base, side by side: the URDF that MuJoCo loads as the
// floating robot, and the map between the two sets of coordinates. Shared by the floating-base
// oracle (tests/oracles/test_floating_base.cpp) and bench/bench_floating.cpp, so that both convert
// the same way.
//
// MuJoCo's free joint has qpos (p, w, x, y, z) and qvel (ṗ in world axes, ω in body axes);
// gendyn's q is (p, x, y, z, w) and qd (v, ω) with v = Rᵀṗ, both in base axes. So the base's
// qvel = diag(R, I) qd and qacc = diag(R, I) qdd + (R (ω × v), 0); generalised forces map by
// virtual work (τ = Tᵀ qfrc, M = Tᵀ M_mj T for the whole T).

#include <Eigen/Dense>

#include <string>

namespace gendyn_test::mujoco_free {

// The URDF text `xml` with a floating joint from MuJoCo's world (a link named `world`) to `root`
// and every link kept as a body: the file's own world joint made floating, or a world link added.
// Empty if the file's joint from `world` is not a fixed one.
inline std::string with_free_joint(std::string xml, const std::string& root) {
  const auto robot = xml.find("<robot");
  if (robot == std::string::npos) return {};
  const auto end = xml.find('>', robot);
  std::string head = "<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco>";
  if (const auto parent = xml.find("<parent link=\"world\"/>"); parent != std::string::npos) {
    const auto joint = xml.rfind("<joint", parent);
    const auto type = xml.find("type=\"fixed\"", joint);
    if (joint == std::string::npos || type > parent) return {};
    xml.replace(type, 12, "type=\"floating\"");
  } else {
    head += "<link name=\"world\"/><joint name=\"gendyn_free\" type=\"floating\"><parent link=\"world\"/><child link=\"" + root +
            "\"/></joint>";
  }
  xml.insert(end + 1, head);
  return xml;
}

// MuJoCo's qpos of the base from gendyn's q (its first seven entries).
inline void base_qpos(const double* q, double* qpos) {
  for (int i = 0; i < 3; ++i) qpos[i] = q[i];
  qpos[3] = q[6];
  for (int i = 0; i < 3; ++i) qpos[4 + i] = q[3 + i];
}

// The base block of T (qvel = T qd): diag(R, I), R the base's rotation.
inline Eigen::Matrix<double, 6, 6> base_velocity_map(const Eigen::Matrix3d& R) {
  Eigen::Matrix<double, 6, 6> T = Eigen::Matrix<double, 6, 6>::Identity();
  T.topLeftCorner<3, 3>() = R;
  return T;
}

// The base part of Ṫ qd (the rest is zero): R (ω × v), for gendyn's qd = (v, ω, ...).
inline Eigen::Vector3d base_velocity_map_rate(const Eigen::Matrix3d& R, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  return R * qd.segment<3>(3).cross(qd.head<3>());
}

}  // namespace gendyn_test::mujoco_free
