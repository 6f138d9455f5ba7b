// Every shipped model's generated kernels against Orocos KDL 1.5 (ChainIdSolver_RNE,
// ChainDynParam, ChainFkSolverPos_recursive) on the chain built by tests/support/kdl_chain.hpp.
//
// Not expressible in KDL: the CRS-lab joint friction (KDL::Joint's damping is symmetric viscous and
// is not used by these solvers), so friction-free quantities are compared (tau - F, with F the
// kernels' own friction term; see oracle_support.hpp). Tool wrenches and base accelerations are
// not compared here (the existing numeric reference covers them).

#include <catch2/catch.hpp>
#include <vector>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include "gendyn/export/export.hpp"
#include "gendyn/model/load.hpp"
#include "oracles/oracle_support.hpp"
#include "support/kdl_chain.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace oracle = gendyn_test::oracle;
namespace ref = gendyn_test::ref;

KDL::JntArray jnt(const VectorXd& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

Eigen::Matrix4d to_matrix(const KDL::Frame& f) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t(r, c) = f.M(r, c);
    t(r, 3) = f.p(r);
  }
  return t;
}

KDL::Vector gravity_of(const gendyn::model::RobotModel& m) {
  return KDL::Vector(m.gravity[0].value, m.gravity[1].value, m.gravity[2].value);
}

// tau from KDL's RNE, no external wrenches.
VectorXd kdl_rne(const KDL::Chain& chain, const KDL::Vector& g, const VectorXd& q,
                 const VectorXd& qd, const VectorXd& qdd) {
  KDL::ChainIdSolver_RNE rne(chain, g);
  KDL::Wrenches f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray tau(chain.getNrOfJoints());
  REQUIRE(rne.CartToJnt(jnt(q), jnt(qd), jnt(qdd), f_ext, tau) >= 0);
  return tau.data;
}

}  // namespace

TEST_CASE("KDL chain: the rotor inertia given as KDL::Joint inertia is honoured", "[oracle][kdl]") {
  // KDL 1.5 adds Joint::getInertia() * qdd_j to tau (ChainIdSolver_RNE) and to H(j, j)
  // (ChainDynParam::JntToMass). Checked here on every model with a motor, so the main comparison
  // can rely on it rather than adding N^2 J_m by hand.
  int checked = 0;
  for (const auto& kt : gendyn_test::all_models()) {
    const auto model = gendyn::model::load_model(kt.yaml_path);
    VectorXd rotor = VectorXd::Zero(model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      const auto& mo = model.joints[static_cast<std::size_t>(i)].motor;
      if (mo.present) rotor(i) = mo.gear_ratio.value * mo.gear_ratio.value * mo.rotor_inertia.value;
    }
    if (rotor.isZero()) continue;
    {
      INFO("model " << kt.name);
      const KDL::Chain with = gendyn_test::kdl_chain(model, true);
      const KDL::Chain without = gendyn_test::kdl_chain(model, false);
      const ref::RefArm arm(model);
      ref::StateSampler sampler(arm, oracle::kSeed);
      const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
      const KDL::Vector g = gravity_of(model);
      const VectorXd dtau = kdl_rne(with, g, q, qd, qdd) - kdl_rne(without, g, q, qd, qdd);
      CHECK(oracle::rel_error(dtau, rotor.cwiseProduct(qdd)) < 1e-12);
      KDL::ChainDynParam dw(with, g), dwo(without, g);
      KDL::JntSpaceInertiaMatrix hw(with.getNrOfJoints()), hwo(without.getNrOfJoints());
      REQUIRE(dw.JntToMass(jnt(q), hw) >= 0);
      REQUIRE(dwo.JntToMass(jnt(q), hwo) >= 0);
      const MatrixXd dh = hw.data - hwo.data;
      CHECK(oracle::rel_error(dh, MatrixXd(rotor.asDiagonal())) < 1e-12);
      ++checked;
    }
  }
  CHECK(checked > 0);  // one_link_motor and puma3_simplified have motors
}

