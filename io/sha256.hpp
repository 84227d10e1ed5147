#pragma once
/// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits: the same text
/// `sha256sum FILE` prints, so a reader can check the scenario file of a report.
#include <string>
#include <string_view>

namespace marsadcs {

std::string sha256_hex(std::string_view bytes);

}  // namespace marsadcs
