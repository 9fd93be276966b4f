#pragma once
// The gas term of the Newton matrices is dense but rank one, A + c g g^T with A sparse: its
// inverse is applied by the Sherman-Morrison formula from two solves with A's factorisation,
//   (A + c g g^T)^-1 b = y - w (g.y) / (1 + g.w),   y = A^-1 b,  w = A^-1 (c g).
// Used by the implicit Euler step, its constant-matrix iteration and CVODE's reduced Newton
// solver.
#include <Eigen/Core>

namespace softpath::solvers {

// y <- y - w (g.y) / (1 + g_dot_w), with g_dot_w = g.w computed once per factorisation.
inline void applyShermanMorrison(Eigen::Ref<Eigen::VectorXd> y,
                                 const Eigen::Ref<const Eigen::VectorXd>& g,
                                 const Eigen::Ref<const Eigen::VectorXd>& w, double g_dot_w) {
  y -= w * (g.dot(y) / (1.0 + g_dot_w));
}

inline void applyShermanMorrison(Eigen::Ref<Eigen::VectorXd> y,
                                 const Eigen::Ref<const Eigen::VectorXd>& g,
                                 const Eigen::Ref<const Eigen::VectorXd>& w) {
  applyShermanMorrison(y, g, w, g.dot(w));
}

}  // namespace softpath::solvers
