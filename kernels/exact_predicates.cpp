#include "kernels/exact_predicates.h"

#include <cmath>
#include <limits>

namespace cellwatch {

namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon() / 2;  // unit round-off, 2^-53

// a + b = x + y exactly (Knuth).
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}

// a - b = x + y exactly.
inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x, av = x + bv;
  y = (a - av) + (bv - b);
}

// a = hi + lo with both halves of at most 26 significant bits (Dekker).
inline void split(double a, double& hi, double& lo) {
  const double c = 134217729.0 * a;  // 2^27 + 1
  hi = c - (c - a);
  lo = a - hi;
}

// a * b = x + y exactly (Dekker; no FMA so that it does not depend on the target).
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  double ah, al, bh, bl;
  split(a, ah, al);
  split(b, bh, bl);
  y = al * bl - (((x - ah * bh) - al * bh) - ah * bl);
}

// An exact sum of doubles as a nonoverlapping expansion, smallest component first (Shewchuk's
// grow-expansion with zero elimination). Capacity covers the largest use below.
class ExactSum {
 public:
  void add(double b) {
    if (b == 0) return;
    int k = 0;
    double q = b;
    for (int i = 0; i < n_; ++i) {
      double sum, err;
      two_sum(q, e_[i], sum, err);
      q = sum;
      if (err != 0) e_[k++] = err;
    }
    e_[k++] = q;
    n_ = k;
  }
  // x * y * z, exactly.
  void add_product(double x, double y, double z) {
    if (x == 0 || y == 0 || z == 0) return;
    double p, e, a, b;
    two_product(x, y, p, e);
    two_product(p, z, a, b);
    add(a), add(b);
    if (e != 0) {
      two_product(e, z, a, b);
      add(a), add(b);
    }
  }
  // The largest component carries the sign.
  int sign() const {
    for (int i = n_; i-- > 0;)
      if (e_[i] != 0) return e_[i] > 0 ? 1 : -1;
    return 0;
  }

 private:
  double e_[200];
  int n_ = 0;
};

// An exact difference a - b as two doubles.
struct Diff {
  double v[2];
  Diff() = default;
  Diff(double a, double b) { two_diff(a, b, v[0], v[1]); }
};

}  // namespace

int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const double wx = p.x - a.x, wy = p.y - a.y, wz = p.z - a.z;
  const double m1 = vy * wz, m2 = vz * wy, m3 = vz * wx, m4 = vx * wz, m5 = vx * wy, m6 = vy * wx;
  const double det = ux * (m1 - m2) + uy * (m3 - m4) + uz * (m5 - m6);
  const double permanent = std::fabs(ux) * (std::fabs(m1) + std::fabs(m2)) + std::fabs(uy) * (std::fabs(m3) + std::fabs(m4)) +
                           std::fabs(uz) * (std::fabs(m5) + std::fabs(m6));
  // Shewchuk's first-stage bound for orient3d is (7 + 56 eps) eps * permanent; the rounded
  // differences add at most a few eps more, so 16 eps is safe.
  const double bound = 16 * kEpsilon * permanent;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  if (permanent == 0) return 0;

  // Exact: every difference as two doubles, the determinant expanded over them.
  const Diff u[3] = {{b.x, a.x}, {b.y, a.y}, {b.z, a.z}};
  const Diff v[3] = {{c.x, a.x}, {c.y, a.y}, {c.z, a.z}};
  const Diff w[3] = {{p.x, a.x}, {p.y, a.y}, {p.z, a.z}};
  ExactSum sum;
  // det = sum over the even and odd permutations (i, j, k) of u_i v_j w_k.
  constexpr int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {1, 0, 2}, {2, 1, 0}};
  for (int s = 0; s < 6; ++s) {
    const double sign = s < 3 ? 1.0 : -1.0;
    const auto& pm = perms[s];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) sum.add_product(sign * u[pm[0]].v[i], v[pm[1]].v[j], w[pm[2]].v[k]);
  }
  return sum.sign();
}

Vec3 accurate_cross(const Vec3& a, const Vec3& b, const Vec3& c) {
  // With u = b - a and v = c - a held exactly as hi + lo, a component is
  // (u_i v_j - u_j v_i) = (p1 - p2) + (e1 - e2) + (hi x lo terms) + (lo x lo terms), where
  // hi products are split exactly (p + e). Where p1 and p2 nearly cancel (a sliver), p1 - p2 is
  // exact (Sterbenz); the rest is of order eps |u| |v| and is rounded once more, the lo x lo terms
  // (eps^2) are dropped: the error is about eps |component| + 3 eps^2 |u| |v|.
  const Diff u[3] = {{b.x, a.x}, {b.y, a.y}, {b.z, a.z}};
  const Diff v[3] = {{c.x, a.x}, {c.y, a.y}, {c.z, a.z}};
  Vec3 out;
  for (int axis = 0; axis < 3; ++axis) {
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    double p1, e1, p2, e2;
    two_product(u[i].v[0], v[j].v[0], p1, e1);
    two_product(u[j].v[0], v[i].v[0], p2, e2);
    const double small = (e1 - e2) + (u[i].v[0] * v[j].v[1] + u[i].v[1] * v[j].v[0]) -
                         (u[j].v[0] * v[i].v[1] + u[j].v[1] * v[i].v[0]);
    out[axis] = (p1 - p2) + small;
  }
  return out;
}

}  // namespace cellwatch
