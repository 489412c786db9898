// The cascaded NDO + NFTSMC controller: outer loop (position NDO, position law, Eq.(39)) at a
// divided rate, inner loop (command filter, attitude NDO, attitude law, mixer) every tick.
// Params::controller picks the laws at run time (a switch, no virtuals): the paper's NFTSMC or
// the baselines SMC / IBS-SMC / SMC+NDO; everything around the laws is shared.
// All state is in the members; no globals, no heap, no I/O.
#pragma once
#include <cmath>
#include <cstdint>

#include "qc/core/mixer.hpp"
#include "qc/core/params.hpp"

namespace qc {

template <class T> struct OuterOutput {
  PositionLawOutput<T> law{};
  ThrustCommand<T> thrust{};
  Vec3<T> d_hat = zero3<T>();  // d4..d6 estimates
};

template <class T> struct InnerOutput {
  AttitudeReference<T> ref{};
  AttitudeLawOutput<T> law{};
  Vec3<T> d_hat = zero3<T>();     // d1..d3 estimates
  Vec4<T> u_cmd = zero4<T>();     // U1..U4 commanded
  Vec4<T> u_applied = zero4<T>(); // what the NDOs take as applied (see NdoInput)
  MixerOutput<T> mixer{};
};

template <class T> struct ControllerState {
  NdoState<T> ndo_attitude{}, ndo_position{};
  CommandFilterState<T> filter_phi{}, filter_theta{};
  Vec4<T> motor_model = zero4<T>();  // modelled rotor speeds (NdoInput::Achieved)
  bool motor_model_started = false;
  Vec3<T> v_sum = zero3<T>();          // sum of applied [Ux Uy Uz] since the last outer step
  std::uint32_t v_count = 0;
  IbsSmcState<T> ibs_attitude{}, ibs_position{};  // IBS-SMC integrators (ControllerKind::IbsSmc)
  OuterOutput<T> outer{};
  InnerOutput<T> inner{};
};

template <class T> class Controller {
 public:
  Controller(const Params<T>& params, T inner_rate_hz, T outer_rate_hz)
      : model_(model_coefficients(params.airframe)),
        mixer_(mixer_coefficients(params.airframe)),
        inner_dt_(T(1) / inner_rate_hz),
        outer_dt_(T(1) / outer_rate_hz),
        ndo_att_(ndo_discretise(params.ndo_attitude, T(1) / inner_rate_hz)),
        ndo_pos_(ndo_discretise(params.ndo_position, T(1) / outer_rate_hz)),
        filter_(command_filter_discretise(params.command_filter, T(1) / inner_rate_hz)),
        attitude_(attitude_nftsmc_coeffs(params.attitude)),
        position_(position_nftsmc_coeffs(params.position)),
        thrust_(thrust_extraction_coeffs(params.thrust)),
        motor_alpha_(params.airframe.motor_time_constant > T(0)
                         ? T(1) - std::exp(-T(1) / (inner_rate_hz * params.airframe.motor_time_constant))
                         : T(1)),
        p_(params) {
    reset();
  }

  void reset() {
    st_ = ControllerState<T>{};
    ibs_reset(st_.ibs_attitude);
    ibs_reset(st_.ibs_position);
    st_.outer.thrust.u4 = p_.airframe.gravity;
  }

  // Position NDO (Eq.(3), j = 4..6), position law (NFTSMC: Eq.(28), (35), (36); or a baseline)
  // and Eq.(39). trig = euler_trig(x.euler), when the caller has it already (as for inner_step):
  // Eq.(39) then takes its sin/cos of psi.
  void outer_step(const State<T>& x, const Reference<T>& ref) { outer_step_body(x, ref, nullptr); }
  void outer_step(const State<T>& x, const Reference<T>& ref, const EulerTrig<T>& trig) { outer_step_body(x, ref, &trig); }

  // Command filter, attitude NDO (Eq.(3), i = 1..3), attitude law (NFTSMC: Eq.(13)-(15); or a
  // baseline), mixer. trig = euler_trig(x.euler), when the caller has it already.
  const InnerOutput<T>& inner_step(const State<T>& x, const Reference<T>& ref) {
    return inner_step(x, ref, euler_trig(x.euler));
  }
  const InnerOutput<T>& inner_step(const State<T>& x, const Reference<T>& ref, const EulerTrig<T>& trig) {
    InnerOutput<T>& o = st_.inner;
    FilteredCommand<T> phi, theta;
    command_filter_step2(filter_, st_.filter_phi, st_.filter_theta, st_.outer.thrust.phi_d, st_.outer.thrust.theta_d,
                         phi, theta);
    o.ref.angle = Vec3<T>(phi.value, theta.value, ref.yaw);
    o.ref.rate = Vec3<T>(phi.rate, theta.rate, ref.yaw_rate);
    o.ref.acc = Vec3<T>(phi.acc, theta.acc, ref.yaw_acc);

    const Vec3<T> drift = attitude_drift(model_, x.euler_rate);
    // The attitude U applied over the period just ended: the previous tick's o.u_applied.
    const Vec3<T> u_att_applied = o.u_applied.template head<3>();
    o.d_hat = ndo_update(ndo_att_, st_.ndo_attitude, x.euler_rate, drift, u_att_applied);
    // The paper's law first, by a compare (no jump table on its path); the zero d_hat the
    // baselines without an NDO take is built only on their paths.
    if (QC_UNLIKELY(p_.controller != ControllerKind::Nftsmc)) {
      baseline_attitude_law(x, drift);
    } else {
      attitude_nftsmc(attitude_, x.euler, x.euler_rate, o.ref, drift, o.d_hat, o.law);
    }
    const bool commanded = p_.ndo_input == NdoInput::Commanded;
    const T u4 = st_.outer.thrust.u4;
    o.u_cmd = Vec4<T>(o.law.u(0), o.law.u(1), o.law.u(2), u4);
    if (commanded) o.u_applied = o.u_cmd;  // stored here, while the values are in registers
    mix(mixer_, o.u_cmd, o.mixer);
    if (!commanded) o.u_applied = modelled_u(o.mixer.rotor_speed);
    st_.v_sum += thrust_direction(trig) * (commanded ? u4 : o.u_applied(3));
    ++st_.v_count;
    // Last: nothing above depends on the IBS-SMC integrators it advances.
    if (QC_UNLIKELY(p_.controller == ControllerKind::IbsSmc)) ibs_attitude_anti_windup();
    return o;
  }

  // Failsafe descent: the outer loop's command replaced by level attitude and a fixed U4.
  void command_level(T u4) {
    st_.outer.thrust = ThrustCommand<T>{};
    st_.outer.thrust.u4 = u4;
  }

  // Switch the laws in flight (e.g. on a ground command). The NDOs, command filter and motor
  // model keep their state; the IBS-SMC integrators restart from zero (no stale integral).
  // Takes effect at the next outer_step / inner_step.
  void set_controller(ControllerKind kind) {
    p_.controller = kind;
    ibs_reset(st_.ibs_attitude);
    ibs_reset(st_.ibs_position);
  }
  ControllerKind controller_kind() const { return p_.controller; }

  const ControllerState<T>& state() const { return st_; }
  const Params<T>& params() const { return p_; }
  const MixerCoeffs<T>& mixer_coeffs() const { return mixer_; }

 private:
  // outer_step's body; trig null: Eq.(39) and the rare no-inner-step path evaluate the trig of
  // x.euler themselves. Inlined into both outer_step forms (trig a constant in each).
  QC_ALWAYS_INLINE void outer_step_body(const State<T>& x, const Reference<T>& ref, const EulerTrig<T>* trig) {
    // The applied thrust vector averaged over the period just ended. Without an inner step since
    // the last outer step there is none: a started NDO then takes the current command's vector;
    // a first NDO call ignores it (ndo_update starts at d_hat = 0).
    Vec3<T> v_applied = zero3<T>();
    if (is_pow2(st_.v_count)) v_applied = st_.v_sum * inverse_pow2<T>(st_.v_count);  // = v_sum / v_count
    else if (st_.v_count > 0) v_applied = st_.v_sum / T(st_.v_count);
    else if (st_.ndo_position.started)
      v_applied = (trig ? thrust_direction(*trig) : thrust_direction(x.euler)) * st_.outer.thrust.u4;
    st_.v_sum = zero3<T>();
    st_.v_count = 0;
    OuterOutput<T>& o = st_.outer;
    const Vec3<T> drift = position_drift(model_, x.vel);
    o.d_hat = ndo_update(ndo_pos_, st_.ndo_position, x.vel, drift, v_applied);
    // As in inner_step: the paper's law by a compare, the baselines' zero d_hat on their paths.
    if (p_.controller == ControllerKind::Nftsmc) {
      position_nftsmc(position_, x.pos, x.vel, ref, drift, o.d_hat, o.law);
    } else {
      baseline_position_law(x, ref, drift);
    }
    if (trig) thrust_vector_to_attitude(thrust_, o.law.u, trig->sp, trig->cp, o.thrust);
    else thrust_vector_to_attitude(thrust_, o.law.u, x.euler(2), o.thrust);
    if (p_.controller == ControllerKind::IbsSmc) {
      // Anti-windup: x, y freeze on the tilt cone, z on the U_z floor, each on its output limit.
      const Vec3<T>& lim = p_.ibs_position.output_limit;
      const bool sat[3] = {o.thrust.tilt_limited || !(std::fabs(o.law.u(0)) < lim(0)),
                           o.thrust.tilt_limited || !(std::fabs(o.law.u(1)) < lim(1)),
                           o.thrust.uz_floored || !(std::fabs(o.law.u(2)) < lim(2))};
      ibs_advance(st_.ibs_position, p_.ibs_position.gains, o.law.e, outer_dt_, sat);
    }
  }

  // The baselines' position laws (out of line, drift by value: on the paper's path drift then
  // stays in registers instead of being stored for them).
  QC_NOINLINE void baseline_position_law(const State<T>& x, const Reference<T>& ref, const Vec3<T> drift) {
    OuterOutput<T>& o = st_.outer;
    switch (p_.controller) {
      case ControllerKind::Nftsmc:
        break;
      case ControllerKind::IbsSmc:
        o.law = position_ibs_smc(p_.ibs_position, st_.ibs_position, x.pos, x.vel, ref, drift, zero3<T>());
        break;
      case ControllerKind::Smc:
        o.law = position_smc(p_.smc_position, x.pos, x.vel, ref, drift, zero3<T>());
        break;
      case ControllerKind::SmcNdo:
        o.law = position_smc(p_.smc_position, x.pos, x.vel, ref, drift, o.d_hat);
        break;
    }
  }

  // The baselines' attitude laws (out of line: the paper's law keeps inner_step's registers).
  QC_NOINLINE void baseline_attitude_law(const State<T>& x, const Vec3<T>& drift) {
    InnerOutput<T>& o = st_.inner;
    switch (p_.controller) {
      case ControllerKind::Nftsmc:
        break;
      case ControllerKind::IbsSmc:
        o.law = attitude_ibs_smc(p_.ibs_attitude, st_.ibs_attitude, x.euler, x.euler_rate, o.ref, drift, zero3<T>());
        break;
      case ControllerKind::Smc:
        o.law = attitude_smc(p_.smc_attitude, x.euler, x.euler_rate, o.ref, drift, zero3<T>());
        break;
      case ControllerKind::SmcNdo:
        o.law = attitude_smc(p_.smc_attitude, x.euler, x.euler_rate, o.ref, drift, o.d_hat);
        break;
    }
  }

  // IBS-SMC anti-windup: roll/pitch freeze on mixer roll/pitch saturation, yaw on yaw saturation.
  QC_NOINLINE void ibs_attitude_anti_windup() {
    const InnerOutput<T>& o = st_.inner;
    const T lim = p_.ibs_attitude.output_limit;
    const MixerSaturation& ms = o.mixer.saturation;
    const bool sat[3] = {ms.roll_pitch || !(std::fabs(o.law.u(0)) < lim),
                         ms.roll_pitch || !(std::fabs(o.law.u(1)) < lim),
                         ms.yaw || ms.roll_pitch || !(std::fabs(o.law.u(2)) < lim)};
    ibs_advance(st_.ibs_attitude, p_.ibs_attitude.gains, o.law.e, inner_dt_, sat);
  }

  // First-order motor lag model: the U the rotors produce on average over the coming period.
  Vec4<T> modelled_u(const Vec4<T>& w_cmd) {
    if (QC_UNLIKELY(!st_.motor_model_started)) {
      st_.motor_model = w_cmd;
      st_.motor_model_started = true;
    }
    // Per rotor (no copy of the model's record): w1 = w0 + alpha (w_cmd - w0), mid = (w0 + w1)/2.
    Vec4<T> n;
    for (int i = 0; i < 4; ++i) {
      const T w0 = st_.motor_model(i);
      const T w1 = w0 + motor_alpha_ * (w_cmd(i) - w0);
      st_.motor_model(i) = w1;
      const T w_mid = T(0.5) * (w0 + w1);
      n(i) = w_mid * w_mid;
    }
    return rotor_squares_to_u(mixer_, n);
  }

  ModelCoefficients<T> model_;
  MixerCoeffs<T> mixer_;
  T inner_dt_, outer_dt_;
  NdoCoeffs<T> ndo_att_, ndo_pos_;
  CommandFilterCoeffs<T> filter_;
  AttitudeNftsmcCoeffs<T> attitude_;
  PositionNftsmcCoeffs<T> position_;
  ThrustExtractionCoeffs<T> thrust_;
  T motor_alpha_;
  ControllerState<T> st_;
  Params<T> p_;  // last: the per-tick records above stay within VLDR/VSTR's 1020-byte offset
};

}  // namespace qc
