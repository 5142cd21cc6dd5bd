#include "algorithms/fusion/ekf_common.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/filter3d_common.hpp"
#include "algorithms/fusion/quest.hpp"

namespace imubench {

Vec3 ekf_rotate_t(const Eigen::Vector4d& q, const Vec3& v) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return Vec3((w * w + x * x - y * y - z * z) * v[0] + 2 * (x * y + w * z) * v[1] + 2 * (x * z - w * y) * v[2],
              2 * (x * y - w * z) * v[0] + (w * w - x * x + y * y - z * z) * v[1] + 2 * (y * z + w * x) * v[2],
              2 * (x * z + w * y) * v[0] + 2 * (y * z - w * x) * v[1] + (w * w - x * x - y * y + z * z) * v[2]);
}

Eigen::Matrix<double, 3, 4> ekf_rotate_t_jacobian(const Eigen::Vector4d& q, const Vec3& v) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double a = v[0], b = v[1], c = v[2];
  Eigen::Matrix<double, 3, 4> H;
  H << w * a + z * b - y * c, x * a + y * b + z * c, -y * a + x * b - w * c, -z * a + w * b + x * c,
      -z * a + w * b + x * c, y * a - x * b + w * c, x * a + y * b + z * c, -w * a - z * b + y * c,
      y * a - x * b + w * c, z * a - w * b - x * c, w * a + z * b - y * c, x * a + y * b + z * c;
  return 2.0 * H;
}

void QuatEkf::init(const Quat& q0, double p0) {
  const Quat n = q0.normalized();
  q = Eigen::Vector4d(n.w(), n.x(), n.y(), n.z());
  P = Eigen::Matrix4d::Identity() * p0;
}

void QuatEkf::predict(const Vec3& w, double dt, double sigma_w) {
  // Ω(ω): q ⊗ [0, ω] = Ω(ω) q;  Ξ(q): q ⊗ [0, v] = Ξ(q) v.
  Eigen::Matrix4d Om;
  Om << 0, -w.x(), -w.y(), -w.z(), w.x(), 0, w.z(), -w.y(), w.y(), -w.z(), 0, w.x(), w.z(), w.y(), -w.x(), 0;
  const double wn = w.norm(), half = 0.5 * wn * dt;
  const double s = wn > 1e-12 ? std::sin(half) / wn : 0.5 * dt;  // limit of sin(|ω|dt/2)/|ω|
  const Eigen::Matrix4d Phi = std::cos(half) * Eigen::Matrix4d::Identity() + s * Om;
  Eigen::Matrix<double, 4, 3> Xi;
  Xi << -q[1], -q[2], -q[3], q[0], -q[3], q[2], q[3], q[0], -q[1], -q[2], q[1], q[0];
  const double g = sigma_w * 0.5 * dt;
  q = Phi * q;
  P = Phi * P * Phi.transpose() + (g * g) * (Xi * Xi.transpose());
}

namespace {
template <int N>
void kalman_update(Eigen::Vector4d& q, Eigen::Matrix4d& P, const Eigen::Matrix<double, N, 1>& y,
                   const Eigen::Matrix<double, N, 4>& H, double r) {
  Eigen::Matrix<double, N, N> S = H * P * H.transpose();
  S.diagonal().array() += r;
  const Eigen::Matrix<double, 4, N> PHt = P * H.transpose();
  const Eigen::Matrix<double, 4, N> K = S.ldlt().solve(PHt.transpose()).transpose();
  q += K * y;
  P -= K * PHt.transpose();
}
}  // namespace

void QuatEkf::update_vectors(const Vec3& a, const Vec3* m, const Vec3& m_e, double sigma_obs) {
  const double r = sigma_obs * sigma_obs;
  if (m == nullptr) {
    const Eigen::Matrix<double, 3, 1> y = a - ekf_rotate_t(q, Vec3::UnitZ());
    kalman_update<3>(q, P, y, ekf_rotate_t_jacobian(q, Vec3::UnitZ()), r);
  } else {
    Eigen::Matrix<double, 6, 1> y;
    y << a - ekf_rotate_t(q, Vec3::UnitZ()), *m - ekf_rotate_t(q, m_e);
    Eigen::Matrix<double, 6, 4> H;
    H << ekf_rotate_t_jacobian(q, Vec3::UnitZ()), ekf_rotate_t_jacobian(q, m_e);
    kalman_update<6>(q, P, y, H, r);
  }
  normalise();
}

void QuatEkf::update_quat(const Quat& z, double sigma_obs) {
  const Eigen::Vector4d zv(z.w(), z.x(), z.y(), z.z());
  kalman_update<4>(q, P, Eigen::Matrix<double, 4, 1>(zv - q), Eigen::Matrix4d::Identity(), sigma_obs * sigma_obs);
  normalise();
}

