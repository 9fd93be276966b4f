#pragma once
// The rows of docs/config-reference.md that a field table (core/ConfigFields.h) gives: internal
// to the loader's reference (ConfigReference.cpp) and its alternatives (ConfigAlternatives.h).
#include <climits>
#include <cstdio>
#include <memory>
#include <string>

#include "experiments/ConfigInternal.h"

namespace softpath::experiments::config_detail {

inline std::string code(const std::string& s) { return "`" + s + "`"; }

inline std::string integerType(long long lo, long long hi) {
  if (hi == INT_MAX && lo == 1) return "integer > 0";
  if (hi == INT_MAX && lo == 0) return "integer ≥ 0";
  return "integer " + std::to_string(lo) + " .. " + std::to_string(hi);
}

// A default as the page writes it: names, numbers and booleans in code spans, a vec3 as
// `[0, 0, 1]`.
inline std::string defaultText(const OrderedJson& v) {
  if (v.is_array()) {
    std::string out;
    for (const auto& x : v) {
      char b[32];
      std::snprintf(b, sizeof b, "%g", x.get<double>());
      out += (out.empty() ? "" : ", ") + std::string(b);
    }
    return code("[" + out + "]");
  }
  return code(v.is_string() ? v.get<std::string>() : v.dump());
}

// The row of a section itself: "| `path` | map | <default> | doc |".
inline std::string sectionRow(const std::string& path, const std::string& type,
                              const std::string& default_text, const std::string& doc) {
  return "| " + code(path) + " | " + type + " | " +
         (default_text.empty() ? "" : default_text + " ") + "| " + doc + " |\n";
}

// One row per key of `t`, after the row of the section itself unless `with_section_row` is false.
template <class S>
std::string tableRows(const core::FieldTable<S>& t, bool with_section_row = true) {
  // The defaults as the loader writes them back (core/Config.h's initial values).
  // On the heap: g++ 12 takes a default-constructed ExperimentConfig on the stack for one with
  // uninitialised strings (-Wmaybe-uninitialized).
  const auto fresh = std::make_unique<const S>();
  const OrderedJson defaults = tableJson(*fresh, t);
  std::string out;
  if (with_section_row) out += sectionRow(t.path, "map", t.required ? "required" : "", t.doc);
  for (const core::Field<S>& f : t.fields) {
    std::string type;
    const std::string unit = f.unit.empty() ? "" : " [" + f.unit + "]";
    if (std::holds_alternative<double S::*>(f.member)) {
      type = core::boundWords(f.bound).reference + unit + (f.allow_auto ? " or `auto`" : "");
    } else if (std::holds_alternative<int S::*>(f.member)) {
      type = integerType(f.lo, f.hi) + unit;
    } else if (std::holds_alternative<bool S::*>(f.member)) {
      type = "boolean";
    } else if (std::holds_alternative<Eigen::Vector3d S::*>(f.member)) {
      type = "vec3" + unit;
    } else if (f.choices) {
      for (const auto& name : f.choices()) type += (type.empty() ? "" : " \\| ") + code(name);
    } else {
      type = f.file ? "path" : "string";
    }
    const std::string given = f.required ? "required"
                              : f.file   ? "–"
                                         : defaultText(defaults[f.name]);
    out += "| " + code(t.path.empty() ? f.name : t.path + "." + f.name) + " | " + type + " | " +
           given + " | " + f.doc + " |\n";
  }
  return out;
}

inline constexpr char kTableHeader[] = "| key | type | default | meaning |\n|---|---|---|---|\n";

}  // namespace softpath::experiments::config_detail
