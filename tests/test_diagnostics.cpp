// Diagnostics audit (issue 7, "Hardening"): one test per error class. Each writes a small bad
// input into a fresh directory, fills an output directory with a previous good generation, runs
// the built CLI on the bad input into it and checks
//   - the exit code the README documents (2 model error, 3 output error),
//   - stderr's first line: `FILE:LINE:COL: error: MESSAGE`, LINE:COL computed here from the input
//     text (the offending token), MESSAGE saying what was expected,
//   - that the output directory is byte-for-byte as it was: the same files (no temporaries left),
//     the same contents, the same modification times.
// Model errors are also run into a directory that does not exist yet: it must not be created.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "gendyn/emit/write_files.hpp"
#include "gendyn/model/load.hpp"

namespace fs = std::filesystem;

namespace {

// A 2-DOF model; every bad input below is this text with one change.
const std::string kGood = R"(name: arm2
convention: dh
parameters:
  L1: 0.5
  m1: 2 * L1
joints:
  - {name: q1, type: revolute, dh: {a: L1, alpha: 0}, limits: {position: [-2, 2], velocity: 3}}
  - {name: q2, type: revolute, dh: {a: 0.4, alpha: 0}}
links:
  - {mass: m1, com: [-0.25, 0, 0], inertia: {xx: 0.01, yy: 0.05, zz: 0.05}}
  - {mass: 1.5, com: [-0.2, 0, 0], inertia: {xx: 0.01, yy: 0.04, zz: 0.04}}
)";

// The same arm as URDF (robot arm2, joints j1, j2).
const std::string kGoodUrdf = R"(<?xml version="1.0"?>
<robot name="arm2">
  <link name="base"/>
  <link name="link1">
    <inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.2 0 0"/><mass value="1.5"/><inertia ixx="0.01" iyy="0.04" izz="0.04" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="3" effort="10"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
  </joint>
</robot>
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  REQUIRE(s.find(from, p + 1) == std::string::npos);  // unique, so the change is the intended one
  return s.replace(p, from.size(), to);
}

// "LINE:COL" (1-based) of `token` inside the one occurrence of `context` in `text`.
std::string at(const std::string& text, const std::string& context, const std::string& token) {
  const auto c = text.find(context);
  REQUIRE(c != std::string::npos);
  REQUIRE(text.find(context, c + 1) == std::string::npos);
  const auto t = text.find(token, c);
  REQUIRE(t != std::string::npos);
  REQUIRE(t < c + context.size());
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(t), '\n');
  const auto nl = text.rfind('\n', t == 0 ? 0 : t - 1);
  const auto col = nl == std::string::npos || t == 0 ? t + 1 : t - nl;
  return std::to_string(line) + ":" + std::to_string(col);
}
std::string at(const std::string& text, const std::string& token) { return at(text, token, token); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  REQUIRE(out.good());
}

struct Entry {
  bool dir = false;
  std::string bytes;
  fs::file_time_type mtime;
};
using Snapshot = std::map<std::string, Entry>;  // path relative to the directory

Snapshot snapshot(const fs::path& dir) {
  Snapshot s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {  // dot files (temporaries) included
    Entry x;
    x.dir = e.is_directory();
    if (!x.dir) x.bytes = slurp(e.path());
    x.mtime = fs::last_write_time(e.path());
    s[fs::relative(e.path(), dir).string()] = x;
  }
  return s;
}

// The directory holds exactly what it held, byte for byte, with the same times.
void check_unchanged(const Snapshot& before, const fs::path& dir) {
  const Snapshot after = snapshot(dir);
  for (const auto& [name, e] : after) {
    INFO("in the output directory after the run: " << name);
    CHECK(before.count(name) == 1);  // nothing new (a temporary, a backup, a half-written file)
  }
  for (const auto& [name, e] : before) {
    INFO("output file " << name);
    auto it = after.find(name);
    REQUIRE(it != after.end());  // nothing removed
    CHECK(it->second.dir == e.dir);
    CHECK(it->second.bytes == e.bytes);
    CHECK(it->second.mtime == e.mtime);
  }
}

struct Result {
  int rc = -1;             // exit code, or 128 + signal
  std::string first_line;  // of stderr
  std::string err;
};

