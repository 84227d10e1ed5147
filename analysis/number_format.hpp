#pragma once
/// Numbers written for a reader of the report: one formatter for every value on the page and in
/// the verification table, so no value prints as "inf", "-0.00" or a 300-digit fixed number.
#include <string>

namespace marsadcs {

/// Relative precision every finite number keeps through reader_number: parsing the text back
/// gives a value within this fraction of x (3 significant digits at least, see below).
inline constexpr double kReaderNumberPrecision = 5e-3;

/// x for a reader:
///   NaN or +-inf          -> "not finite";
///   0 (either sign)       -> "0" with `decimals` decimals ("0.00"), never "-0.00";
///   |x| >= 1e6 or < 1e-3  -> scientific with 4 significant digits ("1.234e+07", "-5.000e-310");
///   otherwise             -> fixed with `decimals` decimals, more when needed to show 3
///                            significant digits (0.0123 with 2 decimals -> "0.0123").
/// The text is at most reader_number_max_chars(decimals) characters long.
std::string reader_number(double x, int decimals);

/// Length bound of reader_number(x, decimals) for every double x (decimals in 0..12).
constexpr int reader_number_max_chars(int decimals) {
  // fixed: sign, 7 integer digits (999999.5 rounds to 1000000), point, decimals (>= 5 shown
  // below 1); scientific: "-1.234e-308" = 11.
  return 9 + (decimals > 5 ? decimals : 5);
}

}  // namespace marsadcs
