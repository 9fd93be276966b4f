#include "experiments/YamlLimits.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <vector>

#include "core/Error.h"
#include "core/InputLimits.h"

namespace softpath::experiments {

namespace {

// Counts the nodes of each document as it would be with every alias expanded, bottom-up: an
// anchor's size is the nodes emitted between its start and end, aliases inside counted at their
// own anchors' sizes. Depth is the number of open collections.
class ExpansionCounter final : public YAML::EventHandler {
 public:
  explicit ExpansionCounter(std::string source) : source_(std::move(source)) {}
  void OnDocumentStart(const YAML::Mark& m) override {
    // yaml-cpp starts every next document at the same place after a stray ',' (ConfigLoader.cpp):
    // stop there and leave the message to the loader.
    stuck_ = documents_++ > 0 && m.pos == last_start_;
    last_start_ = m.pos;
    sizes_.clear();
    total_ = 0;
  }
  bool goOn() const { return !stuck_ && documents_ <= 1000; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { leaf(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    const auto it = sizes_.find(a);
    add(m, it == sizes_.end() ? 1 : it->second);
  }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                const std::string&) override {
    leaf(m, a);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                       YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                  YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnMapEnd() override { close(); }

 private:
  void add(const YAML::Mark& m, std::uint64_t n) {
    total_ += n;
    if (total_ > kMaxYamlNodes)
      throw core::InputError(source_ + ":" + std::to_string(m.line + 1) +
                             ": the YAML expands to more than " + std::to_string(kMaxYamlNodes) +
                             " nodes with its aliases (*name) expanded, the limit; " +
                             "a config needs a few hundred");
  }
  void leaf(const YAML::Mark& m, YAML::anchor_t a) {
    add(m, 1);
    if (a) sizes_[a] = 1;
  }
  void open(const YAML::Mark& m, YAML::anchor_t a) {
    if (static_cast<int>(open_.size()) >= kMaxYamlDepth)
      throw core::InputError(source_ + ":" + std::to_string(m.line + 1) +
                             ": YAML nested deeper than the limit of " +
                             std::to_string(kMaxYamlDepth) + " levels");
    add(m, 1);
    open_.push_back({a, total_});
  }
  void close() {
    if (open_.empty()) return;
    const Open o = open_.back();
    open_.pop_back();
    if (o.anchor) sizes_[o.anchor] = total_ - o.start + 1;
  }
  struct Open {
    YAML::anchor_t anchor;
    std::uint64_t start;  // total_ just after the collection's own node
  };
  std::string source_;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, std::uint64_t> sizes_;
  std::uint64_t total_ = 0;
  int documents_ = 0, last_start_ = -1;
  bool stuck_ = false;
};

}  // namespace

void checkYamlText(const std::string& source, const std::string& text) {
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    const std::size_t bol = text.rfind('\n', nul);
    const std::size_t column = nul - (bol == std::string::npos ? 0 : bol + 1) + 1;
    throw core::InputError(source + ":" + std::to_string(line) + ": a NUL byte (\\0) at column " +
                           std::to_string(column) +
                           "; a config is text (a binary file, or a file cut off?)");
  }
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    ExpansionCounter counter(source);
    while (counter.goOn() && parser.HandleNextDocument(counter)) {}
  } catch (const YAML::Exception&) {
    // Malformed YAML is reported, with its line, by the loader that reads it next.
  }
}

std::string readYamlFile(const std::string& path, const std::string& what) {
  std::string text = core::readInputFile(path, kMaxYamlBytes, what);
  checkYamlText(path, text);
  return text;
}

}  // namespace softpath::experiments
