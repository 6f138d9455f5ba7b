#pragma once
// A gendyn model as a KDL::Chain, for cross-checking the generated kernels against Orocos KDL.
// Header-only. Do not compile KDL glue with -march=native (Debian's liborocos-kdl is built for
// baseline x86-64; mismatched Eigen alignment crashes when KDL frees Eigen members).
//
// Layout: one segment per joint, then one fixed segment for the tool, so segment i's tip frame is
// the model's frame i+1 (i = 0..n-1) and the last tip frame is the tool frame. The frames are
// composed from the DH factors exactly as the model defines them,
//   A_i(q) = before_i * Rz(theta) Tz(d) * after_i
// (standard DH: before = I, after = Tx(a) Rx(alpha); modified: before = Rx(alpha) Tx(a),
// after = I), rather than through KDL::Frame::DH / DH_Craig1989. Each segment gets f_tip = A_i(0)
// and a joint about/along z of `before` (standard DH: RotZ/TransZ; modified DH: RotAxis/TransAxis
// with origin p_before and axis R_before z), so that A_i(q) = [motion by q about that axis] A_i(0).
// Each segment's RigidBodyInertia is (m, COM, inertia about the COM) in its tip frame (= link
// frame), which is KDL's convention. Joint friction is not representable in KDL (KDL::Joint has a
// symmetric `damping` that no dynamics solver uses) and is left out. The reflected rotor inertia
// N^2 J_m goes into KDL::Joint's `inertia` argument when with_rotor_inertia is true; KDL 1.5's
// ChainIdSolver_RNE and ChainDynParam::JntToMass add it to tau and M's diagonal (verified by
// tests/oracles/test_kdl.cpp).

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

#include "gendyn/model/robot_model.hpp"

namespace gendyn_test {

namespace kdl_detail {

inline KDL::Frame rot_x(double a) { return KDL::Frame(KDL::Rotation::RotX(a)); }
inline KDL::Frame rot_z(double a) { return KDL::Frame(KDL::Rotation::RotZ(a)); }
inline KDL::Frame trans(double x, double y, double z) { return KDL::Frame(KDL::Vector(x, y, z)); }

// About the COM, frame-i axes (parallel-axis theorem when the model gives it about the origin).
inline KDL::RotationalInertia inertia_about_com(const gendyn::model::Link& l) {
  const auto& in = l.inertia;
  double xx = in.xx.value, yy = in.yy.value, zz = in.zz.value;
  double xy = in.xy.value, xz = in.xz.value, yz = in.yz.value;
  if (!l.inertia_about_com) {
    // I_com = I_origin - m (|c|^2 E - c c^T)
    const double m = l.mass.value;
    const double cx = l.com[0].value, cy = l.com[1].value, cz = l.com[2].value;
    const double c2 = cx * cx + cy * cy + cz * cz;
    xx -= m * (c2 - cx * cx);
    yy -= m * (c2 - cy * cy);
    zz -= m * (c2 - cz * cz);
    xy -= m * (-cx * cy);
    xz -= m * (-cx * cz);
    yz -= m * (-cy * cz);
  }
  return KDL::RotationalInertia(xx, yy, zz, xy, xz, yz);
}

}  // namespace kdl_detail

inline KDL::Frame kdl_tool_frame(const gendyn::model::RobotModel& m) {
  const auto& t = m.tool;
  // R = Rz(yaw) Ry(pitch) Rx(roll)
  const KDL::Rotation r = KDL::Rotation::RotZ(t.rpy[2].value) * KDL::Rotation::RotY(t.rpy[1].value) *
                          KDL::Rotation::RotX(t.rpy[0].value);
  return KDL::Frame(r, KDL::Vector(t.xyz[0].value, t.xyz[1].value, t.xyz[2].value));
}

inline KDL::Chain kdl_chain(const gendyn::model::RobotModel& m, bool with_rotor_inertia = true) {
  using gendyn::model::Convention;
  using gendyn::model::JointType;
  using namespace kdl_detail;
  KDL::Chain chain;
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    const auto& j = m.joints[i];
    const auto& l = m.links[i];
    const bool prismatic = j.type == JointType::kPrismatic;
    const double a = j.dh.a.value, alpha = j.dh.alpha.value, off = j.dh.offset.value;
    double rotor = 0.0;
    if (with_rotor_inertia && j.motor.present)
      rotor = j.motor.gear_ratio.value * j.motor.gear_ratio.value * j.motor.rotor_inertia.value;

    // A_i at q = 0, the DH offset included.
    const KDL::Frame before = m.convention == Convention::kMdh ? rot_x(alpha) * trans(a, 0, 0)
                                                               : KDL::Frame::Identity();
    const KDL::Frame after = m.convention == Convention::kDh ? trans(a, 0, 0) * rot_x(alpha)
                                                             : KDL::Frame::Identity();
    const KDL::Frame motion0 = prismatic ? rot_z(j.dh.theta.value) * trans(0, 0, off)
                                         : rot_z(off) * trans(0, 0, j.dh.d.value);
    KDL::Frame f_tip = before * motion0 * after;
    // KDL's Segment stores f_tip relative to joint.pose(0), so Segment::pose(q) =
    // joint.pose(q) joint.pose(0)^-1 A_i(0): the joint moves by q about/along its axis, which is
    // z of `before` seen from frame i-1 (through p_before). The offset is already in A_i(0).
    KDL::Joint joint;
    if (j.geometry == gendyn::model::JointGeometry::kOrigin) {
      // URDF form: origin (xyz, then Rz Ry Rx), then motion about/along the axis (in the origin
      // frame); link frame i is the URDF child frame.
      const auto& o = j.origin;
      const KDL::Frame origin(KDL::Rotation::RotZ(o.rpy[2].value) * KDL::Rotation::RotY(o.rpy[1].value) *
                                  KDL::Rotation::RotX(o.rpy[0].value),
                              KDL::Vector(o.xyz[0].value, o.xyz[1].value, o.xyz[2].value));
      KDL::Vector axis(o.axis[0], o.axis[1], o.axis[2]);
      axis.Normalize();
      f_tip = origin * (prismatic ? KDL::Frame(axis * off) : KDL::Frame(KDL::Rotation::Rot(axis, off)));
      joint = KDL::Joint(j.name, origin.p, origin.M * axis, prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis,
                         1.0, 0.0, rotor);
    } else if (m.convention == Convention::kDh)
      joint = KDL::Joint(j.name, prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ, 1.0, 0.0, rotor);
    else
      joint = KDL::Joint(j.name, before.p, before.M.UnitZ(),
                         prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis, 1.0, 0.0, rotor);
    const KDL::Vector com(l.com[0].value, l.com[1].value, l.com[2].value);
    chain.addSegment(KDL::Segment(l.name, joint, f_tip,
                                  KDL::RigidBodyInertia(l.mass.value, com, inertia_about_com(l))));
  }
  chain.addSegment(KDL::Segment(m.name + "_tool", KDL::Joint(KDL::Joint::Fixed), kdl_tool_frame(m)));
  return chain;
}

}  // namespace gendyn_test
