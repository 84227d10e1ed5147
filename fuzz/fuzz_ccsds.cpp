// libFuzzer target: the CCSDS readers (parse_aem, parse_oem) and the attitude/orbit lookups on
// arbitrary bytes. Bad input must end in InputError; a message that parses must give finite
// attitudes, unit-bounded MRPs, and lookups that never crash, inside and outside its span.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/ccsds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marsadcs;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Aem aem = parse_aem(text, "fuzz.aem");
    for (const AemSegment& seg : aem.segments) {
      for (const AttitudeRecord& r : seg.records)
        if (!r.sigma_BN.allFinite() || r.sigma_BN.norm() > 1.0 + 1e-9) std::abort();
      for (double t : {seg.start, 0.5 * (seg.start + seg.stop), seg.stop, seg.stop + 1.0})
        if (const auto a = aem_attitude_at(aem, t); a && !a->sigma_BN.allFinite()) std::abort();
    }
  } catch (const InputError&) {
  }
  try {
    const Oem oem = parse_oem(text, "fuzz.oem");
    for (const OemSegment& seg : oem.segments) {
      for (const StateRecord& r : seg.records)
        if (!r.r_N.allFinite() || !r.v_N.allFinite()) std::abort();
      for (double t : {seg.start, 0.5 * (seg.start + seg.stop), seg.stop, seg.stop + 1.0})
        (void)oem_position_at(seg, t);  // may be anything finite or nothing; must not crash
    }
  } catch (const InputError&) {
  }
  return 0;
}
