// `--set key.path=value`: the path checked against the key tree, the value parsed as YAML and
// put into the config's YAML tree before validation (docs/config-reference.md).
#include <charconv>
#include <optional>
#include <system_error>

#include "experiments/ConfigInternal.h"

namespace softpath::experiments::config_detail {
namespace {

struct Token {
  std::string key;  // a map key, or
  int index = -1;   // a list index when >= 0
};

std::string tokensToPath(const std::vector<Token>& toks) {
  std::string out;
  for (const auto& t : toks) {
    if (t.index >= 0) {
      out.append("[").append(std::to_string(t.index)).append("]");
    } else {
      if (!out.empty()) out.append(".");
      out.append(t.key);
    }
  }
  return out;
}

// key(.key | [N])*
std::optional<std::vector<Token>> parseKeyPath(const std::string& s) {
  std::vector<Token> toks;
  std::size_t i = 0;
  while (i < s.size()) {
    std::size_t j = i;
    while (j < s.size() && s[j] != '.' && s[j] != '[' && s[j] != ']' &&
           !std::isspace(static_cast<unsigned char>(s[j])))
      ++j;
    if (j == i) return std::nullopt;
    toks.push_back({s.substr(i, j - i), -1});
    i = j;
    while (i < s.size() && s[i] == '[') {
      const std::size_t close = s.find(']', i);
      if (close == std::string::npos || close == i + 1) return std::nullopt;
      const std::string digits = s.substr(i + 1, close - i - 1);
      int idx = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), idx);
      if (ec != std::errc() || end != digits.data() + digits.size() || idx < 0) return std::nullopt;
      toks.push_back({"", idx});
      i = close + 1;
    }
    if (i < s.size()) {
      if (s[i] != '.' || i + 1 == s.size()) return std::nullopt;
      ++i;
    }
  }
  if (toks.empty()) return std::nullopt;
  return toks;
}

// Walks the schema along `toks`. On failure returns the message and, for an unknown key, the
// position of the bad token and the suggested replacement.
struct WalkError {
  std::string message;
  std::size_t token = 0;
  std::optional<std::string> guess;
};

std::optional<WalkError> walkSchema(const std::vector<Token>& toks) {
  const KeySpec* spec = &schema();
  bool in_item = false;  // spec is a list and an index has been given
  std::string walked;
  for (std::size_t i = 0; i < toks.size(); ++i) {
    const Token& t = toks[i];
    const bool value = !spec->list && !spec->section();
    const std::string whole = " (set it as a whole: --set " + walked + "=...)";
    if (t.index >= 0) {
      if (value) return WalkError{"'" + walked + "' is a single value" + whole, i, {}};
      if (!spec->list || in_item) return WalkError{"'" + walked + "' is not a list", i, {}};
      in_item = true;
    } else {
      if (spec->list && !in_item)
        return WalkError{"'" + walked + "' is a list: address an item as " + walked + "[N]", i, {}};
      if (value)
        return WalkError{
            "'" + walked + "' is a single value, it has no key '" + t.key + "'" + whole, i, {}};
      const KeySpec* child = findChild(*spec, t.key);
      if (!child) return WalkError{"unknown key", i, didYouMean(t.key, childNames(*spec))};
      spec = child;
      in_item = false;
    }
    std::vector<Token> prefix(toks.begin(), toks.begin() + static_cast<long>(i) + 1);
    walked = tokensToPath(prefix);
  }
  return std::nullopt;
}

[[noreturn]] void failOverride(const Ctx& ctx, const std::string& text, const std::string& msg) {
  throw InputError(ctx.source + ": --set " + text + ": " + msg);
}

void checkOverridePath(const Ctx& ctx, const std::vector<Token>& toks, const std::string& text) {
  const auto err = walkSchema(toks);
  if (!err) return;
  if (err->message != "unknown key") failOverride(ctx, text, err->message);
  const std::string typed = tokensToPath(toks);
  std::string hint;
  if (err->guess) {
    // Suggest the whole corrected path when the rest of it is valid, else up to the fixed key.
    std::vector<Token> fixed = toks;
    fixed[err->token].key = *err->guess;
    if (!walkSchema(fixed)) {
      hint = " (did you mean '" + tokensToPath(fixed) + "'?)";
    } else {
      fixed.resize(err->token + 1);
      hint = " (did you mean '" + tokensToPath(fixed) + "'?)";
    }
  } else {
    hint = " (see docs/config-reference.md for the keys)";
  }
  failOverride(ctx, text, "unknown key '" + typed + "'" + hint);
}

YAML::Node existingChild(const YAML::Node& map, const std::string& key) {
  // A const lookup of an absent key yields an invalid node that throws on use: return a valid,
  // undefined one instead.
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node child = map[key];
  return child.IsDefined() ? child : YAML::Node(YAML::NodeType::Undefined);
}

