#include "core/transform.h"

#include <cmath>
#include <stdexcept>

#include "core/math.h"

namespace tray {

Matrix4 Matrix4::identity() {
  Matrix4 r;
  for (int i = 0; i < 4; ++i) r.m[i][i] = 1;
  return r;
}

Matrix4 operator*(const Matrix4& a, const Matrix4& b) {
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a.m[i][k] * b.m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

bool invert(const Matrix4& a, Matrix4& out) {
  // Gauss-Jordan elimination with partial pivoting, in double precision. An affine matrix
  // [A t; 0 1] is singular when A is, whatever t: its inverse is [A^-1, -A^-1 t; 0 1], so the
  // pivots are judged against A alone (a translation of 1e13 must not make a rotation singular).
  const bool affine = a.m[3][0] == 0 && a.m[3][1] == 0 && a.m[3][2] == 0 && a.m[3][3] == 1;
  const int n = affine ? 3 : 4;
  double w[4][8];
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      w[i][j] = a.m[i][j];
      w[i][j + n] = i == j ? 1 : 0;
    }
  double scale = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) scale = std::max(scale, std::fabs(a.m[i][j]));
  if (!(scale > 0) || !std::isfinite(scale)) return false;
  for (int c = 0; c < n; ++c) {
    int piv = c;
    for (int r = c + 1; r < n; ++r)
      if (std::fabs(w[r][c]) > std::fabs(w[piv][c])) piv = r;
    if (std::fabs(w[piv][c]) < 1e-12 * scale) return false;
    if (piv != c)
      for (int j = 0; j < 2 * n; ++j) std::swap(w[c][j], w[piv][j]);
    double inv = 1.0 / w[c][c];
    for (int j = 0; j < 2 * n; ++j) w[c][j] *= inv;
    for (int r = 0; r < n; ++r) {
      if (r == c) continue;
      double f = w[r][c];
      if (f == 0) continue;
      for (int j = 0; j < 2 * n; ++j) w[r][j] -= f * w[c][j];
    }
  }
  Matrix4 r = Matrix4::identity();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) r.m[i][j] = w[i][j + n];
  if (affine)
    for (int i = 0; i < 3; ++i) r.m[i][3] = -(r.m[i][0] * a.m[0][3] + r.m[i][1] * a.m[1][3] + r.m[i][2] * a.m[2][3]);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (!std::isfinite(r.m[i][j])) return false;
  out = r;
  return true;
}

Transform::Transform(const Matrix4& m) : m_m(m) {
  // A projective last row would divide points by a w that can be 0, making them infinite.
  if (m.m[3][0] != 0 || m.m[3][1] != 0 || m.m[3][2] != 0 || m.m[3][3] != 1)
    throw std::domain_error("the transform matrix is not affine (its last row must be 0 0 0 1)");
  if (!invert(m, m_inv)) throw std::domain_error("the transform matrix is singular");
}

Transform Transform::translate(Vec3 d) {
  Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
  for (int i = 0; i < 3; ++i) {
    m.m[i][3] = d[i];
    inv.m[i][3] = -d[i];
  }
  return Transform(m, inv);
}

Transform Transform::scale(Vec3 s) {
  Matrix4 m = Matrix4::identity();
  for (int i = 0; i < 3; ++i) m.m[i][i] = s[i];
  return Transform(m);
}

Transform Transform::rotate(float angle_deg, Vec3 axis) {
  double len = std::sqrt(double(axis.x) * axis.x + double(axis.y) * axis.y + double(axis.z) * axis.z);
  if (!(len > 0)) throw std::domain_error("the rotation axis has zero length");
  double x = axis.x / len, y = axis.y / len, z = axis.z / len;
  double th = double(angle_deg) * 3.14159265358979323846 / 180.0;
  double s = std::sin(th), c = std::cos(th), t = 1 - c;
  // Rodrigues' rotation formula as a matrix.
  Matrix4 m = Matrix4::identity();
  m.m[0][0] = t * x * x + c;     m.m[0][1] = t * x * y - s * z; m.m[0][2] = t * x * z + s * y;
  m.m[1][0] = t * x * y + s * z; m.m[1][1] = t * y * y + c;     m.m[1][2] = t * y * z - s * x;
  m.m[2][0] = t * x * z - s * y; m.m[2][1] = t * y * z + s * x; m.m[2][2] = t * z * z + c;
  Matrix4 inv = Matrix4::identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) inv.m[i][j] = m.m[j][i];
  return Transform(m, inv);
}

