// Passes: IR in -> IR out on small graphs, idempotence, semantic equivalence at random points on
// every shipped model's kernels, and never more operations than before.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <map>
#include <random>

#include "gendyn/model/load.hpp"
#include "gendyn/passes/count_ops.hpp"
#include "gendyn/passes/fold_constants.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/passes/cse_pairs.hpp"
#include "gendyn/passes/pair_lanes.hpp"
#include "gendyn/ir/lanes.hpp"
#include "gendyn/passes/factor_sums.hpp"
#include "gendyn/passes/pythagorean.hpp"
#include "gendyn/passes/rewrite_trig.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/ik.hpp"
#include "gendyn/sym/lower.hpp"
#include "support/kernel_table.hpp"

using namespace gendyn;
using ir::Graph;
using ir::Kernel;
using ir::NodeId;
using ir::Op;

namespace {

ir::Input q_input(int i) { return {ir::InputKind::kQ, i, "q" + std::to_string(i + 1), "q[" + std::to_string(i) + "]"}; }

Kernel one_output(Graph g, NodeId out) {
  Kernel k;
  k.name = "test";
  k.graph = std::move(g);
  k.outputs.push_back({"y", 0, out});
  return k;
}

const ir::Node& root(const Kernel& k) { return k.graph.node(k.outputs[0].node); }

// Structural fingerprint: ops, operands and constants in topological order, with nodes named by
// their position in that order (ids depend on how many dead nodes a pass happened to build).
std::string shape(const Kernel& k) {
  std::string s;
  std::map<NodeId, std::size_t> pos;
  for (NodeId id : ir::topo_order(k)) {
    const auto& n = k.graph.node(id);
    s += std::string(ir::op_name(n.op)) + (n.op == Op::kConst ? std::to_string(n.value) : "") + "(";
    for (NodeId a : n.args) s += std::to_string(pos.at(a)) + ",";
    s += ");\n";
    pos.emplace(id, pos.size());
  }
  for (const auto& o : k.outputs) s += std::to_string(pos.at(o.node)) + ",";
  return s;
}

std::vector<double> eval_at(const Kernel& k, std::mt19937_64& rng, std::vector<double>& point) {
  std::uniform_real_distribution<double> u(-3, 3);
  if (point.empty())
    for (int i = 0; i < 64; ++i) point.push_back(u(rng));
  return ir::evaluate(k, [&](const ir::Input& in) {
    std::size_t slot = static_cast<std::size_t>(in.kind) * 8 + static_cast<std::size_t>(in.index) + (in.kind == ir::InputKind::kParam ? in.name.size() : 0);
    // Parameters positive (masses, lengths), so that kernels that factor M see a definite one.
    double v = point[slot % point.size()];
    return in.kind == ir::InputKind::kParam ? std::abs(v) + 0.1 : v;
  });
}

// The inverse kinematics kernel at the tool pose that the transforms kernel gives for the
// point's joint values (garbage targets make its pivots arbitrary, and atan2 of a pivot's sign
// noise is not a semantic difference).
std::vector<double> eval_ik_at(const Kernel& ik, const Kernel& transforms, std::mt19937_64& rng, std::vector<double>& point) {
  const std::vector<double> T = eval_at(transforms, rng, point);
  const std::size_t tool = T.size() - 16;
  return ir::evaluate(ik, [&](const ir::Input& in) {
    if (in.kind == ir::InputKind::kTarget) return T[tool + static_cast<std::size_t>(in.index)];
    std::size_t slot = static_cast<std::size_t>(in.kind) * 8 + static_cast<std::size_t>(in.index) + in.name.size();
    return std::abs(point[slot % point.size()]) + 0.1;  // parameters
  });
}

}  // namespace

