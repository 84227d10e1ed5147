// CCSDS AEM and OEM (KVN): writers, readers with their checks, and interpolation.
#include "io/ccsds.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "engine/mrp.hpp"
#include "engine/orbit.hpp"
#include "engine/units.hpp"
#include "process/files.hpp"
#include "io/run_folder.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"

namespace marsadcs {

namespace {

// Largest body rate an AEM data line may give [deg/s].
constexpr double kMaxAemRateDegS = 1e6;

// Days from 2000-01-01 to the civil date (proleptic Gregorian; H. Hinnant's algorithm).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = unsigned(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + std::int64_t(doe) - 719468 - 10957;
}

void civil_from_days(std::int64_t z, std::int64_t& y, unsigned& m, unsigned& d) {
  z += 719468 + 10957;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = unsigned(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = std::int64_t(yoe) + era * 400 + (m <= 2);
}

bool leap_year(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// Reads exactly n digits at text[pos]; false otherwise.
bool digits(const std::string& text, std::size_t& pos, int n, int& out) {
  if (pos + std::size_t(n) > text.size()) return false;
  out = 0;
  for (int k = 0; k < n; ++k) {
    const char c = text[pos + std::size_t(k)];
    if (c < '0' || c > '9') return false;
    out = out * 10 + (c - '0');
  }
  pos += std::size_t(n);
  return true;
}

std::string number_text(double v) {
  std::string t = format_double(v + 0.0);
  for (char& c : t)
    if (c == 'e') c = 'E';
  return t;
}

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> fields(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> out;
  for (std::string w; is >> w;) out.push_back(w);
  return out;
}

// Quaternion (scalar last) of [BN] from sigma_BN: q = (2 sigma, 1 - s^2) / (1 + s^2).
Eigen::Vector4d quaternion_of(const Vec3& sigma) {
  const double s2 = sigma.squaredNorm();
  Eigen::Vector4d q;
  q << 2.0 * sigma / (1.0 + s2), (1.0 - s2) / (1.0 + s2);
  return q;
}

// sigma_BN of a unit quaternion (scalar last): the short rotation.
Vec3 sigma_of(Eigen::Vector4d q) {
  if (q[3] < 0) q = -q;
  return q.head<3>() / (1.0 + q[3]);
}

// ---------------------------------------------------------------------------------- writing

const char* const kFrameN = "MCI";          // N: Mars-centred inertial (see the README)
const char* const kFrameB = "SC_BODY_1";    // B

void write_header(std::ostream& out, const char* version_key) {
  out << version_key << " = 2.0\n"
      << "COMMENT written by marsadcs: attitude and orbits of the Savidge Mars nanosatellite mission\n"
      << "CREATION_DATE = " << utc_now_iso().substr(0, 19) << "\n"
      << "ORIGINATOR = MARSADCS\n";
}

// The metadata lines shared by both messages' segments, up to and including TIME_SYSTEM.
void write_segment_times(std::ostream& out, const CcsdsTime& e, const std::vector<Sample>& samples) {
  out << "TIME_SYSTEM = UTC\n"
      << "START_TIME = " << format_ccsds_time(e, samples.front().t) << "\n"
      << "STOP_TIME = " << format_ccsds_time(e, samples.back().t) << "\n";
}

void check_times_read_back(const CcsdsTime& e, const std::vector<Sample>& samples);

}  // namespace

CcsdsTime parse_ccsds_time(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return InputError("time " + quoted_excerpt(text) + " " + why +
                      "; expected ISO 8601 YYYY-MM-DDThh:mm:ss[.fff] or YYYY-DDDThh:mm:ss[.fff] (UTC)");
  };
  std::size_t p = 0;
  int y = 0, mo = 0, d = 0, doy = 0, h = 0, mi = 0, s = 0;
  if (!digits(text, p, 4, y) || p >= text.size() || text[p++] != '-') throw bad("has no year");
  CcsdsTime t;
  std::size_t q = p;
  int probe = 0;
  if (digits(text, q, 3, probe) && q < text.size() && text[q] == 'T') {  // day of year
    doy = probe;
    p = q;
    if (doy < 1 || doy > (leap_year(y) ? 366 : 365)) throw bad("has no such day of the year");
    t.day = days_from_civil(y, 1, 1) + doy - 1;
  } else {
    if (!digits(text, p, 2, mo) || p >= text.size() || text[p++] != '-' || !digits(text, p, 2, d))
      throw bad("has no date");
    static const int kDays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (mo < 1 || mo > 12 || d < 1 || d > kDays[mo - 1] || (mo == 2 && d == 29 && !leap_year(y)))
      throw bad("has no such date");
    t.day = days_from_civil(y, unsigned(mo), unsigned(d));
  }
  if (p >= text.size() || text[p++] != 'T' || !digits(text, p, 2, h) || p >= text.size() || text[p++] != ':' ||
      !digits(text, p, 2, mi) || p >= text.size() || text[p++] != ':' || !digits(text, p, 2, s))
    throw bad("has no time of day");
  if (h > 23 || mi > 59 || s > 60) throw bad("has no such time of day");
  double frac = 0.0;
  if (p < text.size() && text[p] == '.') {
    const std::size_t b = p;
    ++p;
    while (p < text.size() && text[p] >= '0' && text[p] <= '9') ++p;
    if (p == b + 1) throw bad("has a '.' without digits");
    frac = std::strtod(text.substr(b, p - b).c_str(), nullptr);
  }
  if (p < text.size() && text[p] == 'Z') ++p;
  if (p != text.size()) throw bad("has extra characters");
  t.second = h * 3600.0 + mi * 60.0 + s + frac;
  return t;
}

double seconds_between(const CcsdsTime& a, const CcsdsTime& b) {
  return double(b.day - a.day) * 86400.0 + (b.second - a.second);
}

std::string format_ccsds_time(const CcsdsTime& epoch, double t) {
  double sec = epoch.second + t;
  const double days = std::floor(sec / 86400.0);
  sec -= days * 86400.0;
  if (sec >= 86400.0) sec = std::nextafter(86400.0, 0.0);  // rounding at the day's end
  std::int64_t y = 0;
  unsigned m = 0, d = 0;
  civil_from_days(epoch.day + std::int64_t(days), y, m, d);
  const int h = int(sec / 3600.0);
  sec -= h * 3600.0;
  const int mi = int(sec / 60.0);
  sec -= mi * 60.0;  // exact: whole minutes are subtracted from a double of at most 86400
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, sec, std::chars_format::fixed);
  std::string s(buf, r.ptr);
  if (sec < 10.0) s = "0" + s;
  if (s.find('.') == std::string::npos) s += ".0";
  char head[48];
  std::snprintf(head, sizeof head, "%04lld-%02u-%02uT%02d:%02d:", static_cast<long long>(y), m, d, h, mi);
  return head + s;
}

