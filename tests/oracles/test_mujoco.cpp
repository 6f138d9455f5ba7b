// Every shipped model's generated kernels against MuJoCo 2.2.2, on the MJCF that
// gendyn::exporter::to_mjcf writes: mj_inverse (qfrc_inverse) vs tau, mj_fullM vs M, qfrc_bias
// vs G (qvel = 0) and V + G, body xpos/xmat and the tool site vs transforms.
//
// Not expressible in MuJoCo: the CRS-lab joint friction (MuJoCo's damping is symmetric viscous
// and frictionloss a symmetric dry-friction constraint), so friction-free quantities are compared
// (tau - F, F the kernels' own friction term; see oracle_support.hpp). Joint limits are exported
// as ranges, but constraints are disabled here so that limit forces never enter qfrc_inverse.

#include <mujoco/mujoco.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <unistd.h>

#include "gendyn/export/export.hpp"
#include "gendyn/model/load.hpp"
#include "oracles/oracle_support.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace fs = std::filesystem;
namespace oracle = gendyn_test::oracle;
namespace ref = gendyn_test::ref;

// A file in the temp directory, removed when this goes out of scope.
class TempFile {
 public:
  TempFile(const std::string& stem, const std::string& ext, const std::string& contents) {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            (stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ext);
    std::ofstream(path_) << contents;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

ModelPtr load_mjcf(const std::string& xml, const std::string& name) {
  const TempFile file("gendyn_oracle_" + name, ".xml", xml);
  char error[1000] = "";
  ModelPtr m(mj_loadXML(file.str().c_str(), nullptr, error, sizeof error));
  INFO("mj_loadXML: " << error << "\n" << xml);
  REQUIRE(m != nullptr);
  return m;
}

Eigen::Matrix4d pose(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t(r, c) = mat[3 * r + c];
    t(r, 3) = pos[r];
  }
  return t;
}

// Runs mj_inverse at (q, qd, qdd).
void inverse(const mjModel* m, mjData* d, const VectorXd& q, const VectorXd& qd,
             const VectorXd& qdd) {
  for (int i = 0; i < m->nq; ++i) {
    d->qpos[i] = q(i);
    d->qvel[i] = qd(i);
    d->qacc[i] = qdd(i);
  }
  mj_inverse(m, d);
}

oracle::ErrorLog compare(const gendyn_test::KernelTable& kt, const gendyn::model::RobotModel& model,
                         const std::string& title) {
  const int n = model.dof();
  ModelPtr m = load_mjcf(gendyn::exporter::to_mjcf(model), kt.name);
  REQUIRE(m->nq == n);
  REQUIRE(m->nv == n);
  // One body per link, but a planar base's massless carriages share the root link's body.
  const int carriages = gendyn::exporter::detail::planar_base(model) ? 2 : 0;
  REQUIRE(m->nbody == n + 1 - carriages);
  REQUIRE(m->nsite == 1);
  m->opt.disableflags |= mjDSBL_CONSTRAINT;  // no limit forces in qfrc_inverse
  DataPtr d(mj_makeData(m.get()));

  const ref::RefArm arm(model);
  ref::StateSampler sampler(arm, oracle::kSeed);
  oracle::ErrorLog log(title);
  MatrixXd full(n, n);
  const VectorXd zero = VectorXd::Zero(n);
  for (int s = 0; s < oracle::kStates; ++s) {
    const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
    const oracle::KernelState k = oracle::kernel_state(kt, q, qd, qdd);

    inverse(m.get(), d.get(), q, qd, qdd);
    log.add("tau", oracle::rel_error(Eigen::Map<VectorXd>(d->qfrc_inverse, n), k.tau_rigid));
    log.add("V+G", oracle::rel_error(Eigen::Map<VectorXd>(d->qfrc_bias, n), k.v + k.g));
    {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dense(n, n);
      mj_fullM(m.get(), dense.data(), d->qM);
      log.add("M", oracle::rel_error(dense, k.m));
    }
    double t_err = 0.0;
    for (int i = carriages; i < n; ++i)
      t_err = std::max(t_err, oracle::rel_error(pose(d->xpos + 3 * (i + 1 - carriages), d->xmat + 9 * (i + 1 - carriages)),
                                                k.frames[static_cast<std::size_t>(i)]));
    t_err = std::max(t_err, oracle::rel_error(pose(d->site_xpos, d->site_xmat),
                                              k.frames[static_cast<std::size_t>(n)]));
    log.add("T", t_err);

    inverse(m.get(), d.get(), q, zero, zero);
    log.add("G", oracle::rel_error(Eigen::Map<VectorXd>(d->qfrc_bias, n), k.g));
  }
  return log;
}

bool has_products_of_inertia(const gendyn::model::RobotModel& model) {
  for (const auto& l : model.links)
    if (l.inertia.xy.value != 0.0 || l.inertia.xz.value != 0.0 || l.inertia.yz.value != 0.0)
      return true;
  return false;
}

}  // namespace