TEST_CASE("fold: constants, identities and like terms", "[passes][fold]") {
  Graph g;
  NodeId x = g.input(q_input(0)), y = g.input(q_input(1));
  NodeId two = g.constant(2), zero = g.constant(0), one = g.constant(1);
  // 2*3 + 0*x + 1*y - (-(y)) + x*x^-1... -> 6 + 2y
  NodeId e = g.add({g.mul({two, g.constant(3)}), g.mul({zero, x}), g.mul({one, y}), g.neg(g.neg(y))});
  Kernel k = passes::fold_constants(one_output(g, e));
  const auto& r = root(k);
  REQUIRE(r.op == Op::kAdd);
  REQUIRE(r.args.size() == 2);
  CHECK(passes::count_ops(k) == passes::OpCount{1, 1, 0, 0, 0, 0, 0});

  Graph g2;
  NodeId a = g2.input(q_input(0));
  Kernel k2 = passes::fold_constants(one_output(g2, g2.div(a, g2.constant(4))));
  CHECK(root(k2).op == Op::kMul);  // x/4 -> 0.25*x
  CHECK(passes::count_ops(k2).div == 0);

  Graph g3;
  NodeId b = g3.input(q_input(0));
  Kernel k3 = passes::fold_constants(one_output(g3, g3.add({b, g3.neg(b)})));
  CHECK(root(k3).op == Op::kConst);
  CHECK(root(k3).value == 0.0);

  Graph g4;  // labelled constants fold and keep their origin
  NodeId m2 = g4.constant(0.5, "m2"), l2 = g4.constant(0.3, "L2");
  Kernel k4 = passes::fold_constants(one_output(g4, g4.mul({m2, l2, g4.input(q_input(0))})));
  bool found = false;
  for (NodeId id : ir::topo_order(k4))
    if (k4.graph.node(id).op == Op::kConst) found = found || k4.graph.label(id) == "L2*m2";  // factors in a canonical order
  CHECK(found);
}

TEST_CASE("fold: like terms that cancel to rounding noise are zero, a small true difference is kept", "[passes][fold]") {
  // (0.1 + 0.2)·x − 0.3·x: the coefficients' sum is 5.6e-17, their own rounding error; the
  // residue would cost a product and an addition and break a left/right limb's symmetry.
  Graph g;
  NodeId x = g.input(q_input(0)), y = g.input(q_input(1));
  NodeId e = g.add({g.mul({g.constant(0.1 + 0.2), x}), g.mul({g.constant(-0.3), x}), y, g.constant(0.1 + 0.2), g.constant(-0.3)});
  Kernel k = passes::fold_constants(one_output(g, e));
  CHECK(k.outputs[0].node == k.graph.input(q_input(1)));
  // 1e-3·x − (1e-3 − 1e-12)·x: 1e-12 is nine orders above the coefficients' rounding, so it stays.
  Graph g2;
  NodeId x2 = g2.input(q_input(0));
  Kernel k2 = passes::fold_constants(one_output(g2, g2.add({g2.mul({g2.constant(1e-3), x2}), g2.mul({g2.constant(-(1e-3 - 1e-12)), x2})})));
  REQUIRE(root(k2).op == Op::kMul);
  std::vector<double> point;
  std::mt19937_64 rng(3);
  const double at = eval_at(k2, rng, point)[0];
  CHECK(std::abs(at - 1e-12 * point[0]) <= 1e-6 * 1e-12 * std::abs(point[0]));
}

TEST_CASE("fold: a shared product stays whole inside a constant multiple", "[passes][fold]") {
  // y0 = a*b, y1 = 3*(a*b): flattening y1 into 3*a*b would compute a*b twice (3 products, not 2).
  Graph g;
  NodeId a = g.input(q_input(0)), b = g.input(q_input(1));
  NodeId ab = g.mul({a, b});
  Kernel k = one_output(g, ab);
  k.outputs.push_back({"y", 1, k.graph.mul({k.graph.constant(3), ab})});
  const Kernel f = passes::fold_constants(k);
  CHECK(passes::count_ops(f).mul == 2);
  CHECK(f.graph.node(f.outputs[1].node).args.size() == 2);  // 3 * (a*b), the shared node
  CHECK(shape(passes::fold_constants(f)) == shape(f));
  // Unshared, the product is flattened as before: 3*(a*b) -> 3*a*b, one n-ary product.
  Graph g2;
  NodeId a2 = g2.input(q_input(0)), b2 = g2.input(q_input(1));
  const Kernel f2 = passes::fold_constants(one_output(g2, g2.mul({g2.constant(3), g2.mul({a2, b2})})));
  CHECK(root(f2).args.size() == 3);
  CHECK(passes::count_ops(f2).mul == 2);
}

