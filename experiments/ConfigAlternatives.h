#pragma once
// Sections that hold exactly one of several alternatives: an item of `obstacles` (mesh | sphere |
// box | cup) and robot.shape (icosphere | cylinder | mesh). Each alternative is a field table of
// the layer that owns it (geometry/ConfigFields.h); the list of alternatives is written once, in
// ConfigAlternatives.cpp, and the schema, parsing, output and reference rows come from it.
// Internal to the config loader.
#include <functional>
#include <string>
#include <vector>

#include "experiments/ConfigInternal.h"
#include "experiments/ConfigTableRows.h"

namespace softpath::experiments::config_detail {

template <class P>
struct Alternative {
  std::string name;   // the key that selects it
  bool flat = false;  // its keys sit in the section itself rather than in a map under `name`
  std::vector<KeySpec> spec;      // the schema's children of the section that it adds
  std::vector<std::string> keys;  // flat: its keys
  std::function<void(const Section&, P&)> parse;  // sets the kind and reads the keys
  std::function<bool(const P&)> chosen;
  std::function<void(const P&, OrderedJson&)> json;  // adds its keys to the section's JSON
  std::function<std::string()> rows;                 // its rows of the reference
};

template <class P>
struct Alternatives {
  std::string path;          // "obstacles[]", "robot.shape"
  std::string noun;          // "obstacles": "only applies to mesh obstacles"
  std::string default_text;  // the reference's default column for the section
  std::string doc;
  std::vector<Alternative<P>> list;
};

// An alternative whose keys are `table`'s, held in `part(P&)` (a generic lambda, so that it serves
// const and non-const P alike).
template <class P, class S, class Part>
Alternative<P> alternative(std::string name, typename P::Kind kind,
                           const core::FieldTable<S>& table, bool flat, Part part) {
  Alternative<P> a;
  a.name = name;
  a.flat = flat;
  if (flat) {
    a.spec = tableLeaves(table);
    for (const auto& f : table.fields) a.keys.push_back(f.name);
  } else {
    a.spec = {tableSpec(table)};
  }
  a.parse = [name, kind, flat, &table, part](const Section& s, P& p) {
    p.kind = kind;
    parseFields(flat ? s : s.sub(name), part(p), table);
  };
  a.chosen = [kind](const P& p) { return p.kind == kind; };
  a.json = [name, flat, &table, part](const P& p, OrderedJson& into) {
    const OrderedJson j = tableJson(part(p), table);
    if (!flat) {
      into[name] = j;
      return;
    }
    for (const auto& [k, v] : j.items()) into[k] = v;
  };
  a.rows = [flat, &table] { return tableRows(table, !flat); };
  return a;
}

const Alternatives<core::ObstacleConfig>& obstacleAlternatives();
// obstacles[].motion, beside the obstacle's alternative (geometry/ConfigFields.h's tables).
KeySpec motionSpec();
OrderedJson motionJson(const core::MotionConfig& m);
std::string motionRows();
const Alternatives<core::RobotShapeConfig>& shapeAlternatives();

// The schema's children of a section with alternatives.
template <class P>
std::vector<KeySpec> alternativesSpec(const Alternatives<P>& alts) {
  std::vector<KeySpec> out;
  for (const auto& a : alts.list) out.insert(out.end(), a.spec.begin(), a.spec.end());
  return out;
}

// Reads the one alternative `s` holds into `p`; names the section when it holds none or two, and
// a flat alternative's other keys when another alternative is chosen.
template <class P>
void parseAlternative(const Section& s, const Alternatives<P>& alts, P& p) {
  std::vector<std::string> names;
  for (const auto& a : alts.list) names.push_back(a.name);
  const std::string kind = s.oneOf(names);
  for (const auto& a : alts.list) {
    if (!a.flat || a.name == kind) continue;
    for (const auto& k : a.keys)
      if (k != a.name && s.has(k))
        failAt(s.ctx(), s.path(k), s.where(k),
               "only applies to " + a.name + " " + alts.noun + ", this is a " + kind);
  }
  for (const auto& a : alts.list)
    if (a.name == kind) a.parse(s, p);
}

template <class P>
OrderedJson alternativeJson(const Alternatives<P>& alts, const P& p) {
  OrderedJson j = OrderedJson::object();
  for (const auto& a : alts.list)
    if (a.chosen(p)) a.json(p, j);
  return j;
}

template <class P>
std::string alternativeRows(const Alternatives<P>& alts) {
  std::string out = sectionRow(alts.path, "map", alts.default_text, alts.doc);
  for (const auto& a : alts.list) out += a.rows();
  return out;
}

}  // namespace softpath::experiments::config_detail