// Runs a shell command line, stdout and stderr into files of `work`.
Result run(const std::string& cmd, const fs::path& work) {
  const fs::path out = work / "stdout.txt", err = work / "stderr.txt";
  const std::string line = cmd + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(line.c_str());
  Result r;
  if (WIFEXITED(status)) r.rc = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.rc = 128 + WTERMSIG(status);
  r.err = slurp(err);
  r.first_line = r.err.substr(0, r.err.find('\n'));
  UNSCOPED_INFO("command: " << line << "\nstderr: " << r.err);
  return r;
}

std::string gendyn_cmd(const std::string& args) { return std::string(GENDYN_EXE) + " " + args; }

// A scratch directory per test: `out` holds a previous good generation, every file dated back to
// 2001 so that any rewrite, even with the same bytes, shows in the modification time.
struct Workspace {
  fs::path dir, out;
  explicit Workspace(const std::string& tag, const std::string& good_text = kGood, const std::string& good_name = "good.yaml") {
    dir = fs::temp_directory_path() / ("gendyn_diag_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::permissions(dir, fs::perms(0755));  // readable by an unprivileged user (see unwritable)
    out = dir / "out";
    const fs::path good = dir / good_name;
    spit(good, good_text);
    const Result r = run(gendyn_cmd(good.string() + " -o " + out.string()), dir);
    REQUIRE(r.rc == 0);
    const auto old = fs::file_time_type::clock::now() - std::chrono::hours(24 * 365 * 25);
    int files = 0;
    for (const auto& e : fs::directory_iterator(out)) {
      fs::last_write_time(e.path(), old);
      ++files;
    }
    REQUIRE(files >= 10);  // the whole set of kernels, model header, umbrella header
  }
  ~Workspace() {
    std::error_code ec;
    fs::permissions(out, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir, ec);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
};

// A model error: exit code 2, `FILE:POS: error: MESSAGE` first on stderr, the output directory
// unchanged, and a directory that did not exist not created.
void check_model_error(const Workspace& ws, const std::string& file_name, const std::string& text,
                       const std::string& pos, const std::string& message) {
  const fs::path input = ws.dir / file_name;
  spit(input, text);
  const Snapshot before = snapshot(ws.out);
  const Result r = run(gendyn_cmd(input.string() + " -o " + ws.out.string()), ws.dir);
  CHECK(r.rc == 2);
  CHECK(r.first_line == input.string() + ":" + pos + ": error: " + message);
  check_unchanged(before, ws.out);

  const fs::path fresh = ws.dir / "fresh";
  const Result r2 = run(gendyn_cmd(input.string() + " -o " + fresh.string()), ws.dir);
  CHECK(r2.rc == 2);
  CHECK(r2.first_line == r.first_line);
  CHECK_FALSE(fs::exists(fresh));
}

void check_model_error(const Workspace& ws, const std::string& text, const std::string& pos, const std::string& message) {
  check_model_error(ws, "bad.yaml", text, pos, message);
}

bool running_as_root() { return ::geteuid() == 0; }

}  // namespace

TEST_CASE("diagnostics: YAML syntax errors", "[diagnostics]") {
  Workspace ws("syntax");
  SECTION("a value where a key's value already is") {
    const std::string t = replace(kGood, "convention: dh", "convention: dh: mdh");
    check_model_error(ws, t, at(t, "dh: mdh", ": mdh"), "YAML syntax: illegal map value");
  }
  SECTION("an unclosed flow sequence") {
    const std::string t = replace(kGood, "L1: 0.5", "L1: [0.5");
    check_model_error(ws, t, at(t, "[0.5", "["), "YAML syntax: '[' is never closed (expected ']')");
  }
  SECTION("an unclosed flow sequence inside a flow mapping") {
    const std::string t = replace(kGood, "position: [-2, 2]", "position: [-2, 2");
    check_model_error(ws, t, at(t, "velocity: 3}", "}"), "YAML syntax: '}' closes the '[' at " + at(t, "[-2, 2", "[") + " (expected ']')");
  }
  SECTION("an unclosed flow mapping") {
    const std::string t = replace(kGood, "dh: {a: 0.4, alpha: 0}}", "dh: {a: 0.4, alpha: 0}");
    check_model_error(ws, t, at(t, "- {name: q2", "{"), "YAML syntax: '{' is never closed (expected '}')");
  }
  SECTION("a bracket closed by the wrong one") {
    const std::string t = replace(kGood, "com: [-0.2, 0, 0]", "com: [-0.2, 0, 0}");
    check_model_error(ws, t, at(t, "[-0.2, 0, 0}", "}"), "YAML syntax: '}' closes the '[' at " + at(t, "[-0.2,", "[") + " (expected ']')");
  }
}

TEST_CASE("diagnostics: wrong types", "[diagnostics]") {
  Workspace ws("type");
  SECTION("a string where a number is expected") {
    const std::string t = replace(kGood, "mass: 1.5", "mass: \"heavy\"");
    check_model_error(ws, t, at(t, "\"heavy\"", "heavy"), "undefined parameter 'heavy' (expected one of L1, m1)");
  }
  SECTION("a list where a number is expected") {
    const std::string t = replace(kGood, "mass: 1.5", "mass: [1.5]");
    check_model_error(ws, t, at(t, "[1.5]", "["), "expected mass (a number or expression)");
  }
  SECTION("a number where a list is expected") {
    const std::string t = replace(kGood, "com: [-0.2, 0, 0]", "com: -0.2");
    check_model_error(ws, t, at(t, "com: -0.2", "-0.2"), "expected com as a list of 3 numbers [x, y, z]");
  }
  SECTION("a mapping where a list is expected") {
    const std::string t = replace(kGood, "position: [-2, 2]", "position: {lo: -2, hi: 2}");
    check_model_error(ws, t, at(t, "{lo:", "{"), "expected position limits as [lower, upper]");
  }
  SECTION("a mapping where the list of joints is expected") {
    const auto from = kGood.find("joints:\n"), to = kGood.find("links:\n");
    const std::string t = kGood.substr(0, from) + "joints: {q1: revolute, q2: revolute}\n" + kGood.substr(to);
    check_model_error(ws, t, at(t, "{q1: revolute", "{"), "expected a non-empty list of joints");
  }
}

TEST_CASE("diagnostics: unknown keys", "[diagnostics]") {
  Workspace ws("unknown_key");
  SECTION("a misspelt key gets a suggestion") {
    const std::string t = replace(kGood, "{mass: 1.5,", "{masss: 1.5,");
    check_model_error(ws, t, at(t, "masss"), "unknown key 'masss'; did you mean 'mass'? (expected one of name, mass, com, inertia)");
  }
  SECTION("a key unlike any other lists the allowed ones") {
    const std::string t = kGood + "colour: red\n";
    check_model_error(ws, t, at(t, "colour"), "unknown key 'colour' (expected one of name, convention, gravity, parameters, symbolic, joints, links, tool, frames, kernels)");
  }
  SECTION("a key given twice") {
    const std::string t = replace(kGood, "convention: dh\n", "convention: dh\nconvention: mdh\n");
    check_model_error(ws, t, at(t, "convention: mdh", "convention"), "duplicate key 'convention' (first at 2:1)");
  }
}

TEST_CASE("diagnostics: missing required keys", "[diagnostics]") {
  Workspace ws("missing_key");
  SECTION("a joint without its type") {
    const std::string t = replace(kGood, "{name: q2, type: revolute, ", "{name: q2, ");
    check_model_error(ws, t, at(t, "- {name: q2", "{"), "missing key 'type' (expected revolute or prismatic)");
  }
  SECTION("a model without links") {
    const std::string t = kGood.substr(0, kGood.find("links:"));
    check_model_error(ws, t, "1:1", "missing key 'links' (expected a list of links, one per joint)");
  }
  SECTION("an inertia without zz") {
    const std::string t = replace(kGood, "yy: 0.04, zz: 0.04", "yy: 0.04");
    check_model_error(ws, t, at(t, "{xx: 0.01, yy: 0.04}", "{"), "missing inertia entry 'zz'");
  }
}

TEST_CASE("diagnostics: values out of range", "[diagnostics]") {
  Workspace ws("range");
  SECTION("a negative mass") {
    const std::string t = replace(kGood, "mass: 1.5", "mass: -1.5");
    check_model_error(ws, t, at(t, "-1.5"), "negative mass -1.5 kg (expected >= 0)");
  }
  SECTION("position limits with min > max") {
    const std::string t = replace(kGood, "position: [-2, 2]", "position: [2, -2]");
    check_model_error(ws, t, at(t, "[2, -2]", "["), "lower position limit 2 is not below the upper one -2 (expected [lower, upper] with lower < upper)");
  }
  SECTION("a zero velocity limit") {
    const std::string t = replace(kGood, "velocity: 3", "velocity: 0");
    check_model_error(ws, t, at(t, "velocity: 0", "0"), "velocity limit must be positive");
  }
  SECTION("a negative friction band") {
    const std::string t = replace(kGood, "{name: q2, type: revolute, ", "{name: q2, type: revolute, friction: {viscous: 0.1, band: -0.5}, ");
    check_model_error(ws, t, at(t, "-0.5"), "friction band velocity must be positive");
  }
}

TEST_CASE("diagnostics: physically unrealisable inertia", "[diagnostics]") {
  Workspace ws("inertia");
  SECTION("principal moments violating the triangle inequality") {
    const std::string t = replace(kGood, "xx: 0.01, yy: 0.04, zz: 0.04", "xx: 0.01, yy: 0.01, zz: 0.04");
    check_model_error(ws, t, at(t, "{xx: 0.01, yy: 0.01", "{"),
                      "inertia tensor of link 'link2' violates the triangle inequality: principal moments 0.01 + 0.01 < 0.04 (no rigid body has these)");
  }
  SECTION("a tensor that is not positive semi-definite") {
    const std::string t = replace(kGood, "xx: 0.01, yy: 0.04, zz: 0.04", "xx: -0.01, yy: 0.04, zz: 0.04");
    check_model_error(ws, t, at(t, "{xx: -0.01", "{"),
                      "inertia tensor of link 'link2' is not positive semi-definite: principal moments -0.01, 0.04, 0.04 (expected all >= 0)");
  }
}

TEST_CASE("diagnostics: circular parameter definitions", "[diagnostics]") {
  Workspace ws("circular");
  SECTION("two parameters defined by each other") {
    const std::string t = replace(kGood, "L1: 0.5", "L1: m1 / 2");
    check_model_error(ws, t, at(t, "m1 / 2"), "circular parameter reference: L1 -> m1 -> L1");
  }
  SECTION("a parameter defined by itself") {
    const std::string t = replace(kGood, "L1: 0.5", "L1: L1 + 0.5");
    check_model_error(ws, t, at(t, "L1 + 0.5"), "circular parameter reference: L1 -> L1");
  }
}

TEST_CASE("diagnostics: undefined parameters", "[diagnostics]") {
  Workspace ws("undefined");
  SECTION("in a parameter's definition") {
    const std::string t = replace(kGood, "m1: 2 * L1", "m1: 2 * L7");
    check_model_error(ws, t, at(t, "L7"), "undefined parameter 'L7' (expected one of L1, m1)");
  }
  SECTION("inside a quoted value (the column counts the quote)") {
    const std::string t = replace(kGood, "mass: 1.5", "mass: \"2 * L7\"");
    check_model_error(ws, t, at(t, "L7"), "undefined parameter 'L7' (expected one of L1, m1)");
  }
  SECTION("named as symbolic") {
    const std::string t = replace(kGood, "joints:\n", "symbolic: [m1, L9]\njoints:\n");
    check_model_error(ws, t, at(t, "L9"), "symbolic names undefined parameter 'L9' (expected one of L1, m1)");
  }
}

TEST_CASE("diagnostics: unsupported URDF constructs", "[diagnostics][urdf]") {
  Workspace ws("urdf", kGoodUrdf, "good.urdf");
  const std::string link3 = R"(  <link name="link3">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
)";
  SECTION("a tree branching at the root into equally long chains, without --tip") {
    const std::string t = replace(kGoodUrdf, "</robot>", link3 + R"(  <joint name="j3" type="revolute">
    <parent link="base"/><child link="link3"/><axis xyz="0 1 0"/><origin xyz="0 0 0.1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <link name="link4">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j4" type="revolute">
    <parent link="link3"/><child link="link4"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>)");
    check_model_error(ws, "bad.urdf", t, at(t, "<link name=\"base\"/>", "<"),
                      "URDF: the tree branches at link 'base' into equally long chains (moving joints 'j1', 'j3'); name the "
                      "chain's end with --tip LINK (one of link2, link4), the rest is locked");
  }
  SECTION("a floating joint on the chain") {
    const std::string t = replace(kGoodUrdf, "name=\"j2\" type=\"continuous\"", "name=\"j2\" type=\"floating\"");
    check_model_error(ws, "bad.urdf", t, at(t, "type=\"floating\"", "type"),
                      "URDF: joint 'j2' on the chain is floating; gendyn's joints are revolute, continuous, prismatic and fixed "
                      "(expected one of them, a --root beyond it (--root link2 --base floating: that link a free-flying base), "
                      "or --lock j2=0 to keep it at its origin)");
  }
  SECTION("two root links") {
    const std::string t = replace(kGoodUrdf, "<link name=\"base\"/>", "<link name=\"base\"/>\n  <link name=\"spare\"/>");
    check_model_error(ws, "bad.urdf", t, at(t, "<link name=\"spare\"/>", "<link"),
                      "URDF: two root links, 'base' (3:3) and 'spare' (expected one link that is no joint's child: join 'spare' to the "
                      "tree with a joint, or remove it)");
  }
  SECTION("a joint whose parent link does not exist") {
    const std::string t = replace(kGoodUrdf, "<parent link=\"base\"/>", "<parent link=\"plinth\"/>");
    check_model_error(ws, "bad.urdf", t, at(t, "<parent link=\"plinth\"/>", "<parent"),
                      "URDF: joint 'j1' names parent link 'plinth', which is not a link of the robot (expected one of base, link1, link2)");
  }
  SECTION("a cycle of parents") {
    const std::string t = replace(kGoodUrdf, "</robot>", "  <joint name=\"j3\" type=\"fixed\"><parent link=\"link2\"/><child link=\"base\"/></joint>\n</robot>");
    check_model_error(ws, "bad.urdf", t, at(t, "<robot name=\"arm2\">", "<robot"),
                      "URDF: every link is the child of a joint: the joints close a cycle (expected a tree, one root link that is no joint's "
                      "child)");
  }
  SECTION("a link with a mass but no inertia") {
    const std::string t = replace(kGoodUrdf, "<mass value=\"1.5\"/><inertia ixx=\"0.01\" iyy=\"0.04\" izz=\"0.04\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>",
                                  "<mass value=\"1.5\"/>");
    check_model_error(ws, "bad.urdf", t, at(t, "<inertial><origin xyz=\"0.2 0 0\"/><mass value=\"1.5\"/></inertial>", "<inertial>"),
                      "URDF: link 'link2' has a mass but no <inertia> (expected <inertia ixx=\"...\" ixy=\"...\" ixz=\"...\" iyy=\"...\" "
                      "iyz=\"...\" izz=\"...\"/>, zeros for a point mass; a YAML model on the URDF can give it)");
  }
  SECTION("a planar joint on the chain") {
    const std::string t = replace(kGoodUrdf, "name=\"j1\" type=\"revolute\"", "name=\"j1\" type=\"planar\"");
    check_model_error(ws, "bad.urdf", t, at(t, "type=\"planar\"", "type"),
                      "URDF: joint 'j1' on the chain is planar; gendyn's joints are revolute, continuous, prismatic and fixed "
                      "(expected one of them, a --root beyond it, or --lock j1=0 to keep it at its origin)");
  }
  SECTION("a mimic cycle") {
    std::string t = replace(kGoodUrdf, "<origin xyz=\"0.5 0 0\"/><axis xyz=\"0 0 1\"/>",
                            "<origin xyz=\"0.5 0 0\"/><axis xyz=\"0 0 1\"/><mimic joint=\"j1\" multiplier=\"2\"/>");
    t = replace(t, "<child link=\"link1\"/><axis xyz=\"0 0 1\"/>", "<child link=\"link1\"/><axis xyz=\"0 0 1\"/><mimic joint=\"j2\"/>");
    check_model_error(ws, "bad.urdf", t, at(t, "<joint name=\"j1\"", "<"),
                      "URDF: mimic cycle through joint 'j1' (expected each mimic chain to end at an independent joint)");
  }
  SECTION("a closed loop: a link with two parent joints") {
    const std::string t = replace(kGoodUrdf, "</robot>", R"(  <joint name="j3" type="fixed">
    <parent link="base"/><child link="link2"/>
  </joint>
</robot>)");
    check_model_error(ws, "bad.urdf", t, at(t, "<joint name=\"j3\"", "<"),
                      "URDF: link 'link2' is the child of joint 'j2' (14:3) and of joint 'j3': a closed loop (expected one parent "
                      "joint per link, a tree)");
  }
  SECTION("a mimic joint is a coupled coordinate, not an error") {
    const std::string t = replace(kGoodUrdf, "<origin xyz=\"0.5 0 0\"/><axis xyz=\"0 0 1\"/>",
                                  "<origin xyz=\"0.5 0 0\"/><axis xyz=\"0 0 1\"/><mimic joint=\"j1\" multiplier=\"2\"/>");
    const auto m = gendyn::model::load_urdf_from_string(t, "ok.urdf");
    REQUIRE(m.dof() == 2);
    CHECK(m.independent_joints() == std::vector<int>{0});
    CHECK(m.joints[1].coupling.master == 0);
    CHECK(m.joints[1].coupling.multiplier == 2.0);
  }
}

