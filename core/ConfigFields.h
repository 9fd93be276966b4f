#pragma once
// One row per config key of a config section: its name, the member it fills, its bounds, unit
// and doc line. The default is the member's initial value in core/Config.h. The config
// loader's schema, parsing, `--set` paths, JSON/YAML output and the key tables of
// docs/config-reference.md are generated from these rows (experiments/ConfigLoader), and library
// callers check a hand-made section against the same bounds (checkFields). Each section's table
// lives in the layer that owns the section: core (robot, robot.springs, robot.pressure,
// robot.limits, output), geometry (the obstacle kinds, the robot shapes), solvers (volume,
// contact), planning (workspace, roadmap, simulation), experiments (the top level). Sections
// that hold one of several alternatives (an obstacle, robot.shape) are a table per alternative,
// listed once in experiments/ConfigAlternatives.cpp.
#include <climits>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "core/Config.h"
#include "core/EnumNames.h"

namespace softpath::core {

enum class Bound { Any, Positive, NonNegative, OpenUnit };

// A closed choice's member (core/EnumNames.h), read and written as its words.
template <class S>
struct EnumAccess {
  std::function<std::string(const S&)> get;
  std::function<bool(S&, const std::string&)> set;  // false: not one of the words
};

template <class S>
struct Field {
  using Member = std::variant<double S::*, int S::*, bool S::*, std::string S::*,
                              Eigen::Vector3d S::*, EnumAccess<S>>;
  std::string name;
  Member member;
  Bound bound = Bound::Any;                           // numbers
  bool allow_auto = false;                            // numbers: the word auto (kAuto) too
  long long lo = 0, hi = INT_MAX;                     // integers
  std::function<std::vector<std::string>()> choices;  // strings: the accepted names, in order
  std::string unit;       // for the reference: "L", "s", "1/s²", ...; empty: none
  std::string doc;        // the reference's meaning column
  bool required = false;  // the key must be given; no default
  bool file = false;      // strings: a file path, relative to the config's folder; it must exist
};

// A flat section: its dotted path, a one-line doc for its own row, and its keys.
template <class S>
struct FieldTable {
  std::string path;  // e.g. "robot.springs"
  std::string doc;
  std::vector<Field<S>> fields;
  bool required = false;  // the section must be given
};

template <class S>
Field<S> numberField(std::string name, double S::*m, Bound b, std::string unit, std::string doc) {
  return {std::move(name), m, b, false, 0, INT_MAX, {}, std::move(unit), std::move(doc)};
}
template <class S>
Field<S> autoField(std::string name, double S::*m, Bound b, std::string unit, std::string doc) {
  return {std::move(name), m, b, true, 0, INT_MAX, {}, std::move(unit), std::move(doc)};
}
template <class S>
Field<S> integerField(std::string name, int S::*m, long long lo, long long hi, std::string doc) {
  return {std::move(name), m, Bound::Any, false, lo, hi, {}, "", std::move(doc)};
}
template <class S>
Field<S> booleanField(std::string name, bool S::*m, std::string doc) {
  return {std::move(name), m, Bound::Any, false, 0, INT_MAX, {}, "", std::move(doc)};
}
template <class S>
Field<S> choiceField(std::string name, std::string S::*m,
                     std::function<std::vector<std::string>()> choices, std::string doc) {
  return {std::move(name),    m,  Bound::Any,    false, 0, INT_MAX,
          std::move(choices), "", std::move(doc)};
}

// A closed choice: an enum member, its words from core/EnumNames.h.
template <class S, class E>
Field<S> enumField(std::string name, E S::*m, std::string doc) {
  EnumAccess<S> access{[m](const S& s) { return enumWord(s.*m); },
                       [m](S& s, const std::string& word) {
                         const std::optional<E> v = enumFromWord<E>(word);
                         if (v) s.*m = *v;
                         return v.has_value();
                       }};
  return {std::move(name),
          std::move(access),
          Bound::Any,
          false,
          0,
          INT_MAX,
          [] { return enumWordList<E>(); },
          "",
          std::move(doc)};
}

template <class S>
Field<S> vectorField(std::string name, Eigen::Vector3d S::*m, std::string unit, std::string doc) {
  return {std::move(name), m, Bound::Any, false, 0, INT_MAX, {}, std::move(unit), std::move(doc)};
}
template <class S>
Field<S> stringField(std::string name, std::string S::*m, std::string doc) {
  return {std::move(name), m, Bound::Any, false, 0, INT_MAX, {}, "", std::move(doc)};
}
// A mesh file: the loader resolves it against the config's folder and checks that it exists.
template <class S>
Field<S> fileField(std::string name, std::string S::*m, std::string doc) {
  Field<S> f = stringField(std::move(name), m, std::move(doc));
  f.file = true;
  return f;
}
// The same row, for a key that must be given.
template <class S>
Field<S> required(Field<S> f) {
  f.required = true;
  return f;
}

// True when v is within b.
bool withinBound(Bound b, double v);
// The words of a bound: in messages ("a positive number") and in the reference ("number > 0").
struct BoundWords {
  const char* message;
  const char* reference;
};
BoundWords boundWords(Bound b);
std::string boundText(Bound b);  // boundWords(b).message
// "a positive integer", "an integer >= 0", "an integer in lo..hi".
std::string integerText(long long lo, long long hi);

// Checks every number of `section` against its row (finite, within bounds), for a section built
// in code rather than loaded; throws InputError naming `path.key` and the value. Names are left
// to the registries, whose find() names the key and the known names when an implementation is
// created.
template <class S>
void checkFields(const S& section, const FieldTable<S>& table);

// One message per kind of bad value, shared with the loader's wording.
[[noreturn]] void failField(const std::string& key, const std::string& what);

// Throws InputError "key: must be <bound>, got v" unless v is finite and within b (or auto, when
// allowed): the check of one number that checkFields applies to every row.
void checkNumber(const std::string& key, double v, Bound b, bool allow_auto = false);

template <class S>
void checkFields(const S& section, const FieldTable<S>& table) {
  for (const Field<S>& f : table.fields) {
    const std::string key = table.path + "." + f.name;
    if (auto m = std::get_if<double S::*>(&f.member)) {
      checkNumber(key, section.*(*m), f.bound, f.allow_auto);
    } else if (auto mi = std::get_if<int S::*>(&f.member)) {
      const int v = section.*(*mi);
      if (v < f.lo || v > f.hi)
        failField(key, "must be " + integerText(f.lo, f.hi) + ", got " + std::to_string(v));
    }
  }
}

// The tables of core's own sections.
const FieldTable<SpringsConfig>& springsFields();
const FieldTable<MaterialConfig>& materialFields();
const FieldTable<PressureConfig>& pressureFields();
const FieldTable<LimitsConfig>& limitsFields();
const FieldTable<OutputConfig>& outputFields();
// robot's own keys (start, goal, mass); its subsections have tables of their own.
const FieldTable<RobotConfig>& robotFields();

}  // namespace softpath::core
