#pragma once
// Reading a finished run back from its output directory (OBJ frames, result.json) and running
// the real `softpath` binary, for the tests that check whole experiments from their files alone,
// sharing no code with the simulator. Needs SOFTPATH_BINARY defined by the build.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace softpath::test_support {

struct Mesh {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
};

inline Mesh readObj(const std::filesystem::path& p) {
  Mesh m;
  std::ifstream in(p);
  std::string tag;
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    if (!(s >> tag)) continue;
    if (tag == "v") {
      std::array<double, 3> x{};
      s >> x[0] >> x[1] >> x[2];
      m.v.push_back(x);
    } else if (tag == "f") {
      std::array<int, 3> t{};
      s >> t[0] >> t[1] >> t[2];
      m.f.push_back({t[0] - 1, t[1] - 1, t[2] - 1});
    }
  }
  return m;
}

// Generalised winding number by solid angles: an inside test that shares no code with the
// obstacle grid the simulator uses.
inline double winding(const Mesh& m, const std::array<double, 3>& p) {
  double total = 0;
  for (const auto& t : m.f) {
    double a[3][3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) a[k][c] = m.v[t[k]][c] - p[c];
    auto dot = [](const double* x, const double* y) {
      return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    };
    const double la = std::sqrt(dot(a[0], a[0])), lb = std::sqrt(dot(a[1], a[1])),
                 lc = std::sqrt(dot(a[2], a[2]));
    const double cross[3] = {a[1][1] * a[2][2] - a[1][2] * a[2][1],
                             a[1][2] * a[2][0] - a[1][0] * a[2][2],
                             a[1][0] * a[2][1] - a[1][1] * a[2][0]};
    const double num = dot(a[0], cross);
    const double den =
        la * lb * lc + dot(a[0], a[1]) * lc + dot(a[1], a[2]) * la + dot(a[2], a[0]) * lb;
    total += 2 * std::atan2(num, den);
  }
  return total / (4 * std::numbers::pi);
}

// Distance from p to triangle abc (closest point by regions, Ericson, "Real-Time Collision
// Detection", 5.1.5), and to the nearest triangle of a mesh (brute force).
inline double distanceToTriangle(const std::array<double, 3>& p, const std::array<double, 3>& a,
                                 const std::array<double, 3>& b, const std::array<double, 3>& c) {
  auto sub = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
    return std::array<double, 3>{x[0] - y[0], x[1] - y[1], x[2] - y[2]};
  };
  auto dot = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  };
  auto at = [&](double u, double v, double w) {  // a u + b v + c w
    const std::array<double, 3> q{a[0] * u + b[0] * v + c[0] * w, a[1] * u + b[1] * v + c[1] * w,
                                  a[2] * u + b[2] * v + c[2] * w};
    const auto d = sub(p, q);
    return std::sqrt(dot(d, d));
  };
  const auto ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return at(1, 0, 0);
  const auto bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return at(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return at(1 - v, v, 0);
  }
  const auto cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return at(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return at(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(0, 1 - w, w);
  }
  const double denom = 1 / (va + vb + vc), v = vb * denom, w = vc * denom;
  return at(1 - v - w, v, w);
}

inline double distanceToMesh(const Mesh& m, const std::array<double, 3>& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.f)
    best = std::min(best, distanceToTriangle(p, m.v[t[0]], m.v[t[1]], m.v[t[2]]));
  return best;
}

// How deep p is inside the (closed) obstacle mesh: 0 outside by the winding number, else the
// distance to its surface.
inline double penetrationDepth(const Mesh& obstacles, const std::array<double, 3>& p) {
  return winding(obstacles, p) < 0.5 ? 0.0 : distanceToMesh(obstacles, p);
}

inline std::array<double, 3> centroid(const Mesh& m) {
  std::array<double, 3> c{0, 0, 0};
  for (const auto& x : m.v)
    for (int k = 0; k < 3; ++k) c[k] += x[k] / m.v.size();
  return c;
}

inline double distance(const std::array<double, 3>& a, const std::vector<double>& b) {
  return std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) + std::pow(a[2] - b[2], 2));
}

inline int runSoftpath(const std::string& args) {
  const std::string cmd = std::string(SOFTPATH_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("softpath_scenario_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(p);
  return p;
}

// The frame files of an output directory, in step order.
inline std::vector<std::filesystem::path> frameFiles(const std::filesystem::path& out) {
  std::vector<std::filesystem::path> frames;
  for (const auto& e : std::filesystem::directory_iterator(out / "frames"))
    frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  return frames;
}

}  // namespace softpath::test_support