TEST_CASE("diagnostics: a usage error is exit code 1 and writes nothing", "[diagnostics]") {
  Workspace ws("usage");
  const Snapshot before = snapshot(ws.out);
  const Result r = run(gendyn_cmd((ws.dir / "good.yaml").string() + " -o " + ws.out.string() + " --namespace other --passes=nosuch"), ws.dir);
  CHECK(r.rc == 1);
  CHECK_THAT(r.first_line, Catch::StartsWith("gendyn: error: ") && Catch::Contains("nosuch"));
  check_unchanged(before, ws.out);
}

// Output errors: the model is good, the new generation differs from the old one in every file
// (another namespace), and writing it fails. Exit code 3, no existing file changed.
TEST_CASE("diagnostics: an unwritable output directory", "[diagnostics]") {
  Workspace ws("unwritable");
  const std::string args = (ws.dir / "good.yaml").string() + " -o " + ws.out.string() + " --namespace other";
  const Snapshot before = snapshot(ws.out);
  SECTION("a read-only directory (chmod 0555)") {
    fs::permissions(ws.out, fs::perms(0555));
    std::string cmd = gendyn_cmd(args);
    if (running_as_root()) {
      // chmod does not stop root (CAP_DAC_OVERRIDE): run the CLI as nobody, for whom it does.
      const std::string probe = "setpriv --reuid=65534 --regid=65534 --clear-groups sh -c 'test -r " +
                                (ws.dir / "good.yaml").string() + " && test -x " + GENDYN_EXE + "' 2>/dev/null";
      if (std::system(probe.c_str()) != 0) {
        WARN("running as root, and setpriv cannot run gendyn as nobody on this model (no setpriv, or the temporary "
             "directory is not readable by nobody): the read-only case is not run");
        return;
      }
      cmd = "setpriv --reuid=65534 --regid=65534 --clear-groups " + cmd;
    }
    const Result r = run(cmd, ws.dir);
    CHECK(r.rc == 3);
    CHECK_THAT(r.first_line, Catch::StartsWith("gendyn: error: cannot write '" + ws.out.string() + "/arm2") &&
                                 Catch::EndsWith("': Permission denied"));
    fs::permissions(ws.out, fs::perms(0755));
    check_unchanged(before, ws.out);
  }
  SECTION("an output path under a regular file") {
    const fs::path file = ws.dir / "a_file";
    spit(file, "x");
    const Result r = run(gendyn_cmd((ws.dir / "good.yaml").string() + " -o " + (file / "sub").string()), ws.dir);
    CHECK(r.rc == 3);
    CHECK(r.first_line == "gendyn: error: cannot create output directory '" + (file / "sub").string() + "': Not a directory");
    CHECK(slurp(file) == "x");
    check_unchanged(before, ws.out);
  }
  SECTION("a target that is a directory: the files renamed before it are put back") {
    // The last file written (the umbrella header, written after the kernels) cannot be replaced.
    const fs::path blocked = ws.out / "arm2.hpp";
    fs::remove(blocked);
    fs::create_directories(blocked / "inside");
    const Snapshot blocked_before = snapshot(ws.out);
    const Result r = run(gendyn_cmd(args), ws.dir);
    CHECK(r.rc == 3);
    CHECK(r.first_line == "gendyn: error: cannot replace '" + blocked.string() + "': Is a directory");
    check_unchanged(blocked_before, ws.out);
  }
}