namespace {

// Write only what reads back: every sample's time, as written, must parse (four-digit years:
// 0000 .. 9999) and come out later than the one before (the readers refuse a data line not
// later than the previous one). InputError naming the sample otherwise, before anything is written.
void check_times_read_back(const CcsdsTime& e, const std::vector<Sample>& samples) {
  const auto read_back = [&](double t) {
    // Beyond 1e12 s (31 700 years) no epoch keeps the year within four digits; the day count
    // of format_ccsds_time stays far from overflow.
    const std::string text = std::abs(t) < 1e12 ? format_ccsds_time(e, t) : "";
    try {
      return parse_ccsds_time(text);
    } catch (const InputError&) {
      throw InputError("the sample at t = " + number_text(t) + " s would be written as a time" +
                       (text.empty() ? std::string() : " " + quoted_excerpt(text, 40)) +
                       " outside the years 0000 .. 9999 a CCSDS message can hold; give an earlier epoch "
                       "(--epoch or [simulation] epoch) or a shorter trajectory");
    }
  };
  const CcsdsTime origin = read_back(samples.front().t);
  double previous = -1.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double t = seconds_between(origin, read_back(samples[i].t));
    if (i > 0 && !(t > previous))
      throw InputError("the samples at t = " + number_text(samples[i - 1].t) + " s and t = " + number_text(samples[i].t) +
                       " s would be written as the same time " + format_ccsds_time(e, samples[i].t) +
                       " (a CCSDS time from this epoch resolves about " +
                       number_text(std::nextafter(e.second + samples[i].t, 1e300) - (e.second + samples[i].t)) +
                       " s here); resample the trajectory with samples further apart");
    previous = t;
  }
}

}  // namespace

std::string scenario_epoch(const Scenario& s) { return s.epoch ? *s.epoch : std::string(kDefaultEpoch); }

void write_aem(std::ostream& out, const std::vector<Sample>& samples, const std::string& epoch) {
  if (samples.empty()) throw InputError("the trajectory has no samples");
  const CcsdsTime e = parse_ccsds_time(epoch);
  check_times_read_back(e, samples);
  write_header(out, "CCSDS_AEM_VERS");
  out << "\nMETA_START\n"
      << "COMMENT attitude of the nanosat body frame B relative to N (MCI); quaternion scalar last,\n"
      << "COMMENT q = (2 sigma_BN, 1 - |sigma_BN|^2) / (1 + |sigma_BN|^2); angular velocity omega_BN in B [deg/s]\n"
      << "OBJECT_NAME = LMO nanosat\nOBJECT_ID = MARSADCS-LMO\nCENTER_NAME = MARS\n"
      << "REF_FRAME_A = " << kFrameN << "\nREF_FRAME_B = " << kFrameB << "\n";
  write_segment_times(out, e, samples);
  out << "ATTITUDE_TYPE = QUATERNION/ANGVEL\nANGVEL_FRAME = " << kFrameB << "\nMETA_STOP\n\nDATA_START\n";
  for (const Sample& x : samples) {
    const Eigen::Vector4d q = quaternion_of(x.sigma_BN);
    out << format_ccsds_time(e, x.t);
    for (int k = 0; k < 4; ++k) out << ' ' << number_text(q[k]);
    for (int k = 0; k < 3; ++k) out << ' ' << number_text(x.omega_BN_B[k] * kRadToDeg);
    out << '\n';
  }
  out << "DATA_STOP\n";
}

void write_oem(std::ostream& out, const Scenario& s, const std::vector<Sample>& samples, const std::string& epoch) {
  if (samples.empty()) throw InputError("the trajectory has no samples");
  const CcsdsTime e = parse_ccsds_time(epoch);
  check_times_read_back(e, samples);
  write_header(out, "CCSDS_OEM_VERS");
  const Orbit lmo(s.lmo, s.mu), gmo(s.gmo, s.mu);
  struct Craft {
    const char *name, *id;
    const Orbit* orbit;
    Vec3 Sample::*r;
  };
  for (const Craft& c : {Craft{"LMO nanosat", "MARSADCS-LMO", &lmo, &Sample::r_LMO_N},
                         Craft{"GMO mothercraft", "MARSADCS-GMO", &gmo, &Sample::r_GMO_N}}) {
    out << "\nMETA_START\n"
        << "COMMENT positions from the trajectory, velocities of the circular orbit [km, km/s]\n"
        << "OBJECT_NAME = " << c.name << "\nOBJECT_ID = " << c.id << "\nCENTER_NAME = MARS\nREF_FRAME = " << kFrameN
        << "\n";
    write_segment_times(out, e, samples);
    out << "INTERPOLATION = HERMITE\nINTERPOLATION_DEGREE = 7\nMETA_STOP\n";
    for (const Sample& x : samples) {
      const Vec3 r = x.*(c.r), v = c.orbit->at(x.t).v_N;
      out << format_ccsds_time(e, x.t);
      for (int k = 0; k < 3; ++k) out << ' ' << number_text(r[k]);
      for (int k = 0; k < 3; ++k) out << ' ' << number_text(v[k]);
      out << '\n';
    }
  }
}

