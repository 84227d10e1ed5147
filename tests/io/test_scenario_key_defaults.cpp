// The key table's default column (io/scenario_keys.cpp, the README's key table) against the
// paper's scenario (engine/scenario.cpp paper_scenario()): every key whose default is a number
// or a vector of numbers must read what the paper scenario holds, in the file's units. A default
// changed in the engine without its text, or a text mistyped, fails here.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "io/scenario_keys.hpp"

using namespace marsadcs;

namespace {

// The numbers a default text starts with: "42828.3" -> {42828.3}; "[0, 1, 0]" -> {0, 1, 0};
// "3796.19 (altitude 400)" -> {3796.19}; "false", "(required)", "absent" -> {}.
std::vector<double> key_default_numbers(std::string_view text) {
  std::string t(text);
  std::vector<double> out;
  const bool vec = !t.empty() && t[0] == '[';
  const char* p = t.c_str() + (vec ? 1 : 0);
  while (true) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) break;
    out.push_back(v);
    p = end;
    while (*p == ' ') ++p;
    if (!vec || *p != ',') break;
    ++p;
  }
  return out;
}

}  // namespace

TEST_CASE("key table: each numeric default text is the paper scenario's value", "[io]") {
  const Scenario paper = paper_scenario();
  int compared = 0;
  for (const ScenarioKey& row : scenario_keys()) {
    if (row.type != KeyType::number && row.type != KeyType::vec3) continue;
    const std::vector<double> given = key_default_numbers(row.default_text);
    if (given.empty()) continue;  // "absent", "(required)", a word
    const std::optional<KeyValue> v = row.get(paper);
    if (!v) continue;              // a key the paper scenario does not set (e.g. lmo.altitude, derived)
    INFO(row.path() << " default '" << row.default_text << "'");
    REQUIRE(v->numbers.size() >= given.size());
    for (std::size_t i = 0; i < given.size(); ++i) {
      // The texts are written to 6 significant digits (3796.19 km, 20424.2 km): half a unit in
      // the 6th digit, relative.
      const double file_value = v->numbers[i] / row.scale;
      CHECK_THAT(file_value, Catch::Matchers::WithinRel(given[i], 5e-6) || Catch::Matchers::WithinAbs(given[i], 1e-12));
    }
    ++compared;
  }
  // The paper's numbers: mu, radius, the orbits, the inertia, the initial state, the gains, the
  // step and the durations at least.
  CHECK(compared >= 15);
}

TEST_CASE("key table: the required keys are the ones a section cannot go without", "[io]") {
  // What the reader asked for by hand before the table knew (a plate's normal and area; the
  // wheels' axes, inertia and limits; the thrusters' couple, arm and isp), and the budgets'
  // sizes without which a budget means nothing (the array's area and efficiency, the battery's
  // capacity; the link's beam, range and rate; the science cone).
  std::set<std::string> required;
  for (const ScenarioKey& row : scenario_keys())
    if (row.required()) required.insert(row.path());
  CHECK(required == std::set<std::string>{"spacecraft.surface.normal", "spacecraft.surface.area", "wheels.axes",
                                          "wheels.inertia", "wheels.max_torque", "wheels.max_speed",
                                          "momentum.thruster_torque", "momentum.arm", "momentum.isp",
                                          "power.array_area", "power.array_efficiency", "power.battery_capacity",
                                          "link.half_angle", "link.max_range", "link.rate", "science.half_angle"});
}
