// The config loader's messages (file:line or the `--set` that gave a value) and its scalar
// conversions, each with the message that names what was expected.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <system_error>

#include "experiments/ConfigInternal.h"

namespace softpath::experiments::config_detail {
namespace {

bool pathCovers(const std::string& prefix, const std::string& key) {
  if (key.size() < prefix.size() || key.compare(0, prefix.size(), prefix) != 0) return false;
  return key.size() == prefix.size() || key[prefix.size()] == '.' || key[prefix.size()] == '[';
}

std::string expectedText(Bound b) { return core::boundText(b); }
bool within(Bound b, double v) { return core::withinBound(b, v); }

}  // namespace

// ----------------------------------------------------------------------------------- messages
std::string location(const Ctx& ctx, const std::vector<std::string>& keys, const YAML::Node& at) {
  for (auto it = ctx.overrides.rbegin(); it != ctx.overrides.rend(); ++it)
    for (const auto& k : keys)
      if (!k.empty() && pathCovers(it->path, k)) return ctx.source + ": --set " + it->text;
  if (at.IsDefined()) {
    const YAML::Mark m = at.Mark();
    if (!m.is_null()) return ctx.source + ":" + std::to_string(m.line + 1);
  }
  return ctx.source;
}

void failRaw(const Ctx& ctx, const std::string& key, const YAML::Node& at, const std::string& text,
             std::vector<std::string> related) {
  related.insert(related.begin(), key);
  throw InputError(location(ctx, related, at) + ": " + text);
}

void failAt(const Ctx& ctx, const std::string& key, const YAML::Node& at, const std::string& msg,
            std::vector<std::string> related) {
  failRaw(ctx, key, at, key.empty() ? msg : key + ": " + msg, std::move(related));
}

std::string fmt(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

std::string fmt(const Eigen::Vector3d& v) {
  // Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on `"[" + string` inlined here.
  std::string s = "[";
  s.append(fmt(v.x())).append(", ").append(fmt(v.y())).append(", ").append(fmt(v.z())).append("]");
  return s;
}

// --------------------------------------------------------------------------------- scalars
// A YAML scalar as a number; YAML's .nan/.inf spellings are numbers too, so that they are
// reported as "not finite" rather than "not a number".
std::optional<double> parseNumber(const std::string& s) {
  std::string t = s;
  bool negative = false;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    negative = t[0] == '-';
    t.erase(0, 1);
  }
  if (t.empty() || t[0] == '+' || t[0] == '-') return std::nullopt;
  const double inf = std::numeric_limits<double>::infinity();
  if (t == ".inf" || t == ".Inf" || t == ".INF") return negative ? -inf : inf;
  if (t == ".nan" || t == ".NaN" || t == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (end != t.data() + t.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range)
    v = std::strtod(t.c_str(), nullptr);  // inf or ~0
  else if (ec != std::errc())
    return std::nullopt;
  return negative ? -v : v;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing (empty value)";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size()) + " items";
  if (n.IsMap()) return "a map";
  if (parseNumber(n.Scalar())) return n.Scalar();
  return "'" + n.Scalar() + "'";
}

double toNumber(const Ctx& ctx, const YAML::Node& n, const std::string& key, Bound b,
                bool allow_auto, const YAML::Node& loc) {
  const std::string expected = expectedText(b) + (allow_auto ? " or 'auto'" : "");
  if (!n.IsScalar()) failAt(ctx, key, loc, "expected " + expected + ", got " + describe(n));
  const std::string& s = n.Scalar();
  if (allow_auto && s == "auto") return core::kAuto;
  const auto v = parseNumber(s);
  if (!v) failAt(ctx, key, loc, "expected " + expected + ", got " + describe(n));
  if (!std::isfinite(*v))
    failAt(ctx, key, loc,
           "must be a finite number" + std::string(allow_auto ? " or 'auto'" : "") + ", got " + s);
  if (!within(b, *v)) failAt(ctx, key, loc, "must be " + expected + ", got " + s);
  return *v;
}

int toInteger(const Ctx& ctx, const YAML::Node& n, const std::string& key, long long lo,
              long long hi, const YAML::Node& loc) {
  const std::string expected = core::integerText(lo, hi);
  if (!n.IsScalar()) failAt(ctx, key, loc, "expected " + expected + ", got " + describe(n));
  const auto v = parseNumber(n.Scalar());
  if (!v) failAt(ctx, key, loc, "expected " + expected + ", got " + describe(n));
  if (!std::isfinite(*v)) failAt(ctx, key, loc, "must be a finite number, got " + n.Scalar());
  if (*v != std::floor(*v)) failAt(ctx, key, loc, "expected " + expected + ", got " + n.Scalar());
  if (*v < static_cast<double>(lo))
    failAt(ctx, key, loc, "must be " + expected + ", got " + n.Scalar());
  if (*v > static_cast<double>(hi))
    failAt(ctx, key, loc,
           (hi == INT_MAX ? "must be at most " + std::to_string(hi) : "must be " + expected) +
               ", got " + n.Scalar());
  return static_cast<int>(*v);
}

std::string toString(const Ctx& ctx, const YAML::Node& n, const std::string& key,
                     const YAML::Node& loc) {
  if (!n.IsScalar()) failAt(ctx, key, loc, "expected a string, got " + describe(n));
  return n.Scalar();
}

Eigen::Vector3d toVec3(const Ctx& ctx, const YAML::Node& n, const std::string& key,
                       const YAML::Node& loc) {
  if (!n.IsSequence() || n.size() != 3)
    failAt(ctx, key, loc, "expected a list of 3 numbers [x, y, z], got " + describe(n));
  Eigen::Vector3d v;
  int i = 0;
  for (const auto& e : n) {
    v[i] = toNumber(ctx, e, key + "[" + std::to_string(i) + "]", Bound::Any, false, e);
    ++i;
  }
  return v;
}

// A mesh file path: relative paths are relative to the config file, and the file must exist so
// that a typo is caught before any work starts (the mesh itself is loaded elsewhere).
std::string toMeshPath(const Ctx& ctx, const YAML::Node& n, const std::string& key,
                       const YAML::Node& loc) {
  const std::string s = toString(ctx, n, key, loc);
  if (s.empty()) failAt(ctx, key, loc, "expected a mesh file path, got an empty string");
  fs::path p(s);
  const bool relative = p.is_relative();
  if (relative) p = ctx.base_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  const std::string hint = relative
                               ? " (relative paths are resolved against the config file's folder " +
                                     ctx.base_dir.string() + ")"
                               : "";
  if (!fs::exists(st)) failAt(ctx, key, loc, "mesh file not found: " + p.string() + hint);
  if (fs::is_directory(st))
    failAt(ctx, key, loc, "expected a mesh file, got the directory " + p.string());
  return p.string();
}

}  // namespace softpath::experiments::config_detail