// ---------------------------------------------------------------------------------- reading

namespace {

struct KeyValue {
  std::string value;
  int line = 0;
};

// The lines of a KVN message, read top-down and one at a time from the text (never all split up
// front: a message of short lines would take many times its size); blank lines are skipped.
class Kvn {
 public:
  Kvn(const std::string& text, std::string source) : source_(std::move(source)), all_(text) { advance(); }

  // Every message quotes file content somewhere (a keyword's value, a field): the whole line goes
  // through excerpt, so a byte outside printable ASCII shows as \xHH and an escape sequence of
  // the file never reaches the terminal (the messages' own text is printable ASCII).
  [[noreturn]] void fail(int line, const std::string& msg) const {
    const std::string text = source_ + ":" + std::to_string(line) + ": " + msg;
    throw InputError(excerpt(text, text.size()));
  }
  bool done() const { return !has_line_; }
  const std::string& text() const { return current_; }
  int line() const { return done() ? line_no_ : current_no_; }
  void next() { advance(); }
  bool is_comment() const { return !done() && (text() == "COMMENT" || starts_with(text(), "COMMENT ")); }
  void skip_comments() {
    while (is_comment()) next();
  }
  // The current line as KEY = VALUE.
  std::pair<std::string, std::string> key_value() const {
    const auto eq = text().find('=');
    if (eq == std::string::npos) fail(line(), "expected KEYWORD = VALUE, got " + quoted_excerpt(text()));
    return {trim(text().substr(0, eq)), trim(text().substr(eq + 1))};
  }
  void expect(const std::string& word) {
    skip_comments();
    if (done()) fail(line(), "the message ends where " + word + " is expected");
    if (text() != word) fail(line(), "expected " + word + ", got " + quoted_excerpt(text()));
    next();
  }
  // KEY = VALUE lines until one of the stop words (not consumed) or the end; every key must be
  // in allowed and appear once.
  std::map<std::string, KeyValue> block(const std::vector<std::string>& allowed, const std::vector<std::string>& stops,
                                        const std::string& where) {
    std::map<std::string, KeyValue> out;
    for (skip_comments(); !done(); skip_comments()) {
      if (std::find(stops.begin(), stops.end(), text()) != stops.end()) break;
      const auto [k, v] = key_value();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        fail(line(), "unknown " + where + " keyword " + quoted_excerpt(k) + did_you_mean(k, allowed));
      if (out.count(k)) fail(line(), k + " given twice (first on line " + std::to_string(out[k].line) + ")");
      if (v.empty()) fail(line(), k + " has no value");
      out[k] = {v, line()};
      next();
    }
    return out;
  }
  // META_START, the metadata keywords (each in allowed, the mandatory ones present), META_STOP;
  // line is set to the first metadata line.
  std::map<std::string, KeyValue> metadata(const std::vector<std::string>& allowed,
                                           const std::vector<std::string>& mandatory, const std::string& where,
                                           int& line) {
    expect("META_START");
    line = this->line();
    auto kv = block(allowed, {"META_STOP"}, where);
    expect("META_STOP");
    require(kv, mandatory, line, "the segment's metadata");
    return kv;
  }
  // Before the first segment: refuses a message that has none.
  void expect_segment(const std::string& what) {
    skip_comments();
    if (done()) fail(line(), "the " + what + " has no segment (META_START ... META_STOP and data lines)");
  }
  void require(const std::map<std::string, KeyValue>& kv, const std::vector<std::string>& keys, int line,
               const std::string& where) const {
    for (const auto& k : keys)
      if (!kv.count(k)) fail(line, "mandatory keyword " + k + " missing in " + where);
  }
  double number(const std::string& text, int line, const std::string& what) const {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    // strtod also reads hexadecimal floats, which KVN does not allow.
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || text.find_first_of("xX") != std::string::npos)
      fail(line, what + ": " + quoted_excerpt(text) + " is not a finite decimal number");
    return v;
  }
  CcsdsTime time(const std::string& text, int line, const std::string& what) const {
    try {
      return parse_ccsds_time(text);
    } catch (const InputError& e) {
      fail(line, what + ": " + e.what());
    }
  }
  const std::string& source() const { return source_; }

 private:
  // To the next non-blank line (trimmed), or to the end.
  void advance() {
    has_line_ = false;
    while (pos_ < all_.size()) {
      const std::size_t nl = all_.find('\n', pos_);
      const std::size_t end = nl == std::string_view::npos ? all_.size() : nl;
      std::string_view l = all_.substr(pos_, end - pos_);
      pos_ = nl == std::string_view::npos ? all_.size() : nl + 1;
      ++line_no_;
      const auto b = l.find_first_not_of(" \t\r");
      if (b == std::string_view::npos) continue;
      l = l.substr(b, l.find_last_not_of(" \t\r") - b + 1);
      current_.assign(l);
      current_no_ = line_no_;
      has_line_ = true;
      return;
    }
  }

  std::string source_;
  std::string_view all_;  // the whole message (the caller's text outlives this reader)
  std::size_t pos_ = 0;   // start of the next unread line
  int line_no_ = 0;       // lines read so far (at the end: the message's last line)
  std::string current_;
  int current_no_ = 0;
  bool has_line_ = false;
};

