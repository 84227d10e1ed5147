// libFuzzer target: io::parse_trajectory_csv and parse_events_csv on arbitrary bytes. Bad input
// must end in InputError; a trajectory that parses must survive write -> parse unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "io/trajectory_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marsadcs;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parse_events_csv(text, "fuzz_events.csv");
  } catch (const InputError&) {
  }
  std::vector<Sample> samples;
  try {
    samples = parse_trajectory_csv(text, "fuzz.csv");
  } catch (const InputError&) {
    return 0;
  }
  // Round trip: shortest round-trip numbers, so the second text equals the first written one.
  std::ostringstream a, b;
  write_trajectory_csv(a, samples);
  write_trajectory_csv(b, parse_trajectory_csv(a.str(), "roundtrip.csv"));
  if (a.str() != b.str()) std::abort();
  return 0;
}