TEST_CASE("fold: reciprocals cancel and a shared divisor becomes one reciprocal", "[passes][fold]") {
  Graph g;
  NodeId x = g.input(q_input(0)), a = g.input(q_input(1));
  // x * (1/x) * a -> a;  x * (a/x) -> a
  Kernel k1 = passes::fold_constants(one_output(g, g.mul({x, g.div(g.constant(1), x), a})));
  CHECK(root(k1).op == Op::kInput);
  CHECK(k1.outputs[0].node == k1.graph.input(q_input(1)));
  Graph g2;
  NodeId x2 = g2.input(q_input(0)), a2 = g2.input(q_input(1));
  Kernel k2 = passes::fold_constants(one_output(g2, g2.mul({g2.constant(3), x2, g2.div(a2, x2)})));
  CHECK(passes::count_ops(k2) == passes::OpCount{0, 1, 0, 0, 0, 0, 0});  // 3*a
  // a/x and b/x in one kernel: 1/x once, then a*(1/x) and b*(1/x) (2 divisions -> 1 and 2 products).
  Graph g3;
  NodeId x3 = g3.input(q_input(0)), a3 = g3.input(q_input(1)), b3 = g3.input(q_input(2));
  Kernel k3 = one_output(g3, g3.div(a3, x3));
  k3.outputs.push_back({"y", 1, k3.graph.div(b3, x3)});
  const Kernel f3 = passes::fold_constants(k3);
  CHECK(passes::count_ops(f3) == passes::OpCount{0, 2, 1, 0, 0, 0, 0});
  CHECK(shape(passes::fold_constants(f3)) == shape(f3));
  std::mt19937_64 rng(7);
  for (int i = 0; i < 1000; ++i) {
    std::vector<double> p;
    const std::vector<double> want = eval_at(k3, rng, p), got = eval_at(f3, rng, p);
    for (std::size_t j = 0; j < want.size(); ++j) CHECK(got[j] == Approx(want[j]).epsilon(1e-14));
  }
  // One quotient alone keeps its division.
  Graph g4;
  Kernel k4 = passes::fold_constants(one_output(g4, g4.div(g4.input(q_input(1)), g4.input(q_input(0)))));
  CHECK(root(k4).op == Op::kDiv);
}

TEST_CASE("fold: a formula too long to print is noted by the quantities it came from", "[passes][fold]") {
  Graph g;
  NodeId x = g.input(q_input(0));
  std::vector<NodeId> factors{x};
  const char* names[] = {"upper_arm.mass", "forearm.com.z", "wrist_1.Iyy", "shoulder.com.y", "a2", "d4", "wrist_2.mass", "a3"};
  for (int i = 0; i < 8; ++i) factors.push_back(g.constant(1.1 + 0.1 * i, names[i]));
  Kernel k = passes::fold_constants(one_output(g, g.mul(factors)));
  std::vector<NodeId> consts;
  for (NodeId id : ir::topo_order(k))
    if (k.graph.node(id).op == Op::kConst) consts.push_back(id);
  REQUIRE(consts.size() == 1);
  const NodeId c = consts[0];
  // The identity label is the old placeholder (so the passes see exactly what they saw before),
  // the note what a reader needs: every quantity involved, or as many as fit.
  CHECK(k.graph.label(c) == "folded");
  const std::string& note = k.graph.note(c);
  INFO(note);
  CHECK(note.rfind("from ", 0) == 0);
  CHECK(note.find("upper_arm.mass") != std::string::npos);
  CHECK(note.find("wrist_1.Iyy") != std::string::npos);
  CHECK(note.find(", ...") != std::string::npos);  // not all eight fit
  CHECK(note.size() <= 70);
  // Notes never split nodes: the same value and label with another note is the same constant.
  CHECK(k.graph.constant(k.graph.node(c).value, "folded", "something else") == c);
  CHECK(k.graph.note(c) == note);  // the first note is kept
}