const std::vector<std::string> kTimeSystems = {"GMST", "GPS", "MET", "MRT", "SCLK", "TAI", "TCB",
                                               "TDB",  "TCG", "TT",  "UT1", "UTC"};

// The version line "KEY = 1.0|2.0"; returns the version.
std::string read_version(Kvn& in, const std::string& key) {
  in.skip_comments();
  if (in.done()) in.fail(in.line(), "empty message; expected " + key + " = 2.0 on the first line");
  const auto [k, v] = in.key_value();
  if (k != key) in.fail(in.line(), "expected " + key + " on the first line, got '" + k + "'");
  if (v != "1.0" && v != "2.0") in.fail(in.line(), key + " = " + v + ": only versions 1.0 and 2.0 are read");
  in.next();
  return v;
}

// The segment times and time system shared by AEM and OEM metadata; times relative to *origin
// (set by the first segment).
struct SegmentTimes {
  double start, stop;
};
SegmentTimes segment_times(const Kvn& in, const std::map<std::string, KeyValue>& kv, std::string& time_system,
                           std::optional<CcsdsTime>& origin) {
  const KeyValue& ts = kv.at("TIME_SYSTEM");
  if (std::find(kTimeSystems.begin(), kTimeSystems.end(), ts.value) == kTimeSystems.end())
    in.fail(ts.line, "TIME_SYSTEM = " + ts.value + " is not a CCSDS time system" + did_you_mean(ts.value, kTimeSystems));
  if (!time_system.empty() && ts.value != time_system)
    in.fail(ts.line, "TIME_SYSTEM = " + ts.value + " mixed with " + time_system +
                         " of an earlier segment; give every segment the same time system");
  time_system = ts.value;
  const CcsdsTime start = in.time(kv.at("START_TIME").value, kv.at("START_TIME").line, "START_TIME");
  const CcsdsTime stop = in.time(kv.at("STOP_TIME").value, kv.at("STOP_TIME").line, "STOP_TIME");
  if (!origin) origin = start;
  const SegmentTimes t{seconds_between(*origin, start), seconds_between(*origin, stop)};
  if (t.stop < t.start) in.fail(kv.at("STOP_TIME").line, "STOP_TIME is before START_TIME");
  return t;
}

// The epoch of a data line relative to origin, checked against the segment and the previous line.
// A segment's first epoch may equal the previous segment's last (a shared boundary).
double data_epoch(const Kvn& in, const std::string& text, const CcsdsTime& origin, const SegmentTimes& seg,
                  std::optional<double> previous, bool first_in_segment) {
  const double t = seconds_between(origin, in.time(text, in.line(), "epoch"));
  if (t < seg.start || t > seg.stop)
    in.fail(in.line(), "epoch " + quoted_excerpt(text) + " lies outside the segment's START_TIME .. STOP_TIME");
  if (previous && (first_in_segment ? t < *previous : !(t > *previous)))
    in.fail(in.line(), "epoch " + quoted_excerpt(text) + " does not increase (times must increase through the message)");
  return t;
}

bool body_frame(const std::string& name) { return starts_with(name, "SC_BODY"); }

// The data lines a message may hold: memory stays near the file's size (a record is 64 bytes, a
// data line at least 30), and no run of marsadcs writes more.
[[noreturn]] void too_many_records(const Kvn& in, const char* what) {
  in.fail(in.line(), std::string("more than ") + std::to_string(kMaxCcsdsRecords) + " data lines; not an " + what +
                         " marsadcs can use (its longest run has " + std::to_string(kMaxSteps + 1) + " samples)");
}

}  // namespace

