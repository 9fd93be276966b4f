#pragma once
// When refactor: when_needed (ImplicitEuler.cpp) gives up on its preconditioned conjugate
// gradients before the iteration cap: an attempt that will not converge ends in a
// refactorisation anyway, and each further iteration costs a solve with the old factor.
#include <cmath>

namespace softpath::solvers {

// True when the residual's mean contraction over the first `it` iterations (from `first` to
// `now`), kept up to iteration `cap`, would still leave it more than `margin` times above
// `target`. Needs two iterations for a trend.
inline bool cgCannotReach(double first, double now, double target, int it, int cap, double margin) {
  if (it < 2 || now <= target) return false;
  const double rate = std::pow(now / first, 1.0 / it);
  return now * std::pow(rate, cap - it) > margin * target;
}

}  // namespace softpath::solvers