TEST_CASE("trig: phase shifts and constant offsets", "[passes][trig]") {
  Graph g;
  NodeId q = g.input(q_input(0));
  NodeId s90 = g.sin(g.add({q, g.constant(std::numbers::pi / 2)}));
  Kernel k = passes::fold_constants(passes::rewrite_trig(one_output(g, s90)));
  CHECK(root(k).op == Op::kCos);  // sin(q + 90°) -> cos q
  Graph g2;
  NodeId q2 = g2.input(q_input(0));
  NodeId c180 = g2.cos(g2.add({q2, g2.constant(std::numbers::pi)}));
  Kernel k2 = passes::fold_constants(passes::rewrite_trig(one_output(g2, c180)));
  REQUIRE(root(k2).op == Op::kNeg);  // cos(q + 180°) -> -cos q
  CHECK(k2.graph.node(root(k2).args[0]).op == Op::kCos);
  // sin(q + 0.5) alone: one call of the shifted angle beats sin q cos c + cos q sin c.
  Graph g3;
  NodeId q3 = g3.input(q_input(0));
  NodeId s30 = g3.sin(g3.add({q3, g3.constant(0.5)}));
  Kernel k3 = passes::fold_constants(passes::rewrite_trig(one_output(g3, s30)));
  CHECK(root(k3).op == Op::kSin);
  CHECK(passes::count_ops(k3) == passes::OpCount{1, 0, 0, 1, 0, 0, 0});
  // Beside cos q, which is needed anyway: sin q cos c + cos q sin c, no sin(q + c).
  Graph g4;
  NodeId q4 = g4.input(q_input(0));
  NodeId e4 = g4.add({g4.sin(g4.add({q4, g4.constant(0.5)})), g4.cos(q4)});
  Kernel k4 = passes::fold_constants(passes::rewrite_trig(one_output(g4, e4)));
  auto c = passes::count_ops(k4);
  CHECK(c.sin == 1);
  CHECK(c.cos == 1);
  for (NodeId id : ir::topo_order(k4)) {
    const auto& n = k4.graph.node(id);
    if (n.op == Op::kSin || n.op == Op::kCos) CHECK(k4.graph.node(n.args[0]).op == Op::kInput);
  }
  std::vector<double> x{0.7};
  auto v = ir::evaluate(k4, [&](const ir::Input& in) { return x[static_cast<std::size_t>(in.index)]; });
  CHECK(v[0] == Approx(std::sin(1.2) + std::cos(0.7)).epsilon(1e-14));
}