// The rename step on its own: every earlier target back as it was, new ones removed.
TEST_CASE("diagnostics: write_files puts back what it replaced when a later rename fails", "[diagnostics]") {
  const fs::path dir = fs::temp_directory_path() / ("gendyn_diag_rollback_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "c.hpp" / "inside");
  spit(dir / "a.hpp", "old a\n");
  const Snapshot before = snapshot(dir);
  CHECK_THROWS_WITH(gendyn::emit::write_files(dir.string(), {{"a.hpp", "new a\n"}, {"b.hpp", "new b\n"}, {"c.hpp", "new c\n"}}),
                    "cannot replace '" + (dir / "c.hpp").string() + "': Is a directory");
  check_unchanged(before, dir);
  fs::remove_all(dir);
}

TEST_CASE("diagnostics: disk full", "[diagnostics]") {
  Workspace ws("disk_full");
  const std::string args = (ws.dir / "good.yaml").string() + " -o " + ws.out.string() + " --namespace other";
  const Snapshot before = snapshot(ws.out);
  // A file-size limit below the largest file and above all others: every other temporary is
  // written completely, then the write of the largest fails with EFBIG.
  std::vector<std::size_t> sizes;
  for (const auto& [name, e] : before) sizes.push_back(e.bytes.size());
  std::sort(sizes.begin(), sizes.end());
  REQUIRE(sizes.size() >= 2);
  const std::size_t limit = sizes[sizes.size() - 2] + 64;  // the new files are a few bytes longer
  REQUIRE(limit < sizes.back());
  SECTION("file-size limit, SIGXFSZ ignored by the caller") {
    const Result r = run("sh -c 'trap \"\" XFSZ; exec prlimit --fsize=" + std::to_string(limit) + " " + gendyn_cmd(args) + "'", ws.dir);
    CHECK(r.rc == 3);
    CHECK_THAT(r.first_line, Catch::StartsWith("gendyn: error: cannot write '" + ws.out.string() + "/") && Catch::EndsWith("': File too large"));
    check_unchanged(before, ws.out);
  }
  SECTION("file-size limit, SIGXFSZ at its default (gendyn ignores it while writing)") {
    const Result r = run("prlimit --fsize=" + std::to_string(limit) + " " + gendyn_cmd(args), ws.dir);
    CHECK(r.rc == 3);
    CHECK_THAT(r.first_line, Catch::StartsWith("gendyn: error: cannot write '" + ws.out.string() + "/") && Catch::EndsWith("': File too large"));
    check_unchanged(before, ws.out);
  }
  SECTION("a full file system (a tiny tmpfs, ENOSPC)") {
    // Needs a mount namespace (root, as in CI). The tmpfs only exists inside it, so the script
    // copies the result back out for the comparison.
    if (!running_as_root() || std::system("unshare --mount true 2>/dev/null") != 0) {
      WARN("cannot create a mount namespace here: the tmpfs case is not run (the file-size limit cases cover the write failure)");
      return;
    }
    std::size_t pages = 0;
    for (const auto& [name, e] : before) pages += (e.bytes.size() + 4095) / 4096;
    const std::size_t size = (pages + pages / 2) * 4096;  // room for the old files and half the new ones
    const fs::path mnt = ws.dir / "mnt", after = ws.dir / "after";
    fs::create_directories(mnt);
    const std::string script = "mount -t tmpfs -o size=" + std::to_string(size) + " tmpfs " + mnt.string() + " && cp -a " +
                               ws.out.string() + "/. " + mnt.string() + "/ && { " + std::string(GENDYN_EXE) + " " +
                               (ws.dir / "good.yaml").string() + " -o " + mnt.string() + " --namespace other; rc=$?; cp -a " +
                               mnt.string() + " " + after.string() + "; umount " + mnt.string() + "; exit $rc; }";
    const Result r = run("unshare --mount sh -c '" + script + "'", ws.dir);
    CHECK(r.rc == 3);
    CHECK_THAT(r.first_line, Catch::StartsWith("gendyn: error: cannot write '" + mnt.string() + "/") && Catch::EndsWith("': No space left on device"));
    REQUIRE(fs::is_directory(after));
    check_unchanged(before, after);
  }
}