Aem parse_aem(const std::string& text, const std::string& source) {
  Kvn in(text, source);
  std::uint64_t records = 0;
  Aem aem;
  aem.version = read_version(in, "CCSDS_AEM_VERS");
  const bool v1 = aem.version == "1.0";
  const std::vector<std::string> header_keys =
      v1 ? std::vector<std::string>{"CREATION_DATE", "ORIGINATOR"}
         : std::vector<std::string>{"CLASSIFICATION", "CREATION_DATE", "ORIGINATOR", "MESSAGE_ID"};
  const int header_line = in.line();
  const auto header = in.block(header_keys, {"META_START"}, "AEM header");
  in.require(header, {"CREATION_DATE", "ORIGINATOR"}, header_line, "the AEM header");
  const std::vector<std::string> meta_keys =
      v1 ? std::vector<std::string>{"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME_A", "REF_FRAME_B",
                                    "ATTITUDE_DIR", "TIME_SYSTEM", "START_TIME", "USEABLE_START_TIME",
                                    "USEABLE_STOP_TIME", "STOP_TIME", "ATTITUDE_TYPE", "QUATERNION_TYPE",
                                    "EULER_ROT_SEQ", "RATE_FRAME", "INTERPOLATION_METHOD", "INTERPOLATION_DEGREE"}
         : std::vector<std::string>{"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME_A", "REF_FRAME_B",
                                    "TIME_SYSTEM", "START_TIME", "USEABLE_START_TIME", "USEABLE_STOP_TIME",
                                    "STOP_TIME", "ATTITUDE_TYPE", "EULER_ROT_SEQ", "ANGVEL_FRAME",
                                    "INTERPOLATION_METHOD", "INTERPOLATION_DEGREE"};
  const std::vector<std::string> types = v1 ? std::vector<std::string>{"QUATERNION", "QUATERNION/DERIVATIVE", "QUATERNION/RATE"}
                                            : std::vector<std::string>{"QUATERNION", "QUATERNION/DERIVATIVE", "QUATERNION/ANGVEL"};
  std::vector<std::string> mandatory = {"OBJECT_NAME", "OBJECT_ID", "REF_FRAME_A", "REF_FRAME_B",
                                        "TIME_SYSTEM", "START_TIME", "STOP_TIME", "ATTITUDE_TYPE"};
  if (v1) mandatory.push_back("ATTITUDE_DIR");
  std::optional<CcsdsTime> origin;
  std::optional<double> previous;
  in.expect_segment("AEM");
  while (!in.done()) {
    int meta_line = 0;
    auto kv = in.metadata(meta_keys, mandatory, "AEM " + aem.version + " metadata", meta_line);
    AemSegment seg;
    seg.object_name = kv["OBJECT_NAME"].value;
    seg.object_id = kv["OBJECT_ID"].value;
    seg.ref_frame_a = kv["REF_FRAME_A"].value;
    seg.ref_frame_b = kv["REF_FRAME_B"].value;
    seg.attitude_type = kv["ATTITUDE_TYPE"].value;
    const int type_line = kv["ATTITUDE_TYPE"].line;
    if (std::find(types.begin(), types.end(), seg.attitude_type) == types.end())
      in.fail(type_line, "ATTITUDE_TYPE = " + seg.attitude_type + " is not read by marsadcs (AEM " + aem.version +
                             " quaternion types only: " + types[0] + ", " + types[1] + ", " + types[2] +
                             "); convert the attitude to quaternions");
    // Which frame is the body: the quaternion must turn the inertial frame into the body frame.
    const bool a_body = body_frame(seg.ref_frame_a), b_body = body_frame(seg.ref_frame_b);
    if (a_body == b_body)
      in.fail(kv["REF_FRAME_A"].line, "REF_FRAME_A = " + seg.ref_frame_a + ", REF_FRAME_B = " + seg.ref_frame_b +
                                          ": exactly one must be a spacecraft body frame SC_BODY_n");
    bool from_a = true;  // the rotation is from REF_FRAME_A to REF_FRAME_B (ADM 2.0)
    if (v1) {
      const KeyValue& dir = kv["ATTITUDE_DIR"];
      if (dir.value != "A2B" && dir.value != "B2A") in.fail(dir.line, "ATTITUDE_DIR = " + dir.value + ": allowed A2B, B2A");
      from_a = dir.value == "A2B";
    }
    const bool inverse = from_a == a_body;  // the file's quaternion turns the body into the inertial frame
    bool scalar_first = false;
    if (v1) {
      if (!kv.count("QUATERNION_TYPE")) in.fail(meta_line, "mandatory keyword QUATERNION_TYPE missing (AEM 1.0 quaternion types)");
      const KeyValue& qt = kv["QUATERNION_TYPE"];
      if (qt.value != "FIRST" && qt.value != "LAST") in.fail(qt.line, "QUATERNION_TYPE = " + qt.value + ": allowed FIRST, LAST");
      scalar_first = qt.value == "FIRST";
    }
    const bool rates = seg.attitude_type == "QUATERNION/RATE" || seg.attitude_type == "QUATERNION/ANGVEL";
    const bool derivative = seg.attitude_type == "QUATERNION/DERIVATIVE";
    bool rate_in_body = true;
    if (rates) {
      const std::string key = v1 ? "RATE_FRAME" : "ANGVEL_FRAME";
      if (!kv.count(key)) in.fail(meta_line, "mandatory keyword " + key + " missing (ATTITUDE_TYPE = " + seg.attitude_type + ")");
      std::string frame = kv[key].value;
      if (v1) {
        if (frame != "REF_FRAME_A" && frame != "REF_FRAME_B")
          in.fail(kv[key].line, "RATE_FRAME = " + frame + ": allowed REF_FRAME_A, REF_FRAME_B");
        frame = frame == "REF_FRAME_A" ? seg.ref_frame_a : seg.ref_frame_b;
      } else if (frame != seg.ref_frame_a && frame != seg.ref_frame_b) {
        in.fail(kv[key].line, "ANGVEL_FRAME = " + frame + " is neither REF_FRAME_A nor REF_FRAME_B");
      }
      rate_in_body = body_frame(frame);
    }
    const SegmentTimes st = segment_times(in, kv, aem.time_system, origin);
    seg.start = st.start;
    seg.stop = st.stop;
    in.expect("DATA_START");
    const std::size_t n_fields = derivative ? 9 : rates ? 8 : 5;
    for (in.skip_comments(); !in.done() && in.text() != "DATA_STOP"; in.next()) {
      const auto f = fields(in.text());
      if (f.size() != n_fields)
        in.fail(in.line(), "ATTITUDE_TYPE = " + seg.attitude_type + " needs " + std::to_string(n_fields) +
                               " fields (epoch, 4 quaternion components" +
                               (derivative ? ", 4 derivatives" : rates ? ", 3 rates" : "") + "), got " +
                               std::to_string(f.size()));
      const double t = data_epoch(in, f[0], *origin, st, previous, seg.records.empty());
      previous = t;
      double v[8];
      for (std::size_t k = 1; k < n_fields; ++k) v[k - 1] = in.number(f[k], in.line(), "field " + std::to_string(k + 1));
      const auto quat = [&](const double* p) {  // scalar last
        Eigen::Vector4d q = scalar_first ? Eigen::Vector4d(p[1], p[2], p[3], p[0]) : Eigen::Vector4d(p[0], p[1], p[2], p[3]);
        if (inverse) q.head<3>() = -q.head<3>();
        return q;
      };
      Eigen::Vector4d q = quat(v);
      // A quaternion of norm 1 +- 1e-3 is normalised: 4 printed digits keep it within 2e-4.
      const double norm = q.norm();
      if (std::abs(norm - 1.0) > 1e-3)
        in.fail(in.line(), "quaternion of norm " + number_text(norm) + " (must be 1 within 1e-3)");
      q /= norm;
      AttitudeRecord rec{t, sigma_of(q), std::nullopt};
      if (rates) {
        Vec3 w(v[4], v[5], v[6]);
        w /= kRadToDeg;
        if (inverse) w = -w;  // the file's rate is of the inertial frame relative to the body
        rec.omega_BN_B = rate_in_body ? w : Vec3(mrp_to_dcm(rec.sigma_BN) * w);
      } else if (derivative) {
        const Eigen::Vector4d dq = quat(v + 4) / norm;
        // omega_BN_B = 2 [B(beta)]^T beta_dot with beta = (q4, q1, q2, q3) (Schaub & Junkins 3.105).
        const double b0 = q[3], b1 = q[0], b2 = q[1], b3 = q[2];
        const double d0 = dq[3], d1 = dq[0], d2 = dq[1], d3 = dq[2];
        rec.omega_BN_B = 2.0 * Vec3(-b1 * d0 + b0 * d1 + b3 * d2 - b2 * d3, -b2 * d0 - b3 * d1 + b0 * d2 + b1 * d3,
                                    -b3 * d0 + b2 * d1 - b1 * d2 + b0 * d3);
      }
      // A rate beyond any craft's (1e6 deg/s is 2800 turns a second) is a broken file, and
      // squares of a rate near 1e308 overflow to inf and NaN in the HUD and the plots.
      const double rate_deg_s = rates ? Vec3(v[4], v[5], v[6]).cwiseAbs().maxCoeff()  // as the file gives it
                                      : rec.omega_BN_B ? rec.omega_BN_B->cwiseAbs().maxCoeff() * kRadToDeg : 0.0;
      if (!(rate_deg_s <= kMaxAemRateDegS))
        in.fail(in.line(), std::string(rates ? "angular velocity" : "quaternion derivative") + " gives a rate of " +
                               number_text(rate_deg_s) + " deg/s, beyond " + number_text(kMaxAemRateDegS) + " deg/s");
      if (++records > kMaxCcsdsRecords) too_many_records(in, "AEM");
      seg.records.push_back(rec);
    }
    if (in.done()) in.fail(in.line(), "the message ends inside DATA_START ... DATA_STOP; add DATA_STOP");
    if (seg.records.empty()) in.fail(in.line(), "segment without data lines");
    in.next();  // DATA_STOP
    in.skip_comments();
    aem.segments.push_back(std::move(seg));
  }
  aem.origin = *origin;
  return aem;
}