TEST_CASE("generated kernels agree with MuJoCo on the exported MJCF", "[oracle][mujoco]") {
  const auto& models = gendyn_test::all_models();
  REQUIRE_FALSE(models.empty());
  for (const auto& kt : models) {
    DYNAMIC_SECTION("model " << kt.name) {
      const auto model = gendyn::model::load_model(kt.yaml_path);
      REQUIRE(kt.dof == model.dof());
      const oracle::ErrorLog log = compare(kt, model, "MuJoCo " + kt.name);
      log.print();
      for (const auto& quantity : log.quantities()) {
        INFO("model " << kt.name << " quantity " << quantity);
        CHECK(log.max(quantity) <= oracle::kTol);
      }
    }
  }
}

TEST_CASE("MJCF export of full inertia tensors (products of inertia) agrees with the kernels",
          "[oracle][mujoco]") {
  // Shipped models with nonzero products of inertia: the exporter writes the principal axes as
  // the inertial quat (exact symmetric eigen-decomposition) rather than MuJoCo's fullinertia,
  // which MuJoCo 2.2.2 diagonalises only to ~3e-8. Check that MuJoCo's body_inertia/body_iquat
  // rebuild each tensor, and the dynamics agree (also covered by the all-models test above).
  int with_products = 0;
  for (const auto& kt : gendyn_test::all_models()) {
    const auto model = gendyn::model::load_model(kt.yaml_path);
    if (!has_products_of_inertia(model)) continue;
    ++with_products;
    INFO("model " << kt.name);
    ModelPtr m = load_mjcf(gendyn::exporter::to_mjcf(model), kt.name);
    for (int i = 0; i < model.dof(); ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const auto in = gendyn::exporter::detail::inertia_about_com(model, i);
      const Eigen::Matrix3d want = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(in.data());
      const mjtNum* iq = m->body_iquat + 4 * (i + 1);
      const Eigen::Matrix3d r = Eigen::Quaterniond(iq[0], iq[1], iq[2], iq[3]).toRotationMatrix();
      const Eigen::Vector3d diag(m->body_inertia[3 * (i + 1)], m->body_inertia[3 * (i + 1) + 1],
                                 m->body_inertia[3 * (i + 1) + 2]);
      const Eigen::Matrix3d got = r * diag.asDiagonal() * r.transpose();
      INFO("link " << model.links[ui].name);
      CHECK(oracle::rel_error(got, want) <= 1e-12);
      const Eigen::Vector3d ipos(m->body_ipos[3 * (i + 1)], m->body_ipos[3 * (i + 1) + 1],
                                 m->body_ipos[3 * (i + 1) + 2]);
      CHECK((ipos - Eigen::Vector3d(model.links[ui].com[0].value, model.links[ui].com[1].value,
                                    model.links[ui].com[2].value))
                .cwiseAbs()
                .maxCoeff() <= 1e-15);
    }
    const oracle::ErrorLog log = compare(kt, model, "MuJoCo (products of inertia) " + kt.name);
    for (const auto& quantity : log.quantities()) {
      INFO("quantity " << quantity);
      CHECK(log.max(quantity) <= oracle::kTol);
    }
  }
  REQUIRE(with_products > 0);
}