TEST_CASE("every pass is semantics-preserving, idempotent and never adds work", "[passes][random]") {
  // States of their own per model, kernel and pass (FNV-1a of the three names): a new kernel does
  // not move the others' random states.
  auto seed_of = [](const std::string& key) {
    std::uint64_t h = 1469598103934665603ULL;
    for (const char c : key) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
    return h;
  };
  for (const auto& t : gendyn_test::all_models()) {
    auto model = model::load_model(t.yaml_path);
    const sym::Derivation d = sym::derive(model);
    auto ks = sym::lower(d);
    const sym::IkPlan ik = sym::derive_ik(model, d);  // after lower: it makes GiNaC symbols
    if (ik.solved) ks["inverse_kinematics"] = sym::lower_ik(d, ik);
    for (ir::Kernel* k : ks.all()) {
      for (const auto& pass : passes::pass_table()) {
        INFO(t.name << " " << k->name << " pass " << pass.name);
        std::mt19937_64 rng(seed_of(t.name + " " + k->name + " " + pass.name));
        // Passes run on the lowered IR and on the output of the previous pass.
        Kernel once = pass.run(*k);
        Kernel twice = pass.run(once);
        CHECK(shape(pass.run(twice)) == shape(twice));  // a fixed point after at most two runs
        // Never more work, on the input the default pipeline gives each pass (folded IR); a call
        // counts as several operations (the trig pass trades sin(q + c) for a product and a sum).
        // The pass's output is compared as it is and folded (passes may leave constants to fold,
        // while fold itself is not monotone: it can undo a factorisation by a product or two).
        Kernel folded = passes::fold_constants(*k);
        Kernel after = pass.run(folded);
        CHECK(std::min(passes::cost(after), passes::cost(passes::fold_constants(after))) <= passes::cost(folded));
        double worst = 0;
        const int points = 1000;  // every model, 6-DOF ones included
        for (int i = 0; i < points; ++i) {
          std::vector<double> p;
          std::vector<double> a, b;
          if (k->name == "inverse_kinematics") {  // at reachable targets: a pose of the arm
            a = eval_ik_at(*k, ks["transforms"], rng, p);
            b = eval_ik_at(once, ks["transforms"], rng, p);
          } else {
            a = eval_at(*k, rng, p);
            b = eval_at(once, rng, p);
          }
          REQUIRE(a.size() == b.size());
          for (std::size_t j = 0; j < a.size(); ++j) {
            // Inverse kinematics gives angles from atan2: across its branch cut (a zero whose sign
            // a pass changed) the same angle can come out a whole turn apart.
            const double diff = k->name == "inverse_kinematics" ? std::remainder(a[j] - b[j], 2 * std::numbers::pi) : a[j] - b[j];
            worst = std::max(worst, std::abs(diff) / std::max(1.0, std::abs(a[j])));
          }
        }
        // 1e-12 relative for every kernel but inverse kinematics, whose acos steps amplify
        // rounding by 1/√(R² − C²), large near the workspace boundary (seen: 1.8e-11).
        const double tol = k->name == "inverse_kinematics" ? 1e-9 : 1e-12;
        INFO("worst " << worst);
        CHECK(worst <= tol);
      }
      // The pipeline's rule is a safety net, not what makes the passes cheap: along the default
      // pipeline each pass by itself (without the rule) costs no more than its input, but for
      // fold, which after factor can cost a few operations more by keeping shared products
      // whole (the derivative kernels and the articulated-body one); there the rule keeps its input.
      Kernel cur = *k;
      int stage = 0;
      for (const passes::PassInfo* pass : passes::parse_pipeline(passes::kDefaultPipeline)) {
        Kernel next = pass->run(cur);
        INFO(t.name << " " << k->name << " stage " << ++stage << " " << pass->name);
        if (std::string(pass->name) != "fold") CHECK(passes::cost(next) <= passes::cost(cur));
        cur = passes::run_pass(*pass, cur);
      }
    }
  }
}