Oem parse_oem(const std::string& text, const std::string& source) {
  Kvn in(text, source);
  std::uint64_t records = 0;
  Oem oem;
  oem.version = read_version(in, "CCSDS_OEM_VERS");
  const int header_line = in.line();
  const auto header = in.block({"CREATION_DATE", "ORIGINATOR"}, {"META_START"}, "OEM header");
  in.require(header, {"CREATION_DATE", "ORIGINATOR"}, header_line, "the OEM header");
  const std::vector<std::string> meta_keys = {"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME",
                                              "REF_FRAME_EPOCH", "TIME_SYSTEM", "START_TIME", "USEABLE_START_TIME",
                                              "USEABLE_STOP_TIME", "STOP_TIME", "INTERPOLATION",
                                              "INTERPOLATION_DEGREE"};
  std::optional<CcsdsTime> origin;
  std::map<std::pair<std::string, std::string>, double> last_state;  // (OBJECT_ID, OBJECT_NAME) -> t
  in.expect_segment("OEM");
  while (!in.done()) {
    int meta_line = 0;
    auto kv = in.metadata(meta_keys,
                          {"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "TIME_SYSTEM", "START_TIME", "STOP_TIME"},
                          "OEM " + oem.version + " metadata", meta_line);
    OemSegment seg;
    seg.object_name = kv["OBJECT_NAME"].value;
    seg.object_id = kv["OBJECT_ID"].value;
    seg.center_name = kv["CENTER_NAME"].value;
    seg.ref_frame = kv["REF_FRAME"].value;
    seg.interpolation = kv.count("INTERPOLATION") ? kv["INTERPOLATION"].value : "LINEAR";
    if (seg.interpolation != "LINEAR" && seg.interpolation != "LAGRANGE" && seg.interpolation != "HERMITE")
      in.fail(kv["INTERPOLATION"].line, "INTERPOLATION = " + seg.interpolation + ": allowed HERMITE, LAGRANGE, LINEAR");
    // The positions are about Mars in its inertial frame (the craft's and the GMO's): a message
    // centred on another body would be read as Mars-centred without a word.
    if (seg.center_name != "MARS")
      in.fail(kv["CENTER_NAME"].line, "CENTER_NAME = " + quoted_excerpt(seg.center_name) +
                                          ": marsadcs reads Mars-centred orbits only (CENTER_NAME = MARS)");
    seg.degree = seg.interpolation == "LINEAR" ? 1 : 5;
    if (kv.count("INTERPOLATION_DEGREE")) {
      // Digits only (the standard's integer): "5.0", "1e1" or "+5" are not a degree.
      const KeyValue& deg = kv["INTERPOLATION_DEGREE"];
      const bool digits = !deg.value.empty() && deg.value.size() <= 2 &&
                          std::all_of(deg.value.begin(), deg.value.end(), [](char c) { return c >= '0' && c <= '9'; });
      const int d = digits ? std::stoi(deg.value) : 0;
      if (d < 1 || d > 32)
        in.fail(deg.line, "INTERPOLATION_DEGREE = " + quoted_excerpt(deg.value) + ": must be a whole number in 1..32");
      if (seg.interpolation == "LINEAR" && d != 1)
        in.fail(deg.line, "INTERPOLATION_DEGREE = " + deg.value + " with LINEAR interpolation (" +
                              (kv.count("INTERPOLATION") ? "given" : "the default") +
                              "): linear interpolation has degree 1; give 1, or INTERPOLATION = LAGRANGE or HERMITE");
      seg.degree = d;
    }
    const SegmentTimes st = segment_times(in, kv, oem.time_system, origin);
    if (!oem.time_system_line) oem.time_system_line = kv["TIME_SYSTEM"].line;
    seg.start = st.start;
    seg.stop = st.stop;
    // Each object's states increase in time; the objects' segments may cover the same span.
    const auto last = last_state.find({seg.object_id, seg.object_name});
    std::optional<double> previous;
    if (last != last_state.end()) previous = last->second;
    for (in.skip_comments(); !in.done() && in.text() != "META_START"; in.next()) {
      if (in.text() == "COVARIANCE_START") {
        while (!in.done() && in.text() != "COVARIANCE_STOP") in.next();
        if (in.done()) in.fail(in.line(), "COVARIANCE_START without COVARIANCE_STOP");
        continue;
      }
      if (in.is_comment()) in.fail(in.line(), "COMMENT lines may only open the data section");
      const auto f = fields(in.text());
      if (f.size() != 7 && f.size() != 10)
        in.fail(in.line(), "an OEM data line has 7 fields (epoch, X Y Z [km], X_DOT Y_DOT Z_DOT [km/s]) or 10 "
                           "(with accelerations), got " + std::to_string(f.size()));
      const double t = data_epoch(in, f[0], *origin, st, previous, seg.records.empty());
      previous = t;
      double v[6];
      for (int k = 0; k < 6; ++k) v[k] = in.number(f[std::size_t(k) + 1], in.line(), "field " + std::to_string(k + 2));
      // The scenario's own bound on an orbit radius, and no speed of light or more.
      if (const double r = Vec3(v[0], v[1], v[2]).stableNorm(); !(r <= kMaxOrbitRadius))
        in.fail(in.line(), "position of " + number_text(r) + " km from Mars; an OEM state marsadcs reads lies within "
                           "1e7 km of Mars (the scenario's largest orbit radius)");
      if (const double sp = Vec3(v[3], v[4], v[5]).stableNorm(); !(sp < 299792.458))
        in.fail(in.line(), "velocity of " + number_text(sp) + " km/s, not below the speed of light");
      if (++records > kMaxCcsdsRecords) too_many_records(in, "OEM");
      seg.records.push_back({t, Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5])});
    }
    if (seg.records.empty()) in.fail(in.line(), "segment without data lines");
    last_state[{seg.object_id, seg.object_name}] = seg.records.back().t;
    oem.segments.push_back(std::move(seg));
  }
  oem.origin = *origin;
  return oem;
}

