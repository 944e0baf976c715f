#pragma once
// A 3x3 matrix of doubles, stored by rows: the linear part of the geometry's transforms.

#include "core/vec3.hpp"

namespace mixsph {

struct Mat3d {
  Vec3d row[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // the identity

  static Mat3d diagonal(const Vec3d& d) {
    Mat3d m;
    for (int i = 0; i < 3; ++i) m.row[i] = Vec3d(i == 0 ? d.x : 0, i == 1 ? d.y : 0, i == 2 ? d.z : 0);
    return m;
  }
  Vec3d column(int j) const { return {row[0][j], row[1][j], row[2][j]}; }
  Mat3d transposed() const {
    Mat3d t;
    for (int i = 0; i < 3; ++i) t.row[i] = column(i);
    return t;
  }
  double determinant() const { return dot(row[0], cross(row[1], row[2])); }
  // The inverse by cofactors; the caller makes sure the matrix is regular.
  Mat3d inverse() const {
    const double det = determinant();
    // The columns of the inverse times det are the cross products of the rows.
    Mat3d cof;
    cof.row[0] = cross(row[1], row[2]);
    cof.row[1] = cross(row[2], row[0]);
    cof.row[2] = cross(row[0], row[1]);
    Mat3d inv = cof.transposed();
    for (Vec3d& r : inv.row) r /= det;
    return inv;
  }
};

inline Vec3d operator*(const Mat3d& m, const Vec3d& v) {
  return {dot(m.row[0], v), dot(m.row[1], v), dot(m.row[2], v)};
}

inline Mat3d operator*(const Mat3d& a, const Mat3d& b) {
  Mat3d m;
  for (int i = 0; i < 3; ++i)
    m.row[i] = {dot(a.row[i], b.column(0)), dot(a.row[i], b.column(1)), dot(a.row[i], b.column(2))};
  return m;
}

}  // namespace mixsph