TEST_CASE("pipeline: a pass's result is kept only if it costs no more than its input", "[passes]") {
  // Two made-up passes around one kernel y = (a + b) * sin(a): one duplicates the sine (costlier
  // by a call), one drops it (cheaper). The pipeline keeps the cheap one and refuses the other,
  // with the same cost function everything else uses.
  Graph g;
  NodeId a = g.input(q_input(0)), b = g.input(q_input(1));
  const Kernel k = one_output(g, g.mul({g.add({a, b}), g.sin(a)}));
  auto costlier = [](const Kernel& in) {
    Kernel out = in;
    ir::Graph& h = out.graph;
    NodeId x = h.input(q_input(0));
    out.outputs[0].node = h.add({out.outputs[0].node, h.mul({h.sin(h.add({x, h.constant(0.5)})), h.constant(0)})});
    return out;
  };
  auto cheaper = [](const Kernel& in) {
    Kernel out = in;
    ir::Graph& h = out.graph;
    out.outputs[0].node = h.add({h.input(q_input(0)), h.input(q_input(1))});
    return out;
  };
  const passes::PassInfo worse{"worse", +costlier, "adds a call"};
  const passes::PassInfo better{"better", +cheaper, "drops a call"};
  REQUIRE(passes::cost(worse.run(k)) > passes::cost(k));
  CHECK(shape(passes::run_pass(worse, k)) == shape(k));
  CHECK(shape(passes::run_pass(better, k)) == shape(better.run(k)));
  std::vector<std::string> seen;
  passes::PipelineHooks hooks;
  hooks.after_pass = [&](const std::string& name, const Kernel& out) {
    seen.push_back(name);
    CHECK(passes::cost(out) <= passes::cost(k));
  };
  const Kernel both = passes::run_pipeline(k, {&worse, &better, &worse}, hooks);
  CHECK(shape(both) == shape(better.run(k)));
  CHECK(seen == std::vector<std::string>{"worse", "better", "worse"});
  // The cost: a call as 8, a division as 4, the rest as 1 each.
  passes::OpCount c;
  c.add = 2;
  c.mul = 3;
  c.div = 1;
  c.sin = 1;
  c.sqrt = 1;
  c.other = 1;
  CHECK(passes::cost(c) == 2 + 3 + 4 + 8 + 8 + 1);
}

TEST_CASE("trig: sums of joint angles and multiple angles use per-joint sin/cos only", "[passes][trig]") {
  Graph g;
  NodeId q2 = g.input(q_input(1)), q3 = g.input(q_input(2));
  NodeId e = g.add({g.sin(g.add({q2, q3})), g.cos(g.mul({g.constant(2), q2})), g.sin(g.mul({g.constant(3), q3}))});
  Kernel k = passes::fold_constants(passes::rewrite_trig(one_output(g, e)));
  auto c = passes::count_ops(k);
  CHECK(c.sin == 2);  // sin q2, sin q3
  CHECK(c.cos == 2);  // cos q2, cos q3
  for (NodeId id : ir::topo_order(k)) {
    const auto& n = k.graph.node(id);
    if (n.op == Op::kSin || n.op == Op::kCos) CHECK(k.graph.node(n.args[0]).op == Op::kInput);
  }
  // And the value is unchanged.
  std::vector<double> x{0.3, -1.1, 0.7};
  auto orig = ir::evaluate(one_output(g, e), [&](const ir::Input& in) { return x[static_cast<std::size_t>(in.index)]; });
  auto now = ir::evaluate(k, [&](const ir::Input& in) { return x[static_cast<std::size_t>(in.index)]; });
  CHECK(now[0] == Approx(orig[0]).epsilon(1e-14));
  CHECK(orig[0] == Approx(std::sin(-0.4) + std::cos(-2.2) + std::sin(2.1)).epsilon(1e-14));
}

TEST_CASE("pythag: s^2 + c^2 -> 1 inside a larger sum", "[passes][pythag]") {
  Graph g;
  NodeId q = g.input(q_input(0)), x = g.input(q_input(1)), y = g.input(q_input(2));
  NodeId s = g.sin(q), c = g.cos(q), k = g.constant(0.7, "m2");
  // k*x*s*s + k*x*c*c + y  ->  k*x + y
  NodeId e = g.add({g.mul({k, x, s, s}), g.mul({k, x, g.pow(c, 2)}), y});
  Kernel out = passes::fold_constants(passes::pythagorean(one_output(g, e)));
  CHECK(passes::count_ops(out) == passes::OpCount{1, 1, 0, 0, 0, 0, 0});
  // Different signs or different rests are left alone.
  Graph g2;
  NodeId q2 = g2.input(q_input(0)), x2 = g2.input(q_input(1));
  NodeId e2 = g2.add({g2.mul({x2, g2.sin(q2), g2.sin(q2)}), g2.neg(g2.mul({x2, g2.cos(q2), g2.cos(q2)}))});
  Kernel k2 = one_output(g2, e2);
  CHECK(passes::count_ops(passes::pythagorean(k2)) == passes::count_ops(k2));
}

