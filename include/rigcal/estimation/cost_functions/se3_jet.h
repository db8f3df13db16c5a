// Templated SE(3) operations on the 7-double parameter blocks of se3_manifold.h
//   [qx, qy, qz, qw, tx, ty, tz]   (Eigen quaternion order, then translation),
// for use inside autodiff cost functors (T = double or ceres::Jet). They mirror the
// double-precision rigid3.h functions: Compose = operator*, Inverse, Log = LogSE3.
#pragma once

#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rigcal::jet {

template <typename T>
struct Se3 {
  Eigen::Quaternion<T> q;
  Eigen::Matrix<T, 3, 1> t;
};

// Reads a 7-block; the quaternion is used as stored (the manifold keeps it unit).
template <typename T>
Se3<T> FromBlock(const T* x) {
  return {Eigen::Quaternion<T>(x[3], x[0], x[1], x[2]), Eigen::Matrix<T, 3, 1>(x[4], x[5], x[6])};
}

// A double-precision block (e.g. a measurement) promoted to T.
template <typename T>
Se3<T> FromDouble(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  return {q.cast<T>(), t.cast<T>()};
}

template <typename T>
Se3<T> Compose(const Se3<T>& a, const Se3<T>& b) {
  return {a.q * b.q, a.q * b.t + a.t};
}

template <typename T>
Se3<T> Inverse(const Se3<T>& a) {
  const Eigen::Quaternion<T> qi = a.q.conjugate();
  return {qi, -(qi * a.t)};
}

// LogSE3 into out[6] = [omega; v] with v = J_l(omega)^-1 t. Valid for all angles < pi
// (as in rotation.h, but without the special branch at pi: residuals are small).
template <typename T>
void Log(const Se3<T>& a, T* out) {
  const T quat_wxyz[4] = {a.q.w(), a.q.x(), a.q.y(), a.q.z()};
  T omega_arr[3];
  ceres::QuaternionToAngleAxis(quat_wxyz, omega_arr);
  const Eigen::Matrix<T, 3, 1> omega(omega_arr[0], omega_arr[1], omega_arr[2]);
  const T theta2 = omega.squaredNorm();
  // J_l^-1 = I - K/2 + b K^2, K = hat(omega); the series avoids the 0/0 near theta = 0
  // and keeps Jet derivatives finite (only theta^2 appears).
  T b;
  if (theta2 < T(1e-2)) {
    const T theta4 = theta2 * theta2;
    b = T(1.0 / 12.0) + theta2 / T(720.0) + theta4 / T(30240.0) + theta4 * theta2 / T(1209600.0);
  } else {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T theta = sqrt(theta2);
    b = (T(1.0) - theta * sin(theta) / (T(2.0) * (T(1.0) - cos(theta)))) / theta2;
  }
  const Eigen::Matrix<T, 3, 1> k_t = omega.cross(a.t);
  const Eigen::Matrix<T, 3, 1> v = a.t - T(0.5) * k_t + b * omega.cross(k_t);
  for (int i = 0; i < 3; ++i) {
    out[i] = omega(i);
    out[3 + i] = v(i);
  }
}

// Whitened tangent error of a measurement:  out = sqrt_info * Log(measured * predicted^-1),
// the left-perturbation noise n of  measured = ExpSE3(n) * predicted,  whitened.
template <typename T>
void WhitenedLogError(const Eigen::Quaterniond& measured_q, const Eigen::Vector3d& measured_t,
                      const Se3<T>& predicted, const Eigen::Matrix<double, 6, 6>& sqrt_info,
                      T* out) {
  T e[6];
  Log(Compose(FromDouble<T>(measured_q, measured_t), Inverse(predicted)), e);
  for (int i = 0; i < 6; ++i) {
    out[i] = T(0.0);
    for (int j = 0; j < 6; ++j) out[i] += sqrt_info(i, j) * e[j];
  }
}

}  // namespace rigcal::jet