void QuatEkf::normalise() {
  const double n = q.norm();
  q /= n;
  const Eigen::Matrix4d J = (Eigen::Matrix4d::Identity() - q * q.transpose()) / n;
  P = J * P * J.transpose();
  P = 0.5 * (P + P.transpose());
}

Vec3 DipReference::update(const Vec3& a, const Vec3& m, double dt) {
  double dip = deg2rad(dip_deg_);
  if (std::isnan(dip_deg_)) {
    if (t_ < window_s_ || n_ == 0) {
      sum_ += std::acos(std::clamp(a.dot(m), -1.0, 1.0)) - 0.5 * kPi;
      ++n_;
    }
    dip = sum_ / n_;
  }
  t_ += dt;
  return Vec3(0.0, std::cos(dip), -std::sin(dip));
}

EkfAttitude::EkfAttitude(const EkfCommonParams& p, Measurement meas, double a1, double a2)
    : p_(p), meas_(meas), a1_(a1), a2_(a2), dip_(p.dip_deg, p.dip_window_s) {}

void EkfAttitude::reset(const Quat* initial) {
  quest_z_ = std::move(preset_);
  preset_.reset();
  k_ = 0;
  started_ = initial != nullptr;
  if (initial) ekf_.init(*initial, p_.p0);
  dip_.reset();
}

void EkfAttitude::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt, const EkfNoise& n) {
  const std::size_t k = k_++;
  const double an = acc_b.norm();
  const Vec3* m = (mag_b != nullptr && mag_b->squaredNorm() > 0.0) ? mag_b : nullptr;
  if (!started_) {
    if (an == 0.0) return;
    ekf_.init(quat_from_acc_mag(acc_b, m), p_.p0);
    started_ = true;
  }
  ekf_.predict(gyr_b, dt, n.sigma_w);
  if (an == 0.0) return;
  const bool cached = quest_z_ && meas_ == Measurement::quest && m != nullptr && k < quest_z_->size();
  if (cached) {  // the same attitude the branch below would solve for (quest_measurements)
    const Quat qp = ekf_.quat();
    ekf_.update_quat(sign_aligned((*quest_z_)[k], qp), n.sigma_obs);
    return;
  }
  const Vec3 a = acc_b / an;
  Vec3 mu, m_e;
  if (m != nullptr) {
    mu = m->normalized();
    m_e = dip_.update(a, mu, dt);
  }
  if (meas_ == Measurement::vectors) {
    ekf_.update_vectors(a, m ? &mu : nullptr, m_e, n.sigma_obs);
    return;
  }
  const Quat qp = ekf_.quat();
  Quat z;
  if (m != nullptr) {
    z = quest_attitude(a, mu, Vec3::UnitZ(), m_e, a1_, a2_);
  } else {
    // Without a field, QUEST would report zero heading; measure instead the predicted attitude with
    // its tilt corrected (shortest rotation taking the predicted earth-frame gravity onto e_z), so
    // the quaternion measurement carries no heading information (our choice; the sources are
    // silent).
    const Vec3 up_e = qp * a;
    z = Quat::FromTwoVectors(up_e, Vec3::UnitZ()) * qp;
  }
  ekf_.update_quat(sign_aligned(z, qp), n.sigma_obs);
}

std::shared_ptr<const std::vector<Quat>> EkfAttitude::quest_measurements(const ImuSeries& s, bool use_mag) const {
  auto z = std::make_shared<std::vector<Quat>>(s.size(), Quat::Identity());
  DipReference dip(p_.dip_deg, p_.dip_window_s);
  const bool mag = use_mag && s.has_mag;
  for (std::size_t k = 0; k < s.size(); ++k) {  // update()'s measurement branch, sample by sample
    const double an = s.acc_b[k].norm();
    const Vec3* m = mag && s.mag_b[k].squaredNorm() > 0.0 ? &s.mag_b[k] : nullptr;
    if (an == 0.0 || m == nullptr) continue;
    const Vec3 a = s.acc_b[k] / an;
    const Vec3 mu = m->normalized();
    const Vec3 m_e = dip.update(a, mu, s.dt(k));
    (*z)[k] = quest_attitude(a, mu, Vec3::UnitZ(), m_e, a1_, a2_);
  }
  return z;
}

SharedInput EkfAttitude::quest_input(bool use_mag) {
  return {"quest|" + quest_key() + (use_mag ? "|9d" : "|6d"),
          [this, use_mag](const ImuSeries& s) -> std::shared_ptr<const void> { return quest_measurements(s, use_mag); },
          [this](std::shared_ptr<const void> z) { preset_quest(std::static_pointer_cast<const std::vector<Quat>>(std::move(z))); }};
}

std::string EkfAttitude::quest_key() const {
  return "ekf-quest a1=" + param_value_str(a1_) + " a2=" + param_value_str(a2_) + " dip_deg=" + param_value_str(p_.dip_deg) +
         " dip_window_s=" + param_value_str(p_.dip_window_s);
}

}  // namespace imubench