TEST_CASE("factor: shared factors are pulled out of sums", "[passes][factor]") {
  Graph g;
  NodeId a = g.input(q_input(0)), b = g.input(q_input(1)), x = g.input(q_input(2)), y = g.input(q_input(3));
  // a*x + a*y + b*x*a  ->  a*(x + y + b*x): 3 multiplications become 2
  NodeId e = g.add({g.mul({a, x}), g.mul({a, y}), g.mul({b, x, a})});
  Kernel k = one_output(g, e);
  Kernel out = passes::fold_constants(passes::factor_sums(k));
  CHECK(passes::count_ops(k).mul == 4);
  CHECK(passes::count_ops(out).mul == 2);
  CHECK(passes::count_ops(out).add == 2);
}

TEST_CASE("cse: operand pairs shared by several sums become one node", "[passes][cse]") {
  Graph g;
  NodeId x = g.input(q_input(0)), y = g.input(q_input(1)), z = g.input(q_input(2)), w = g.input(q_input(3));
  Kernel k;
  k.name = "test";
  NodeId s1 = g.add({x, y, z}), s2 = g.add({w, y, x}), s3 = g.add({x, y, w, z});
  k.graph = g;
  k.outputs = {{"y", 0, s1}, {"y", 1, s2}, {"y", 2, s3}};
  Kernel out = passes::cse_pairs(k);
  CHECK(passes::count_ops(k).add == 7);
  CHECK(passes::count_ops(out).add < 7);  // x + y once, then reused
  std::vector<double> v{0.5, -1.25, 2.0, 3.5};
  auto a = ir::evaluate(k, [&](const ir::Input& in) { return v[static_cast<std::size_t>(in.index)]; });
  auto b = ir::evaluate(out, [&](const ir::Input& in) { return v[static_cast<std::size_t>(in.index)]; });
  CHECK(a == b);
}

TEST_CASE("pipeline names are checked", "[passes]") {
  CHECK(passes::parse_pipeline("fold,trig,fold").size() == 3);
  CHECK_THROWS_WITH(passes::parse_pipeline("fold,cse9"), Catch::Contains("unknown pass 'cse9'"));
}

TEST_CASE("lanes: mirrored twins become one pair operation each and compute what they did", "[passes][lanes]") {
  // q0 and q1 mirror each other (a left and a right joint); q2 is shared. The twins differ in
  // their constants and in a sign, as mirrored limbs do.
  Graph g;
  ir::Input l = q_input(0), r = q_input(1);
  l.mirror = 1;
  r.mirror = 0;
  const NodeId q0 = g.input(l), q1 = g.input(r), q2 = g.input(q_input(2));
  auto limb = [&](NodeId q, double a, double b) {
    const NodeId s = g.sin(q), c = g.cos(q);
    return g.add({g.mul({g.constant(a), s, q2}), g.mul({g.constant(b), c, s}), g.mul({c, q2, q2})});
  };
  const NodeId left = limb(q0, 2.5, 0.3), right = g.neg(limb(q1, 1.5, -0.7));
  Kernel k;
  k.name = "test";
  k.graph = std::move(g);
  k.outputs = {{"y", 0, left}, {"y", 1, right}, {"y", 2, k.graph.add({left, right, q2})}};
  const Kernel paired = passes::pair_lanes(k);
  REQUIRE(ir::has_lanes(paired));
  const passes::OpCount before = passes::count_ops(k), after = passes::count_ops(paired);
  CHECK(after.paired > 0);
  CHECK(passes::cost(after) < passes::cost(before));
  // Both lanes are counted: the same operations as before (nothing was computed twice).
  CHECK(after.add == before.add);
  CHECK(after.mul == before.mul);
  std::mt19937_64 rng(20261224);
  for (int i = 0; i < 200; ++i) {
    std::vector<double> p;
    const std::vector<double> a = eval_at(k, rng, p), b = eval_at(paired, rng, p), c = eval_at(ir::unlift(paired), rng, p);
    for (std::size_t j = 0; j < a.size(); ++j) {
      CHECK(b[j] == Approx(a[j]).epsilon(1e-14).margin(1e-14));
      CHECK(c[j] == b[j]);  // unlift is the same arithmetic, lane by lane
    }
  }
  CHECK(shape(passes::pair_lanes(paired)) == shape(paired));  // a fixed point
  // The other passes but cse leave a paired kernel as it is.
  CHECK(shape(passes::run_pass(*passes::parse_pipeline("fold")[0], paired)) == shape(paired));
  // Without mirrored inputs nothing changes.
  Kernel plain = k;
  plain.graph = Graph{};
  const NodeId p0 = plain.graph.input(q_input(0)), p1 = plain.graph.input(q_input(1));
  plain.outputs = {{"y", 0, plain.graph.mul({plain.graph.sin(p0), plain.graph.constant(2.0)})},
                   {"y", 1, plain.graph.mul({plain.graph.sin(p1), plain.graph.constant(3.0)})}};
  CHECK(!ir::has_lanes(passes::pair_lanes(plain)));
}