Aem read_aem(const std::string& path) { return parse_aem(read_file(path, "AEM", kMaxCcsdsBytes), path); }
Oem read_oem(const std::string& path) { return parse_oem(read_file(path, "OEM", kMaxCcsdsBytes), path); }

// ---------------------------------------------------------------------------------- interpolation

std::optional<AttitudeRecord> aem_attitude_at(const Aem& aem, double t) {
  // Segments follow each other in time (a segment may start at the previous one's last epoch):
  // the first whose last record is not before t is the only one that can hold t, found by
  // bisection (a message of many one-line segments stays fast).
  const auto first = std::lower_bound(aem.segments.begin(), aem.segments.end(), t,
                                      [](const AemSegment& seg, double v) { return seg.records.back().t < v; });
  if (first == aem.segments.end() || t < first->records.front().t) return std::nullopt;
  const auto& r = first->records;
  const auto it = std::lower_bound(r.begin(), r.end(), t, [](const AttitudeRecord& a, double v) { return a.t < v; });
  if (it->t == t) {
    AttitudeRecord out = *it;
    if (!out.omega_BN_B && r.size() > 1) {  // the slerp's rate of the interval that starts here (or ends)
      const std::size_t k = std::size_t(it - r.begin());
      const std::size_t a = k + 1 < r.size() ? k : k - 1;
      const Mat3 turn = mrp_to_dcm(r[a + 1].sigma_BN) * mrp_to_dcm(r[a].sigma_BN).transpose();
      const Vec3 s = dcm_to_mrp(turn);
      out.omega_BN_B = s.norm() > 0 ? Vec3(s.normalized() * 4.0 * std::atan(s.norm()) / (r[a + 1].t - r[a].t)) : Vec3::Zero();
    }
    if (!out.omega_BN_B) out.omega_BN_B = Vec3::Zero();
    return out;
  }
  const AttitudeRecord& p = *(it - 1);
  const AttitudeRecord& q = *it;
  const double u = (t - p.t) / (q.t - p.t);
  // Slerp of [BN]: the relative turn [B1 B0] = [B1 N][B0 N]^T about its fixed axis e by u phi.
  const Mat3 dcm0 = mrp_to_dcm(p.sigma_BN);
  const Vec3 s = dcm_to_mrp(mrp_to_dcm(q.sigma_BN) * dcm0.transpose());
  const double phi = 4.0 * std::atan(s.norm());
  const Vec3 e = s.norm() > 0 ? Vec3(s.normalized()) : Vec3::UnitX();
  const Vec3 s_u = e * std::tan(u * phi / 4.0);
  AttitudeRecord out{t, mrp_short(dcm_to_mrp(mrp_to_dcm(s_u) * dcm0)), std::nullopt};
  out.omega_BN_B = p.omega_BN_B && q.omega_BN_B ? Vec3((1 - u) * *p.omega_BN_B + u * *q.omega_BN_B)
                                                : Vec3(e * phi / (q.t - p.t));
  return out;
}

