#pragma once
// The factory table behind every extension point (Integrator, LinearSolver, VolumeMethod,
// RoadmapBuilder): config name -> factory, one line per implementation, in the order listed.
// An explicit table rather than self-registering statics, because the linker drops the objects
// of a static library that nothing references, registrars included.
#include <string>
#include <utility>
#include <vector>

#include "core/Error.h"

namespace softpath::core {

template <class Factory>
class Registry {
 public:
  // key: the config key that names an implementation, for messages ("simulation.integrator");
  // kind: what one is called ("integrator").
  Registry(std::string key, std::string kind, std::vector<std::pair<std::string, Factory>> entries)
      : key_(std::move(key)), kind_(std::move(kind)), entries_(std::move(entries)) {}

  // The factory registered as `name`; an InputError naming the key and the known names otherwise.
  const Factory& find(const std::string& name) const {
    for (const auto& [entry, factory] : entries_)
      if (entry == name) return factory;
    std::string known;
    for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError(key_ + ": unknown " + kind_ + " '" + name + "' (known: " + known + ")");
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& entry : entries_) out.push_back(entry.first);
    return out;
  }

 private:
  std::string key_, kind_;
  std::vector<std::pair<std::string, Factory>> entries_;
};

}  // namespace softpath::core
