#pragma once
/// CCSDS attitude and orbit ephemeris messages in KVN form: the Attitude Ephemeris Message (AEM,
/// CCSDS 504.0-B, ADM versions 1.0 and 2.0) and the Orbit Ephemeris Message (OEM, CCSDS 502.0-B,
/// ODM versions 1.0 and 2.0). Written: AEM 2.0 (QUATERNION/ANGVEL of B relative to N, scalar last,
/// rates in SC_BODY_1 [deg/s]) and OEM 2.0 (one segment per craft, km and km/s, CENTER_NAME =
/// MARS); N is named MCI (Mars-centred inertial, z along the Mars pole as the paper's n3).
/// Read: both versions, several segments, COMMENT lines, optional keywords in any order;
/// anything the standard does not allow, or that marsadcs cannot draw, is an InputError
/// "FILE:LINE: what is wrong".
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/scenario.hpp"
#include "engine/simulate.hpp"

namespace marsadcs {

/// An absolute time of a message: whole days since 2000-01-01 and seconds into that day. Times
/// are differenced on a uniform scale of 86400 s days (a leap second inside a UTC message is not
/// counted).
struct CcsdsTime {
  std::int64_t day = 0;
  double second = 0.0;  // [s], 0 <= second < 86401
};

/// Default of [simulation] epoch: the time of t = 0, ISO 8601 in UTC.
inline constexpr const char* kDefaultEpoch = "2000-01-01T12:00:00";

/// "YYYY-MM-DDThh:mm:ss[.f...][Z]" or "YYYY-DDDThh:mm:ss[.f...][Z]"; InputError (no location:
/// the caller adds it) saying what the accepted form is.
CcsdsTime parse_ccsds_time(const std::string& text);
/// b - a [s].
double seconds_between(const CcsdsTime& a, const CcsdsTime& b);
/// epoch + t as "YYYY-MM-DDThh:mm:ss.f..." with the seconds in shortest round-trip form.
std::string format_ccsds_time(const CcsdsTime& epoch, double t);

/// [simulation] epoch as given, or kDefaultEpoch when unset.
std::string scenario_epoch(const Scenario& s);

/// AEM 2.0 of the nanosat's attitude: one segment, a data line per sample.
void write_aem(std::ostream& out, const std::vector<Sample>& samples, const std::string& epoch);
/// OEM 2.0: an LMO nanosat and a GMO mothercraft segment, positions from the samples and
/// velocities from the scenario's circular orbits.
void write_oem(std::ostream& out, const Scenario& s, const std::vector<Sample>& samples,
               const std::string& epoch);

/// One attitude of an AEM, converted to B relative to N.
struct AttitudeRecord {
  double t;                          // [s] since the message's first START_TIME
  Vec3 sigma_BN;                     // short rotation, |sigma| <= 1
  std::optional<Vec3> omega_BN_B;    // [rad/s], when the type carries rates
};

struct AemSegment {
  std::string object_name, object_id, ref_frame_a, ref_frame_b, attitude_type;
  double start = 0.0, stop = 0.0;  // [s] since the message's first START_TIME
  std::vector<AttitudeRecord> records;
};

struct Aem {
  std::string version, time_system;
  CcsdsTime origin;  // the first segment's START_TIME
  std::vector<AemSegment> segments;
};

struct StateRecord {
  double t;  // [s] since the message's first START_TIME
  Vec3 r_N, v_N;  // [km], [km/s]
};

struct OemSegment {
  std::string object_name, object_id, center_name, ref_frame, interpolation;
  int degree = 1;
  double start = 0.0, stop = 0.0;
  std::vector<StateRecord> records;
};

struct Oem {
  std::string version, time_system;
  int time_system_line = 0;  // line of the first TIME_SYSTEM (for messages)
  CcsdsTime origin;
  std::vector<OemSegment> segments;
};

/// Parses an AEM; InputError "SOURCE:LINE: ..." for anything refused (see the header comment).
Aem parse_aem(const std::string& text, const std::string& source);
Aem read_aem(const std::string& path);
Oem parse_oem(const std::string& text, const std::string& source);
Oem read_oem(const std::string& path);

/// Largest AEM or OEM read: the longest run's data lines (kMaxSteps + 1) at 256 bytes each.
inline constexpr std::uint64_t kMaxCcsdsBytes = (kMaxSteps + 2) * 256;
/// Data lines per message: the longest run's samples, and a few more.
inline constexpr std::uint64_t kMaxCcsdsRecords = kMaxSteps + 2;

/// The attitude at t: spherical linear interpolation between the two records of one segment
/// around t (never across segments), the rate interpolated linearly, or the slerp's constant
/// rate when the type has none. Nothing when t lies in no segment's data span.
std::optional<AttitudeRecord> aem_attitude_at(const Aem& aem, double t);

/// Position at t [km] of an OEM segment by its INTERPOLATION (LAGRANGE, HERMITE; LINEAR or
/// absent: linear), from the INTERPOLATION_DEGREE + 1 records nearest t (Hermite: position and
/// velocity of (degree + 1) / 2 records). Nothing outside the segment's data span.
std::optional<Vec3> oem_position_at(const OemSegment& seg, double t);

/// Samples for render and plot from an AEM (and an OEM): at each of times (seconds since the
/// AEM's origin), the attitude (sigma_BN NaN where no segment covers the time: no attitude is
/// drawn), mode none with N as the reference (sigma_BR = sigma_BN, u = 0), the nanosat where the
/// OEM puts it (the segment whose OBJECT_ID or OBJECT_NAME matches the AEM's, else the first),
/// the mothercraft at the other segment; without an OEM, or outside its span, at the scenario's
/// orbit positions at t = 0 (a fixed place). InputError when the OEM's time system differs.
std::vector<Sample> ccsds_samples(const Aem& aem, const Oem* oem, const Scenario& s,
                                  const std::vector<double>& times);

/// The times of every AEM data line, in order.
std::vector<double> aem_record_times(const Aem& aem);

}  // namespace marsadcs
