#include "qc/app/control_task.hpp"

namespace qc::app {

namespace {
template <class T> Vec3<T> vec(const float (&a)[3]) { return Vec3<T>(T(a[0]), T(a[1]), T(a[2])); }
template <class T> void put(float (&dst)[3], const Vec3<T>& v) {
  for (int i = 0; i < 3; ++i) dst[i] = float(v(i));
}
}  // namespace

template <class T>
ControlTask<T>::ControlTask(hal::Hal& hal, const Params<T>& params, const TaskConfig& cfg)
    : hal_(hal),
      cfg_(cfg),
      ctrl_(params, T(cfg.inner_rate_hz), T(cfg.inner_rate_hz) / T(cfg.outer_divider)),
      dt_(T(1) / T(cfg.inner_rate_hz)) {}

// Validate the samples; a rejected or missing sample is replaced by propagating the last good
// estimate (attitude by the Euler rates, position by the velocity) for a bounded time.
template <class T> void ControlTask<T>::update_estimate() {
  hal::ImuSample imu;
  hal_.read_imu(imu);
  ++imu_age_;
  if (imu.fresh) {
    const Vec3<T> g = vec<T>(imu.gyro);
    if (gyro_plausible(est_, g)) {
      gyro_ = g;
      imu_age_ = 0;
      have_imu_ = true;
    } else {
      ++stats_.imu_faults;
    }
  }
  hal::PoseSample pose;
  hal_.read_pose(pose);
  ++pose_age_;
  bool pose_ok = false;
  if (pose.fresh) {
    const Vec3<T> p = vec<T>(pose.pos), v = vec<T>(pose.vel), e = vec<T>(pose.euler);
    if (pose_plausible(est_, p, v, e)) {
      x_.pos = p;
      x_.vel = v;
      x_.euler = Vec3<T>(e(0), e(1), wrap_pi(e(2)));
      pose_age_ = 0;
      have_pose_ = true;
      pose_ok = true;
    } else {
      ++stats_.pose_faults;
    }
  }
  x_.euler_rate = body_to_euler_rates(x_.euler, gyro_, est_.cos_theta_min);
  if (!pose_ok && have_pose_) {  // dead-reckon between (or across missing) pose samples
    x_.euler += x_.euler_rate * dt_;
    x_.euler(2) = wrap_pi(x_.euler(2));
    x_.pos += x_.vel * dt_;
  }
  if (imu_age_ > 0 || pose_age_ > 0) ++stats_.stale_ticks;
}

template <class T> void ControlTask<T>::tick() {
  const std::uint32_t c0 = hal_.cycle_count();
  update_estimate();
  const bool healthy = have_imu_ && have_pose_ && imu_age_ <= cfg_.sample_hold_ticks &&
                       pose_age_ <= cfg_.sample_hold_ticks;
  if (mode_ == FlightMode::Armed && !healthy) mode_ = FlightMode::Failsafe;

  ref_ = trajectory_at(ctrl_.params().trajectory, time_s());
  if (stats_.ticks % cfg_.outer_divider == 0) ctrl_.outer_step(x_, ref_);
  const InnerOutput<T>& in = ctrl_.inner_step(x_, ref_);

  cmd_.armed = mode_ == FlightMode::Armed;
  for (int i = 0; i < 4; ++i) {
    cmd_.rotor_rad_s[i] = cmd_.armed ? float(in.mixer.rotor_speed(i)) : 0.0f;
    cmd_.u[i] = cmd_.armed ? float(in.u_cmd(i)) : 0.0f;
  }
  hal_.write_actuators(cmd_);
  hal_.kick_watchdog();

  const std::uint32_t cycles = hal_.cycle_count() - c0;
  if (cycles > stats_.max_cycles) stats_.max_cycles = cycles;
  if (cfg_.cycle_budget != 0 && cycles > cfg_.cycle_budget) ++stats_.overruns;
  publish(in, cycles);
  ++stats_.ticks;
}

template <class T> void ControlTask<T>::publish(const InnerOutput<T>& in, std::uint32_t cycles) {
  const OuterOutput<T>& out = ctrl_.state().outer;
  rec_.tick = stats_.ticks;
  rec_.t_s = float(time_s());
  put(rec_.euler, x_.euler);
  put(rec_.euler_rate, x_.euler_rate);
  put(rec_.pos, x_.pos);
  put(rec_.vel, x_.vel);
  put(rec_.ref_euler, in.ref.angle);
  put(rec_.ref_pos, ref_.pos);
  for (int i = 0; i < 4; ++i) {
    rec_.u_cmd[i] = float(in.u_cmd(i));
    rec_.rotor[i] = cmd_.rotor_rad_s[i];
  }
  for (int i = 0; i < 3; ++i) {
    rec_.d_hat[i] = float(in.d_hat(i));
    rec_.d_hat[3 + i] = float(out.d_hat(i));
    rec_.s_att[i] = float(in.law.s(i));
    rec_.s_pos[i] = float(out.law.s(i));
  }
  const MixerSaturation& s = in.mixer.saturation;
  rec_.saturation = std::uint8_t(s.roll_pitch | s.yaw << 1 | s.thrust_low << 2 | s.thrust_high << 3 |
                                 out.thrust.uz_floored << 4 | out.thrust.tilt_limited << 5 |
                                 in.law.limited << 6 | out.law.limited << 7);
  rec_.mode = std::uint8_t(mode_);
  rec_.sensor_faults = stats_.imu_faults + stats_.pose_faults;
  rec_.cycles = cycles;
  hal_.write_telemetry(rec_);
}

template class ControlTask<float>;
template class ControlTask<double>;

}  // namespace qc::app
