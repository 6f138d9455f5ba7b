// Round trip of every shipped model through gendyn::exporter::to_urdf and urdfdom's parser:
// structure (links, joints, types, axes, limits), masses and inertias, and the kinematics of the
// parsed joint origins against the generated transforms. Reading full URDF back into gendyn is
// out of scope.
//
// Not expressible in URDF (and so not exported): gravity, the CRS-lab friction, rotor inertia
// (armature). URDF link frames are the joint frames: frame i * after_i^-1, axis z, for DH joints;
// a joint with an explicit origin (read from URDF) keeps its link frame and axis (see export.hpp).

#include <catch2/catch.hpp>
#include <urdf_parser/urdf_parser.h>

#include "gendyn/export/export.hpp"
#include "gendyn/model/load.hpp"
#include "oracles/oracle_support.hpp"

namespace {

using Eigen::Matrix4d;
using Eigen::VectorXd;
namespace oracle = gendyn_test::oracle;
namespace ref = gendyn_test::ref;

Matrix4d to_matrix(const urdf::Pose& p) {
  Matrix4d t = Matrix4d::Identity();
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  t.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
  t.topRightCorner<3, 1>() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

}  // namespace

TEST_CASE("URDF export round-trips through urdfdom", "[oracle][urdf]") {
  for (const auto& kt : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << kt.name) {
      const auto model = gendyn::model::load_model(kt.yaml_path);
      const int n = model.dof();
      const std::string xml = gendyn::exporter::to_urdf(model);
      CHECK(xml == gendyn::exporter::to_urdf(model));  // deterministic
      CHECK(xml.find(model.hash) != std::string::npos);
      const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(xml);
      INFO(xml);
      REQUIRE(u != nullptr);
      CHECK(u->getName() == model.name);
      CHECK(static_cast<int>(u->links_.size()) == n + 2);   // base, n links, tool
      CHECK(static_cast<int>(u->joints_.size()) == n + 1);  // n joints, fixed tool joint
      REQUIRE(u->getRoot() != nullptr);
      CHECK(u->getRoot()->name == model.name + "_base");

      const ref::RefArm arm(model);
      std::vector<Matrix4d> origins;  // parsed joint origins, base to tool
      // Link i's URDF frame to its model frame, and its axis there (see export.hpp).
      std::vector<Matrix4d> offsets;
      std::vector<Eigen::Vector3d> axes;
      for (int i = 0; i < n; ++i) {
        const auto& mj = model.joints[static_cast<std::size_t>(i)];
        const bool explicit_origin = mj.geometry == gendyn::model::JointGeometry::kOrigin;
        offsets.push_back(explicit_origin ? Matrix4d::Identity() : Matrix4d(arm.joints[static_cast<std::size_t>(i)].after));
        axes.push_back(explicit_origin ? Eigen::Vector3d(mj.origin.axis[0], mj.origin.axis[1], mj.origin.axis[2]) : Eigen::Vector3d::UnitZ());
      }
      for (int i = 0; i < n; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const auto& mj = model.joints[ui];
        const auto& ml = model.links[ui];
        INFO("joint " << mj.name << ", link " << ml.name);
        const urdf::LinkConstSharedPtr link = u->getLink(ml.name);
        REQUIRE(link != nullptr);
        REQUIRE(link->inertial != nullptr);
        CHECK(link->inertial->mass == ml.mass.value);
        // Inertia about the COM, rotated into the link (= joint) frame by the inertial origin.
        const Matrix4d io = to_matrix(link->inertial->origin);
        Eigen::Matrix3d written;
        const auto& in = *link->inertial;
        written << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        const Eigen::Matrix3d r_after = offsets[ui].topLeftCorner<3, 3>();
        const Eigen::Matrix3d want = r_after * arm.links[ui].inertia_com * r_after.transpose();
        const Eigen::Matrix3d got = io.topLeftCorner<3, 3>() * written *
                                    io.topLeftCorner<3, 3>().transpose();
        CHECK(oracle::rel_error(got, want) <= 1e-12);
        const Eigen::Vector4d com_h(arm.links[ui].com.x(), arm.links[ui].com.y(),
                                    arm.links[ui].com.z(), 1.0);
        CHECK(oracle::rel_error(io.col(3), offsets[ui] * com_h) <= 1e-12);

        const urdf::JointConstSharedPtr joint = u->getJoint(mj.name);
        REQUIRE(joint != nullptr);
        CHECK(link->parent_joint == joint);
        const bool prismatic = mj.type == gendyn::model::JointType::kPrismatic;
        if (prismatic)
          CHECK(joint->type == urdf::Joint::PRISMATIC);
        else
          CHECK(joint->type ==
                (mj.limits.has_position ? urdf::Joint::REVOLUTE : urdf::Joint::CONTINUOUS));
        CHECK(joint->axis.x == axes[ui].x());
        CHECK(joint->axis.y == axes[ui].y());
        CHECK(joint->axis.z == axes[ui].z());
        CHECK(joint->child_link_name == ml.name);
        CHECK(joint->parent_link_name ==
              (i == 0 ? model.name + "_base" : model.links[ui - 1].name));
        if (mj.limits.has_position) {
          REQUIRE(joint->limits != nullptr);
          CHECK(joint->limits->lower == mj.limits.lower.value);
          CHECK(joint->limits->upper == mj.limits.upper.value);
        }
        if (mj.limits.has_effort) {
          REQUIRE(joint->limits != nullptr);
          CHECK(joint->limits->effort == mj.limits.effort.value);
        }
        if (mj.limits.has_velocity) {
          REQUIRE(joint->limits != nullptr);
          CHECK(joint->limits->velocity == mj.limits.velocity.value);
        }
        origins.push_back(to_matrix(joint->parent_to_joint_origin_transform));
      }
      // Named like the tool frame, "<model>_tool" for the default name (see export.hpp).
      const urdf::LinkConstSharedPtr tool = u->getLink(model.tool.name == "tool" ? model.name + "_tool" : model.tool.name);
      REQUIRE(tool != nullptr);
      REQUIRE(tool->parent_joint != nullptr);
      CHECK(tool->parent_joint->type == urdf::Joint::FIXED);
      origins.push_back(to_matrix(tool->parent_joint->parent_to_joint_origin_transform));

      // Kinematics of the parsed URDF: link frame i = prod(origin_k * motion_k(q_k)); model frame
      // i = link frame i * X_i (offsets); the tool link frame is the tool frame.
      ref::StateSampler sampler(arm, oracle::kSeed);
      double err = 0.0;
      for (int s = 0; s < oracle::kStates; ++s) {
        const VectorXd q = sampler.q();
        const oracle::KernelState k = oracle::kernel_state(kt, q, VectorXd::Zero(n), VectorXd::Zero(n));
        Matrix4d t = Matrix4d::Identity();
        for (int i = 0; i < n; ++i) {
          const auto ui = static_cast<std::size_t>(i);
          Matrix4d motion = Matrix4d::Identity();
          if (arm.joints[ui].prismatic)
            motion.topRightCorner<3, 1>() = q(i) * axes[ui];
          else
            motion.topLeftCorner<3, 3>() = Eigen::AngleAxisd(q(i), axes[ui]).toRotationMatrix();
          t = t * origins[ui] * motion;
          err = std::max(err, oracle::rel_error(t * offsets[ui], k.frames[ui]));
        }
        t = t * origins[static_cast<std::size_t>(n)];
        err = std::max(err, oracle::rel_error(t, k.frames[static_cast<std::size_t>(n)]));
      }
      std::cout << "URDF " << kt.name << ":  T " << err << "\n";
      CHECK(err <= oracle::kTol);
    }
  }
}