TEST_CASE("lanes: twin limbs are found by the tree's shape", "[passes][lanes]") {
  // Solo-12: four legs of one shape on the base, paired in the order they are listed.
  const model::RobotModel m = model::load_model(GENDYN_MODELS_DIR "/solo12.yaml");
  const sym::Derivation d = sym::derive(m);
  std::map<std::string, int> index;
  std::map<int, int> mirror;
  for (const auto& [s, info] : d.symbols)
    if (info.kind == sym::SymbolInfo::Kind::kInput && info.input.kind == ir::InputKind::kQ) {
      index[info.input.name] = info.input.index;
      mirror[info.input.index] = info.input.mirror;
    }
  for (const char* joint : {"HAA", "HFE", "KFE"}) {
    INFO(joint);
    CHECK(mirror.at(index.at(std::string("FL_") + joint)) == index.at(std::string("FR_") + joint));
    CHECK(mirror.at(index.at(std::string("FR_") + joint)) == index.at(std::string("FL_") + joint));
    CHECK(mirror.at(index.at(std::string("HL_") + joint)) == index.at(std::string("HR_") + joint));
  }
  CHECK(mirror.at(0) == -1);  // the base's position
  // A serial chain has none.
  const sym::Derivation chain = sym::derive(model::load_model(GENDYN_MODELS_DIR "/ur3.yaml"));
  for (const auto& [s, info] : chain.symbols)
    if (info.kind == sym::SymbolInfo::Kind::kInput) CHECK(info.input.mirror == -1);
}

TEST_CASE("lanes: a floating base's tau inputs are indexed, named and mirrored as qd is", "[passes][lanes]") {
  // q has seven base coordinates and qd six: tau[6] is the first joint's, named after it, and its
  // twin is the twin joint's qd index (a q index here mirrored nothing and paired nothing).
  const model::RobotModel m = model::load_model(GENDYN_MODELS_DIR "/solo12.yaml");
  const sym::Derivation d = sym::derive(m);
  sym::LowerOptions lo;
  lo.kernels = {"forward_dynamics"};
  const kernels::KernelSet ks = sym::lower(d, lo);
  std::map<int, const ir::Input*> qd, tau;
  for (const ir::Input& in : ks["forward_dynamics"].graph.inputs()) {
    if (in.kind == ir::InputKind::kQd) qd[in.index] = &in;
    if (in.kind == ir::InputKind::kTau) tau[in.index] = &in;
  }
  REQUIRE(tau.size() == 18);
  for (const auto& [i, t] : tau) {
    INFO(t->name);
    REQUIRE(qd.count(i));
    CHECK(t->name == "tau_" + qd.at(i)->name.substr(3));
    CHECK(t->mirror == qd.at(i)->mirror);
  }
  CHECK(tau.at(6)->name == "tau_FL_HAA");
  CHECK(tau.at(6)->mirror == 9);
}