TEST_CASE("generated kernels agree with KDL", "[oracle][kdl]") {
  const auto& models = gendyn_test::all_models();
  REQUIRE_FALSE(models.empty());
  for (const auto& kt : models) {
    DYNAMIC_SECTION("model " << kt.name) {
      const auto model = gendyn::model::load_model(kt.yaml_path);
      const int n = model.dof();
      REQUIRE(kt.dof == n);
      const KDL::Chain chain = gendyn_test::kdl_chain(model);
      REQUIRE(static_cast<int>(chain.getNrOfJoints()) == n);
      REQUIRE(static_cast<int>(chain.getNrOfSegments()) == n + 1);

      const KDL::Vector g = gravity_of(model);
      KDL::ChainIdSolver_RNE rne(chain, g);
      KDL::ChainDynParam dyn(chain, g);
      KDL::ChainFkSolverPos_recursive fk(chain);
      KDL::Wrenches f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero());
      KDL::JntArray tau(chain.getNrOfJoints()), grav(chain.getNrOfJoints()),
          cor(chain.getNrOfJoints());
      KDL::JntSpaceInertiaMatrix h(chain.getNrOfJoints());

      const ref::RefArm arm(model);
      ref::StateSampler sampler(arm, oracle::kSeed);
      oracle::ErrorLog log("KDL " + kt.name);
      for (int s = 0; s < oracle::kStates; ++s) {
        const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
        const oracle::KernelState k = oracle::kernel_state(kt, q, qd, qdd);
        const KDL::JntArray jq = jnt(q), jqd = jnt(qd), jqdd = jnt(qdd);

        REQUIRE(rne.CartToJnt(jq, jqd, jqdd, f_ext, tau) >= 0);
        log.add("tau", oracle::rel_error(k.tau_rigid, tau.data));
        REQUIRE(dyn.JntToMass(jq, h) >= 0);
        log.add("M", oracle::rel_error(k.m, h.data));
        REQUIRE(dyn.JntToGravity(jq, grav) >= 0);
        log.add("G", oracle::rel_error(k.g, grav.data));
        REQUIRE(dyn.JntToCoriolis(jq, jqd, cor) >= 0);
        log.add("V", oracle::rel_error(k.v, cor.data));
        double fk_err = 0.0;
        for (int i = 0; i <= n; ++i) {  // segment i+1's tip: frame i+1, then the tool
          KDL::Frame f;
          REQUIRE(fk.JntToCart(jq, f, i + 1) >= 0);
          fk_err = std::max(fk_err, oracle::rel_error(k.frames[static_cast<std::size_t>(i)],
                                                      to_matrix(f)));
        }
        log.add("T", fk_err);
      }
      log.print();
      for (const auto& quantity : log.quantities()) {
        INFO("model " << kt.name << " quantity " << quantity);
        CHECK(log.max(quantity) <= oracle::kTol);
      }
    }
  }
}

TEST_CASE("KDL agrees with the numeric reference on models read from URDF", "[oracle][kdl][urdf]") {
  // models/ur3.urdf and every shipped model's URDF export: explicit joint origins and axes.
  std::vector<gendyn::model::RobotModel> models{gendyn::model::load_model(std::string(GENDYN_MODELS_DIR) + "/ur3.urdf")};
  for (const auto& kt : gendyn_test::all_models()) {
    const auto yaml = gendyn::model::load_model(kt.yaml_path);
    models.push_back(gendyn::model::load_urdf_from_string(gendyn::exporter::to_urdf(yaml), yaml.name + ".urdf"));
  }
  for (const auto& model : models) {
    INFO(model.name);
    const KDL::Chain chain = gendyn_test::kdl_chain(model);
    const KDL::Vector g = gravity_of(model);
    KDL::ChainDynParam dyn(chain, g);
    const ref::RefArm arm(model);
    ref::StateSampler sampler(arm, oracle::kSeed);
    oracle::ErrorLog log("KDL vs reference, " + model.name + " from URDF");
    const unsigned n = chain.getNrOfJoints();
    for (int s = 0; s < oracle::kStates; ++s) {
      const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
      log.add("tau", oracle::rel_error(kdl_rne(chain, g, q, qd, qdd), ref::inverse_dynamics(arm, q, qd, qdd) - ref::friction(arm, qd)));
      KDL::JntSpaceInertiaMatrix h(n);
      REQUIRE(dyn.JntToMass(jnt(q), h) >= 0);
      log.add("M", oracle::rel_error(MatrixXd(h.data), ref::mass_matrix(arm, q)));
    }
    log.print();
    for (const auto& quantity : log.quantities()) {
      INFO("quantity " << quantity);
      CHECK(log.max(quantity) <= oracle::kTol);
    }
  }
}
