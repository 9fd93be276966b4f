#pragma once
// Closed choices of the config (a fixed set of words, unlike the registries' open lists): an enum
// each, with its words listed once here, so that code compares enums instead of strings and the
// config tables, messages and docs take the words from one place.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace softpath::core {

// simulation.refactor: when the implicit step refactorises its matrix.
enum class RefactorPolicy { kEveryStep, kWhenNeeded, kNever };
// simulation.cholmod: CHOLMOD's factorisation method.
enum class CholmodMode { kAuto, kSupernodal, kSimplicial };
// robot.material.model: the skin's material.
enum class MaterialModel { kSprings, kMembrane };

// The words of each enum, in the order messages and docs list them.
template <class E>
const std::vector<std::pair<E, const char*>>& enumWords();

template <>
inline const std::vector<std::pair<RefactorPolicy, const char*>>& enumWords() {
  static const std::vector<std::pair<RefactorPolicy, const char*>> words = {
      {RefactorPolicy::kEveryStep, "every_step"},
      {RefactorPolicy::kWhenNeeded, "when_needed"},
      {RefactorPolicy::kNever, "never"}};
  return words;
}
template <>
inline const std::vector<std::pair<CholmodMode, const char*>>& enumWords() {
  static const std::vector<std::pair<CholmodMode, const char*>> words = {
      {CholmodMode::kAuto, "auto"},
      {CholmodMode::kSupernodal, "supernodal"},
      {CholmodMode::kSimplicial, "simplicial"}};
  return words;
}
template <>
inline const std::vector<std::pair<MaterialModel, const char*>>& enumWords() {
  static const std::vector<std::pair<MaterialModel, const char*>> words = {
      {MaterialModel::kSprings, "springs"}, {MaterialModel::kMembrane, "membrane"}};
  return words;
}

template <class E>
std::string enumWord(E value) {
  for (const auto& [v, word] : enumWords<E>())
    if (v == value) return word;
  return "?";  // not reached: every enumerator is listed
}

template <class E>
std::optional<E> enumFromWord(const std::string& word) {
  for (const auto& [v, w] : enumWords<E>())
    if (word == w) return v;
  return std::nullopt;
}

template <class E>
std::vector<std::string> enumWordList() {
  std::vector<std::string> out;
  for (const auto& entry : enumWords<E>()) out.emplace_back(entry.second);
  return out;
}

}  // namespace softpath::core