namespace {

// MuJoCo on `model`'s MJCF export against the project's numeric Newton-Euler reference (for
// models that have no generated kernels in the test tables): tau, V+G and M at kStates states.
void check_mjcf_against_reference(const gendyn::model::RobotModel& model, const std::string& what) {
  const int n = model.dof();
  ModelPtr m = load_mjcf(gendyn::exporter::to_mjcf(model), model.name);
  REQUIRE(m->nv == n);
  m->opt.disableflags |= mjDSBL_CONSTRAINT;
  DataPtr d(mj_makeData(m.get()));
  const ref::RefArm arm(model);
  ref::StateSampler sampler(arm, oracle::kSeed);
  oracle::ErrorLog log("MuJoCo " + what + " vs reference");
  for (int s = 0; s < oracle::kStates; ++s) {
    const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
    inverse(m.get(), d.get(), q, qd, qdd);
    log.add("tau", oracle::rel_error(Eigen::Map<VectorXd>(d->qfrc_inverse, n),
                                     ref::inverse_dynamics(arm, q, qd, qdd)));
    log.add("V+G", oracle::rel_error(Eigen::Map<VectorXd>(d->qfrc_bias, n),
                                     ref::coriolis(arm, q, qd) + ref::gravity(arm, q)));
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dense(n, n);
    mj_fullM(m.get(), dense.data(), d->qM);
    log.add("M", oracle::rel_error(dense, ref::mass_matrix(arm, q)));
  }
  log.print();
  for (const auto& quantity : log.quantities()) {
    INFO("quantity " << quantity);
    CHECK(log.max(quantity) <= oracle::kTol);
  }
}

}  // namespace

TEST_CASE("MJCF export of a model with large products of inertia agrees with the numeric reference",
          "[oracle][mujoco]") {
  // ur3.yaml has diagonal tensors with repeated moments; adding products of inertia makes the
  // principal axes non-trivial (and the eigenvectors of nearly repeated moments ill-conditioned).
  // No generated kernels exist for this variant, so MuJoCo is compared with the project's numeric
  // Newton-Euler reference (tests/reference), which agrees with the kernels to rounding.
  std::ifstream in(std::string(GENDYN_MODELS_DIR) + "/ur3.yaml");
  REQUIRE(in.good());
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string plain = "xy: 0, xz: 0, yz: 0";
  const std::string with = "xy: 0.001, xz: -0.0015, yz: 0.0012";
  int replaced = 0;
  for (std::size_t at = yaml.find(plain); at != std::string::npos; at = yaml.find(plain, at)) {
    yaml.replace(at, plain.size(), with);
    ++replaced;
  }
  REQUIRE(replaced == 6);
  const TempFile file("gendyn_oracle_ur3_products", ".yaml", yaml);
  const auto model = gendyn::model::load_model(file.str());
  REQUIRE(has_products_of_inertia(model));
  check_mjcf_against_reference(model, "ur3 + products of inertia");
}

TEST_CASE("a model read from URDF exports to MJCF that agrees with the numeric reference", "[oracle][mujoco][urdf]") {
  // Explicit-origin joints (URDF) export through the same poses as DH ones; models/ur3.urdf has
  // axes along z only, so a hand-made chain with tilted and negative axes is checked too.
  const std::string tilted = R"(<robot name="tilted">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0 0.2" rpy="0.3 0 0.2"/><axis xyz="0 0.6 0.8"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <link name="l1"><inertial><origin xyz="0.05 0.01 0" rpy="0 0 0"/><mass value="1.2"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.025"/></inertial></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0" rpy="0 0.4 0"/><axis xyz="-1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <link name="l2"><inertial><origin xyz="0.1 0 0.02" rpy="0 0 0"/><mass value="0.8"/>
    <inertia ixx="0.01" ixy="0" ixz="0.001" iyy="0.012" iyz="0" izz="0.009"/></inertial></link>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0.05 0" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.2" effort="50" velocity="1"/></joint>
  <link name="l3"><inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="0.5"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial></link>
</robot>
)";
  const TempFile file("gendyn_oracle_tilted", ".urdf", tilted);
  for (const std::string& path : {std::string(GENDYN_MODELS_DIR) + "/ur3.urdf", file.str()}) {
    INFO(path);
    check_mjcf_against_reference(gendyn::model::load_model(path), "(MJCF of a URDF model)");
  }
}

TEST_CASE("MJCF export is deterministic and names its source", "[oracle][mujoco][export]") {
  for (const auto& kt : gendyn_test::all_models()) {
    const auto model = gendyn::model::load_model(kt.yaml_path);
    const std::string a = gendyn::exporter::to_mjcf(model), b = gendyn::exporter::to_mjcf(model);
    CHECK(a == b);
    CHECK(a.find("model: " + model.name) != std::string::npos);
    CHECK(a.find(model.hash) != std::string::npos);
    bool friction = false;
    for (const auto& j : model.joints) friction = friction || j.friction.present;
    // Friction is never exported, but said so.
    CHECK((a.find("friction is NOT exported") != std::string::npos) == friction);
    CHECK(a.find("damping=") == std::string::npos);
  }
}
