#pragma once
/// A struct written to and read from a TOML table by ONE field list, which the writer and the
/// reader both walk (so no field is written and forgotten by the reader, or the reverse): a
/// tuple of TomlField {key, member}, member a pointer to a data member, or nested(...) for a
/// member of a member. Values: std::string, double, int, long, bool, std::uint64_t (as a decimal string: TOML
/// integers are signed) and, for other types, the overloads to_toml_value / from_toml_value found
/// by argument-dependent lookup beside the type.
///
///   const auto kFields = std::tuple{TomlField{"frames", &RenderInfo::frames},
///                                   TomlField{"width", nested(&RenderInfo::size, &FrameSize::width)}, ...};
///   toml::table t = fields_to_toml(r, kFields);
///   fields_from_toml(t, r, kFields);
///
/// The table's keys come out in key order whatever the list's order (toml::table is ordered).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <tuple>
#include <utility>

#include "engine/types.hpp"

namespace marsadcs {

template <class Member>
struct TomlField {
  const char* key;
  Member member;  // &S::x or nested(&S::x, &X::y): std::invoke(member, s) is the member
};
template <class Member>
TomlField(const char*, Member) -> TomlField<Member>;

inline const std::string& to_toml_value(const std::string& v) { return v; }
inline double to_toml_value(double v) { return v; }
inline std::int64_t to_toml_value(int v) { return v; }
inline std::int64_t to_toml_value(long v) { return v; }
inline bool to_toml_value(bool v) { return v; }
inline std::string to_toml_value(std::uint64_t v) { return std::to_string(v); }

/// The member inner of the member outer (pointers to data members): nested(&S::size, &FrameSize::width).
template <class Outer, class Inner>
constexpr auto nested(Outer outer, Inner inner) {
  return [outer, inner](auto& s) -> auto& { return std::invoke(inner, std::invoke(outer, s)); };
}

/// A node of another type leaves v as it was.
inline void from_toml_value(const toml::node& n, std::string& v) { v = n.value<std::string>().value_or(v); }
inline void from_toml_value(const toml::node& n, double& v) { v = n.value<double>().value_or(v); }
inline void from_toml_value(const toml::node& n, int& v) {
  if (auto x = n.value<std::int64_t>()) v = static_cast<int>(*x);
}
inline void from_toml_value(const toml::node& n, long& v) {
  if (auto x = n.value<std::int64_t>()) v = static_cast<long>(*x);
}
inline void from_toml_value(const toml::node& n, bool& v) { v = n.value<bool>().value_or(v); }
inline void from_toml_value(const toml::node& n, std::uint64_t& v) {
  if (auto x = n.value<std::string>()) try {
      v = std::stoull(*x);
    } catch (const std::exception&) {
    }
}

/// The table of every field of s.
template <class S, class... Fields>
toml::table fields_to_toml(const S& s, const std::tuple<Fields...>& fields) {
  toml::table t;
  std::apply([&](const auto&... f) { (t.insert(f.key, to_toml_value(std::invoke(f.member, s))), ...); }, fields);
  return t;
}

/// Sets every field of s that t holds; missing(key) for each field t lacks (it may throw).
template <class S, class... Fields, class Missing>
void fields_from_toml(const toml::table& t, S& s, const std::tuple<Fields...>& fields, Missing missing) {
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              if (const toml::node* n = t.get(f.key))
                from_toml_value(*n, std::invoke(f.member, s));
              else
                missing(f.key);
            }(),
            ...);
      },
      fields);
}
/// The same, a missing field keeping its value in s.
template <class S, class... Fields>
void fields_from_toml(const toml::table& t, S& s, const std::tuple<Fields...>& fields) {
  fields_from_toml(t, s, fields, [](const char*) {});
}

/// TOML text to a table; InputError "SOURCE:LINE: WHAT..." with toml++'s description when it is
/// not TOML (what: "" or e.g. "TOML syntax error: ").
inline toml::table parse_toml_or_refuse(std::string_view text, const std::string& source, const char* what = "") {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ": " + what + std::string(e.description()));
  }
}

}  // namespace marsadcs
