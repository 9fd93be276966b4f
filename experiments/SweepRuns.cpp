// The runs of a sweep, made one at a time from the sweep file's lists (Sweep.h, docs/sweeps.md).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <utility>

#include "experiments/Sweep.h"

namespace softpath::experiments {
namespace {

std::uint64_t saturatingProduct(std::uint64_t a, std::uint64_t b) {
  if (a == 0 || b == 0) return 0;
  return a > (kMaxSweepRuns + 1) / b ? kMaxSweepRuns + 1 : std::min(a * b, kMaxSweepRuns + 1);
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a: stable across builds and machines
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hashHex(const std::string& s) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(s)));
  return buf;
}

bool isFilenameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ||
         c == '=' || c == '+';
}

std::string sanitize(const std::string& s) {
  std::string out = s;
  for (auto& c : out)
    if (!isFilenameChar(c)) c = '_';
  return out;
}

// Directory names stay well below the usual 255-byte limit, with room for the run's own files.
constexpr std::size_t kMaxIdLength = 160;

// The readable id: the raw id made filesystem-safe, cut and hashed if it is too long.
std::string readableId(const std::string& raw) {
  const std::string id = sanitize(raw);
  if (id.size() <= kMaxIdLength) return id;
  return id.substr(0, kMaxIdLength - 19) + "__" + hashHex(raw);
}

// The id of a run whose readable id another run shares.
std::string hashedId(const std::string& raw) {
  const std::string s = sanitize(raw);
  return s.substr(0, std::min(s.size(), kMaxIdLength - 19)) + "__" + hashHex(raw);
}

}  // namespace

SweepRuns::SweepRuns(std::vector<Base> bases, std::vector<Block> blocks,
                     std::vector<std::string> columns, std::vector<std::string> fixed)
    : bases_(std::move(bases)),
      blocks_(std::move(blocks)),
      columns_(std::move(columns)),
      fixed_(std::move(fixed)) {
  for (const Block& block : blocks_) {
    std::uint64_t n = 1;
    for (const auto& [key, values] : block) n = saturatingProduct(n, values.size());
    block_sizes_.push_back(n);
    per_base_ = std::min<std::uint64_t>(per_base_ + n, kMaxSweepRuns + 1);
  }
  total_ = saturatingProduct(bases_.size(), per_base_);
}

SweepRuns::Located SweepRuns::locate(std::uint64_t combination) const {
  Located at;
  at.base = static_cast<std::size_t>(combination / per_base_);
  std::uint64_t rest = combination % per_base_;
  while (rest >= block_sizes_[at.block]) rest -= block_sizes_[at.block++];
  const Block& block = blocks_[at.block];
  // The odometer's digits: the last key varies fastest.
  std::vector<std::size_t> digit(block.size(), 0);
  for (std::size_t k = block.size(); k-- > 0;) {
    digit[k] = static_cast<std::size_t>(rest % block[k].second.size());
    rest /= block[k].second.size();
  }
  for (const std::string& column : columns_)
    for (std::size_t k = 0; k < block.size(); ++k)
      if (block[k].first == column) at.combination.emplace_back(column, block[k].second[digit[k]]);
  return at;
}

std::string SweepRuns::rawId(const Located& at) const {
  std::string raw = bases_[at.base].stem;
  for (const auto& [key, value] : at.combination) raw += "__" + key + "=" + value;
  return raw;
}

void SweepRuns::keepOnly(const std::function<bool(const Combination&)>& keep) {
  std::vector<std::uint64_t> kept;
  bool every = true;
  for (std::uint64_t c = 0; c < total_; ++c) {
    if (keep(locate(c).combination)) {
      kept.push_back(c);
    } else {
      every = false;
    }
  }
  all_ = every;
  kept_ = every ? std::vector<std::uint64_t>{} : std::move(kept);
}

std::string SweepRuns::assignIds() {
  hashed_.clear();
  // Equal texts have equal hashes: sort the runs by the hash of their raw and readable ids, and
  // compare the texts only where hashes meet, so that no run's text is held for the others.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> raw, readable;  // (hash, combination)
  for (std::size_t i = 0; i < size(); ++i) {
    const std::uint64_t c = combinationOf(i);
    const std::string id = rawId(locate(c));
    raw.emplace_back(fnv1a(id), c);
    readable.emplace_back(fnv1a(readableId(id)), c);
  }
  std::sort(raw.begin(), raw.end());
  for (std::size_t i = 0; i + 1 < raw.size(); ++i)
    if (raw[i].first == raw[i + 1].first) {
      const std::string a = rawId(locate(raw[i].second));
      if (a == rawId(locate(raw[i + 1].second))) return a;
    }
  std::sort(readable.begin(), readable.end());
  for (std::size_t i = 0; i < readable.size();) {
    std::size_t j = i + 1;
    while (j < readable.size() && readable[j].first == readable[i].first) ++j;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = a + 1; b < j; ++b) {
        const std::uint64_t ca = readable[a].second, cb = readable[b].second;
        if (readableId(rawId(locate(ca))) != readableId(rawId(locate(cb)))) continue;
        hashed_.push_back(ca);
        hashed_.push_back(cb);
      }
    i = j;
  }
  std::sort(hashed_.begin(), hashed_.end());
  hashed_.erase(std::unique(hashed_.begin(), hashed_.end()), hashed_.end());
  return "";
}

SweepRun SweepRuns::operator[](std::size_t i) const {
  const std::uint64_t c = combinationOf(i);
  const Located at = locate(c);
  SweepRun run;
  run.base = bases_[at.base].written;
  run.base_path = bases_[at.base].abs;
  run.parameters = at.combination;
  run.overrides = fixed_;
  for (const auto& [key, value] : at.combination) run.overrides.push_back(key + "=" + value);
  const std::string raw = rawId(at);
  run.id = std::binary_search(hashed_.begin(), hashed_.end(), c) ? hashedId(raw) : readableId(raw);
  return run;
}

}  // namespace softpath::experiments