std::optional<Vec3> oem_position_at(const OemSegment& seg, double t) {
  const auto& r = seg.records;
  if (r.empty() || t < r.front().t || t > r.back().t) return std::nullopt;
  if (r.size() == 1) return r.front().r_N;
  const bool hermite = seg.interpolation == "HERMITE";
  const std::size_t want = std::max<std::size_t>(2, hermite ? std::size_t(seg.degree + 1) / 2 : std::size_t(seg.degree) + 1);
  const std::size_t n = std::min(want, r.size());
  const std::size_t k = std::size_t(std::lower_bound(r.begin(), r.end(), t, [](const StateRecord& a, double v) { return a.t < v; }) - r.begin());
  // The n records nearest t: centred on the interval around t, shifted to stay inside.
  std::size_t first = k >= n / 2 ? k - n / 2 : 0;
  first = std::min(first, r.size() - n);
  if (!hermite) {  // Lagrange (linear for n = 2)
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = first; i < first + n; ++i) {
      double w = 1.0;
      for (std::size_t j = first; j < first + n; ++j)
        if (j != i) w *= (t - r[j].t) / (r[i].t - r[j].t);
      sum += w * r[i].r_N;
    }
    return sum;
  }
  // Hermite through positions and velocities: Newton divided differences on doubled nodes.
  const std::size_t m = 2 * n;
  std::vector<double> z(m);
  std::vector<Vec3> dd(m);
  for (std::size_t i = 0; i < n; ++i) {
    z[2 * i] = z[2 * i + 1] = r[first + i].t;
    dd[2 * i] = dd[2 * i + 1] = r[first + i].r_N;
  }
  std::vector<Vec3> coef{dd[0]};
  for (std::size_t level = 1; level < m; ++level) {
    for (std::size_t i = m - 1; i >= level; --i) {
      if (z[i] == z[i - level]) dd[i] = r[first + i / 2].v_N;  // only at level 1
      else dd[i] = (dd[i] - dd[i - 1]) / (z[i] - z[i - level]);
    }
    coef.push_back(dd[level]);
  }
  Vec3 sum = coef[m - 1];
  for (std::size_t i = m - 1; i-- > 0;) sum = coef[i] + (t - z[i]) * sum;
  return sum;
}

std::vector<double> aem_record_times(const Aem& aem) {
  std::vector<double> out;
  for (const AemSegment& seg : aem.segments)
    for (const AttitudeRecord& r : seg.records)
      if (out.empty() || r.t > out.back()) out.push_back(r.t);
  return out;
}

std::vector<Sample> ccsds_samples(const Aem& aem, const Oem* oem, const Scenario& s, const std::vector<double>& times) {
  const OemSegment* lmo = nullptr;
  const OemSegment* gmo = nullptr;
  double offset = 0.0;  // OEM time of the AEM's origin
  if (oem) {
    if (oem->time_system != aem.time_system)
      throw InputError(std::to_string(oem->time_system_line) + ": the OEM's TIME_SYSTEM " + oem->time_system + " differs from the AEM's " + aem.time_system +
                       "; give both messages in one time system");
    offset = seconds_between(oem->origin, aem.origin);
    const AemSegment& a = aem.segments.front();
    for (const OemSegment& o : oem->segments)
      if (!lmo && (o.object_id == a.object_id || o.object_name == a.object_name)) lmo = &o;
    if (!lmo) lmo = &oem->segments.front();
    for (const OemSegment& o : oem->segments)
      if (!gmo && o.object_id != lmo->object_id) gmo = &o;
  }
  const Vec3 lmo_fixed = Orbit(s.lmo, s.mu).r_N(0.0), gmo_fixed = Orbit(s.gmo, s.mu).r_N(0.0);
  // Each object's segments, in message order. The parser keeps an object's states increasing
  // through the message (a segment may start at the previous one's last epoch), so the first
  // segment whose last state is not before t is the first that can hold t: found by bisection
  // (a message of many one-line segments stays fast).
  const auto segments_of = [&](const OemSegment* seg) {
    std::vector<const OemSegment*> list;
    if (seg)
      for (const OemSegment& o : oem->segments)
        if (o.object_id == seg->object_id && o.object_name == seg->object_name) list.push_back(&o);
    return list;
  };
  const std::vector<const OemSegment*> lmo_segments = segments_of(lmo), gmo_segments = segments_of(gmo);
  const auto where = [&](const std::vector<const OemSegment*>& segs, double t, const Vec3& fixed) {
    const double u = t + offset;
    const auto it = std::lower_bound(segs.begin(), segs.end(), u,
                                     [](const OemSegment* o, double v) { return o->records.back().t < v; });
    if (it != segs.end())
      if (auto r = oem_position_at(**it, u)) return *r;
    return fixed;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Sample> out;
  out.reserve(times.size());
  for (double t : times) {
    Sample x{};
    x.t = t;
    x.mode = Mode::none;
    const auto att = aem_attitude_at(aem, t);
    x.sigma_BN = att ? att->sigma_BN : Vec3::Constant(nan);
    x.omega_BN_B = att ? *att->omega_BN_B : Vec3::Constant(nan);
    x.sigma_BR = x.sigma_BN;
    x.omega_BR_B = x.omega_BN_B;
    x.u_B = Vec3::Zero();
    x.r_LMO_N = where(lmo_segments, t, lmo_fixed);
    x.r_GMO_N = where(gmo_segments, t, gmo_fixed);
    out.push_back(x);
  }
  return out;
}

}  // namespace marsadcs