Transform Transform::look_at(Vec3 eye, Vec3 target, Vec3 up) {
  auto sub = [](Vec3 a, Vec3 b) { return std::array<double, 3>{double(a.x) - b.x, double(a.y) - b.y, double(a.z) - b.z}; };
  auto norm = [](std::array<double, 3> v) {
    double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return std::array<double, 3>{v[0] / l, v[1] / l, v[2] / l};
  };
  auto crs = [](std::array<double, 3> a, std::array<double, 3> b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  auto f = sub(target, eye);
  if (f[0] == 0 && f[1] == 0 && f[2] == 0) throw std::domain_error("look_at: eye and target coincide");
  f = norm(f);
  std::array<double, 3> u{up.x, up.y, up.z};
  if (u[0] == 0 && u[1] == 0 && u[2] == 0) throw std::domain_error("look_at: up has zero length");
  u = norm(u);  // a short up vector is as good as a long one
  auto r = crs(f, u);  // right = forward x up in a right-handed world
  double rl = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (!(rl > 1e-9)) throw std::domain_error("look_at: up is parallel to the viewing direction");
  r = {r[0] / rl, r[1] / rl, r[2] / rl};
  auto nu = crs(r, f);
  // Columns: local x -> right, local y -> up, local z -> forward.
  Matrix4 m = Matrix4::identity();
  for (int i = 0; i < 3; ++i) {
    m.m[i][0] = r[i];
    m.m[i][1] = nu[i];
    m.m[i][2] = f[i];
  }
  m.m[0][3] = eye.x;
  m.m[1][3] = eye.y;
  m.m[2][3] = eye.z;
  return Transform(m);
}

Vec3 Transform::point(Vec3 p) const {
  const auto& a = m_m.m;
  double x = a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + a[0][3];
  double y = a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + a[1][3];
  double z = a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + a[2][3];
  double w = a[3][0] * p.x + a[3][1] * p.y + a[3][2] * p.z + a[3][3];
  if (w != 1.0) { x /= w; y /= w; z /= w; }
  return Vec3(float(x), float(y), float(z));
}

Vec3 Transform::vector(Vec3 v) const {
  const auto& a = m_m.m;
  return Vec3(float(a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z),
              float(a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z),
              float(a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z));
}

Vec3 Transform::normal(Vec3 n) const {
  const auto& a = m_inv.m;  // inverse transpose
  return Vec3(float(a[0][0] * n.x + a[1][0] * n.y + a[2][0] * n.z),
              float(a[0][1] * n.x + a[1][1] * n.y + a[2][1] * n.z),
              float(a[0][2] * n.x + a[1][2] * n.y + a[2][2] * n.z));
}

bool Transform::is_similarity(double& scale, double tolerance) const {
  const auto& a = m_m.m;
  if (a[3][0] != 0 || a[3][1] != 0 || a[3][2] != 0 || a[3][3] != 1) return false;
  double len[3], cols[3][3];
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) cols[j][i] = a[i][j];
    len[j] = std::sqrt(cols[j][0] * cols[j][0] + cols[j][1] * cols[j][1] + cols[j][2] * cols[j][2]);
  }
  scale = len[0];
  if (!(scale > 0)) return false;
  for (int j = 1; j < 3; ++j)
    if (std::fabs(len[j] - scale) > tolerance * scale) return false;
  for (int j = 0; j < 3; ++j)
    for (int k = j + 1; k < 3; ++k) {
      double d = cols[j][0] * cols[k][0] + cols[j][1] * cols[k][1] + cols[j][2] * cols[k][2];
      if (std::fabs(d) > tolerance * scale * scale) return false;
    }
  return true;
}

bool Transform::swaps_handedness() const {
  const auto& a = m_m.m;
  double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
               a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
               a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  return det < 0;
}

Transform operator*(const Transform& a, const Transform& b) {
  Matrix4 inv_a = a.inverse().matrix(), inv_b = b.inverse().matrix();
  return Transform(a.matrix() * b.matrix(), inv_b * inv_a);
}

}  // namespace tray
