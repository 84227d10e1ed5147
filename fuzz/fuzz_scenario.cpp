// libFuzzer target: io::parse_scenario on arbitrary bytes. Bad input must end in InputError
// (never a crash, hang, other exception or sanitizer report); a scenario that parses must
// survive scenario_to_toml -> parse_scenario unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "io/scenario_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marsadcs;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Scenario s;
  try {
    s = parse_scenario(text, "fuzz.toml");
  } catch (const InputError&) {
    return 0;
  }
  // Round trip: what we accepted we can write and read back identically.
  const std::string again = scenario_to_toml(s);
  const Scenario t = parse_scenario(again, "roundtrip.toml");
  if (scenario_to_toml(t) != again) std::abort();
  return 0;
}