// Setting one alternative of an exclusive choice (robot.shape.cylinder.radius, obstacles[1].box)
// drops the others, so that an override can switch the kind without a "has both" error.
void dropAlternatives(YAML::Node& root, const std::vector<Token>& toks) {
  auto drop = [](YAML::Node node, const std::vector<std::string>& keys) {
    if (!node.IsDefined() || !node.IsMap()) return;  // an absent key is an invalid node
    const YAML::Node& lookup = node;  // const access: non-const operator[] would add the key
    for (const auto& k : keys)
      if (lookup[k].IsDefined()) node.remove(k);
  };
  if (toks.size() >= 3 && toks[0].key == "robot" && toks[1].key == "shape") {
    const YAML::Node robot = existingChild(root, "robot");
    if (!robot.IsDefined()) return;
    YAML::Node shape = existingChild(robot, "shape");
    std::vector<std::string> others;
    for (const char* k : {"icosphere", "cylinder", "mesh"})
      if (toks[2].key != k) others.push_back(k);
    drop(shape, others);
  }
  if (toks.size() >= 3 && toks[0].key == "obstacles" && toks[1].index >= 0) {
    const YAML::Node list = existingChild(root, "obstacles");
    if (!list.IsSequence() || static_cast<std::size_t>(toks[1].index) >= list.size()) return;
    YAML::Node item = list[toks[1].index];
    const std::string& kind = toks[2].key;
    if (kind != "mesh" && kind != "sphere" && kind != "box" && kind != "cup") return;
    std::vector<std::string> others;
    for (const char* k : {"mesh", "sphere", "box", "cup"})
      if (kind != k) others.push_back(k);
    if (kind != "mesh") others.insert(others.end(), {"scale", "translate", "rotate_deg"});
    drop(item, others);
  }
}

// Sets toks[i..] below `node` to `value`, creating missing maps on the way. Nodes are taken by
// value: a YAML::Node copy refers to the same tree, whereas assigning one Node variable to
// another would overwrite the referenced node.
void assignPath(const Ctx& ctx, YAML::Node node, const std::vector<Token>& toks, std::size_t i,
                const YAML::Node& value, const std::string& text) {
  const Token& t = toks[i];
  const bool last = i + 1 == toks.size();
  const std::string here =
      tokensToPath(std::vector<Token>(toks.begin(), toks.begin() + static_cast<long>(i)));
  if (t.index < 0) {
    if (node.IsDefined() && !node.IsNull() && !node.IsMap())
      failOverride(ctx, text,
                   "'" + here + "' in the config is " + describe(node) +
                       ", not a map, so it has no key '" + t.key + "'");
    if (last) {
      node[t.key] = value;
      return;
    }
    assignPath(ctx, node[t.key], toks, i + 1, value, text);
    return;
  }
  if (node.IsDefined() && !node.IsNull() && !node.IsSequence())
    failOverride(ctx, text, "'" + here + "' in the config is " + describe(node) + ", not a list");
  const std::size_t size = node.IsSequence() ? node.size() : 0;
  const auto idx = static_cast<std::size_t>(t.index);
  if (idx > size)
    failOverride(ctx, text,
                 "'" + here + "' has " + std::to_string(size) + " items; index " +
                     std::to_string(idx) + " is out of range (" + std::to_string(size) +
                     " appends an item)");
  if (idx == size) {
    if (last) {
      node.push_back(value);
      return;
    }
    YAML::Node item(YAML::NodeType::Map);
    node.push_back(item);
    assignPath(ctx, item, toks, i + 1, value, text);
    return;
  }
  if (last) {
    node[idx] = value;
    return;
  }
  assignPath(ctx, node[idx], toks, i + 1, value, text);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

}  // namespace

void applyOverride(Ctx& ctx, YAML::Node& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    failOverride(ctx, text, "expected key.path=value (e.g. --set simulation.dt=0.001)");
  const std::string key = trim(text.substr(0, eq)), value_text = trim(text.substr(eq + 1));
  const auto toks = parseKeyPath(key);
  if (!toks)
    failOverride(ctx, text,
                 "malformed key path '" + key +
                     "' (expected dotted keys and list indices, e.g. "
                     "obstacles[0].sphere.radius)");
  checkOverridePath(ctx, *toks, text);
  if (value_text.empty()) failOverride(ctx, text, "missing value after '='");
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::ParserException& e) {
    failOverride(ctx, text, "cannot parse the value as YAML: " + e.msg);
  }
  dropAlternatives(root, *toks);
  assignPath(ctx, root, *toks, 0, value, text);
  ctx.overrides.push_back({tokensToPath(*toks), text});
}

}  // namespace softpath::experiments::config_detail
