// The exact final-stage operation counts of every shipped model and option set: a pass regression
// fails here instead of showing up later as a slower kernel, and an improvement fails too until
// it is recorded with GENDYN_UPDATE_PINS=1 (tests/op_count_pins.txt is the record).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <fstream>
#include <map>
#include <sstream>

#include "gendyn/driver.hpp"
#include "gendyn/model/load.hpp"
#include "support/kernel_table.hpp"

using namespace gendyn;

namespace {

struct Config {
  std::string label;  // model/configuration
  std::string model;
  bool inertial = false, friction = true;
};

std::vector<Config> configs() {
  std::vector<Config> c;
  for (const auto& t : gendyn_test::every_model()) c.push_back({t.name, t.name});
  // The configurations of the published comparison (issue goals): numeric geometry, no friction,
  // all ten inertial parameters per link symbolic; and the UR3-class arm fully specialised.
  c.push_back({"ur3/inertial", "ur3", true, false});
  c.push_back({"puma3_simplified/inertial", "puma3_simplified", true, false});
  c.push_back({"ur3/numeric", "ur3", false, false});
  return c;
}

std::string key(const std::string& label, const std::string& kernel) { return label + " " + kernel; }

// The "final" counts of every kernel in a `gendyn --report=json` file, in order.
std::vector<std::pair<std::string, passes::OpCount>> final_counts(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  std::vector<std::pair<std::string, passes::OpCount>> out;
  std::regex kernel_re(R"re("(\w+)": \{\s*"(raw|lowered|final|fold)")re");
  std::regex final_re(R"re("final": \{"add": (\d+), "mul": (\d+), "div": (\d+), "sin": (\d+), "cos": (\d+), "sqrt": (\d+), "other": (\d+)(?:,\s*"paired": (\d+), "shuffles": (\d+))?\})re");
  auto begin = std::sregex_iterator(text.begin(), text.end(), kernel_re);
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    std::smatch f;
    std::string rest = text.substr(static_cast<std::size_t>(it->position()));
    REQUIRE(std::regex_search(rest, f, final_re));
    passes::OpCount c;
    c.add = std::stol(f[1]); c.mul = std::stol(f[2]); c.div = std::stol(f[3]); c.sin = std::stol(f[4]);
    c.cos = std::stol(f[5]); c.sqrt = std::stol(f[6]); c.other = std::stol(f[7]);
    if (f[8].matched) {
      c.paired = std::stol(f[8]);
      c.shuffles = std::stol(f[9]);
    }
    out.push_back({(*it)[1], c});
  }
  return out;
}

}  // namespace

TEST_CASE("final operation counts equal their pins exactly", "[passes][counts]") {
  const std::string path = GENDYN_SOURCE_DIR "/tests/op_count_pins.txt";
  std::map<std::string, passes::OpCount> pins;
  {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      std::string label, kernel;
      passes::OpCount c;
      ss >> label >> kernel >> c.add >> c.mul >> c.div >> c.sin >> c.cos >> c.sqrt >> c.other >> c.paired >> c.shuffles;
      pins[key(label, kernel)] = c;
    }
  }
  std::ostringstream fresh;
  fresh << "# config kernel add mul div sin cos sqrt other paired shuffles  (final stage; written by GENDYN_UPDATE_PINS=1)\n";
  for (const Config& cfg : configs()) {
    // Through the CLI, as users run it (one derivation per process: see the emitter test).
    std::string out = (std::filesystem::temp_directory_path() / "gendyn_pins.json").string();
    std::string cmd = std::string(GENDYN_EXE) + " " GENDYN_MODELS_DIR "/" + cfg.model + ".yaml --no-write --report=json" +
                      (cfg.inertial ? " --symbolic=inertial" : "") + (cfg.friction ? "" : " --no-friction") + " > " + out;
    REQUIRE(std::system(cmd.c_str()) == 0);
    for (const auto& k : final_counts(out)) {
      const passes::OpCount& c = k.second;
      fresh << cfg.label << " " << k.first << " " << c.add << " " << c.mul << " " << c.div << " " << c.sin << " " << c.cos
            << " " << c.sqrt << " " << c.other << " " << c.paired << " " << c.shuffles << "\n";
      INFO(cfg.label << " " << k.first);
      auto it = pins.find(key(cfg.label, k.first));
      if (it == pins.end()) {
        FAIL_CHECK("no pin for " << cfg.label << " " << k.first << " (run with GENDYN_UPDATE_PINS=1)");
        continue;
      }
      const passes::OpCount& p = it->second;
      // Exact: a count above its pin is a regression in a pass; one below is an improvement
      // that must be recorded (GENDYN_UPDATE_PINS=1), so that the pin stays a tight ratchet.
      if (!(c == p)) {
        const bool better = passes::cost(c) <= passes::cost(p) && c.sin + c.cos <= p.sin + p.cos && c.sqrt <= p.sqrt;
        FAIL_CHECK((better ? "cheaper than its pin (record it with GENDYN_UPDATE_PINS=1): " : "costlier than its pin (a regression): ")
                   << "add/mul/div/sin+cos/sqrt/other/paired/shuffles " << c.add << "/" << c.mul << "/" << c.div << "/" << c.sin + c.cos
                   << "/" << c.sqrt << "/" << c.other << "/" << c.paired << "/" << c.shuffles << " against " << p.add << "/" << p.mul
                   << "/" << p.div << "/" << p.sin + p.cos << "/" << p.sqrt << "/" << p.other << "/" << p.paired << "/" << p.shuffles);
      }
    }
  }
  if (std::getenv("GENDYN_UPDATE_PINS")) std::ofstream(path) << fresh.str();
}
