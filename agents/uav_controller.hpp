#pragma once
// Hierarchical formation controller of one UAV (Fei, Sun & Shi, Fig. 1 and Theorem 5): it composes
//   the virtual agent (Eqs 10-18), the neural sliding-mode observer (Eqs 19-23), the position loop
//   (Eqs 25-29 / 41), the guidance law (Eq 31), the attitude-reference differentiators (Eqs 32-33 for
//   TOC, Algorithm 1 / Eq 39 for TSC), the introduction function (Eq 40, TSC only), the attitude loop
//   (Eqs 34-37 / 42) and the motor split (Eqs 2, 43).
//
// One instance per UAV, no globals, no clock: time is the control step k (t = k t_step).
//
// Step protocol (the same in the in-process and the DDS runner):
//   1. virtual_error() is this UAV's (delta_bar_x, delta_bar_v) for step k; publish it to out-neighbours.
//   2. step(k, measured state at t_k, in-neighbours' errors for step k) returns the motor forces for
//      [t_k, t_{k+1}) and advances the virtual agent and the observer to step k + 1.
//
// Variants:
//   TOC: backward differences (Eqs 32-33) saturated at 0.2 / 0.1 and f_bar = 1 (Eqs 29, 37).
//   TSC: Algorithm 1 with t_diff = window t_step, same limits, and f_bar of Eq (40) (Eqs 41, 42).
//
// A restarted agent (start_step > 0) re-initialises from the measured state: x_bar = x_p, v_bar = 0,
// x_hat = x, v_hat = v, W_hat = 0; its differentiator delays and f_bar(t) count from start_step.
#include <cstdint>
#include <limits>
#include <span>

#include "agents/attitude_controller.hpp"
#include "agents/guidance_law.hpp"
#include "agents/introduction_function.hpp"
#include "agents/neural_observer.hpp"
#include "agents/position_controller.hpp"
#include "agents/smoothed_differentiator.hpp"
#include "agents/virtual_agent.hpp"
#include "common/airframe_params.hpp"
#include "common/formation_reference.hpp"
#include "common/uav_state.hpp"

namespace hfc::agents {

enum class Variant { kTsc, kToc };

class UavController {
 public:
  struct DifferentiatorParams {
    std::int64_t tsc_window_steps = 10;  ///< t_diff / t_step for TSC (Algorithm 1), >= 1
    double zeta1_max = 0.2;              ///< zeta_M^1 [rad/s], > 0
    double zeta2_max = 0.1;              ///< zeta_M^2 [rad/s^2], > 0
    SmoothedDifferentiator::Mode tsc_mode = SmoothedDifferentiator::Mode::kIntent;
  };

  struct Params {
    int uav_id = 1;  ///< 1-based
    double t_step = 1e-3;  ///< control period [s], > 0
    Variant variant = Variant::kTsc;
    double pinning = 1.0;  ///< b_i >= 0
    AirframeParams airframe;  ///< this UAV's own model (known input gains)
    FormationReference::Params reference;
    VirtualAgent::Params virtual_agent;
    NeuralObserver::Params observer;
    PositionController::Params position;
    AttitudeController::Params attitude;
    GuidanceLaw::Params guidance;
    DifferentiatorParams differentiator;
    IntroductionFunction introduction;
    /// Actuator limit [N]: each motor force is clipped to +-this (the plant rejects a command beyond it).
    /// The paper states none, hence infinity here; a Scenario sets faults.max_motor_force (50 N unless
    /// configured: our deviation, docs/deviations.md).  The Section 4 run peaks at 8.9 N, so the paper's
    /// closed loop never meets it (PaperScenario tests).
    double max_motor_force = std::numeric_limits<double>::infinity();
  };

  struct Diagnostics {
    Vec3 reference = Vec3::Zero();     ///< x^d_{i,p}(t_k) [m]
    VirtualError virtual_error;        ///< Eq (13) at t_k
    Vec3 x_bar = Vec3::Zero();         ///< virtual agent position [m]
    Vec3 s_bar = Vec3::Zero();         ///< Eq (15)
    Vec3 u_bar = Vec3::Zero();         ///< Eq (18), as applied [m/s^2]
    Vec6 w_hat = Vec6::Zero();         ///< Eq (22)
    Vec6 x_tilde = Vec6::Zero();       ///< x - x_hat
    Vec6 s_tilde = Vec6::Zero();       ///< Eq (21)
    Vec3 delta_x_p = Vec3::Zero();     ///< Eq (25)
    Vec3 s_p = Vec3::Zero();           ///< Eq (28)
    Vec3 u_p = Vec3::Zero();           ///< Eq (41) [m/s^2]
    Vec3 attitude_ref = Vec3::Zero();  ///< [phi^d, theta^d, psi^d] (Eq 31) [rad]
    Vec3 zeta1 = Vec3::Zero();         ///< [rad/s]
    Vec3 zeta2 = Vec3::Zero();         ///< [rad/s^2]
    Vec3 delta_x_a = Vec3::Zero();     ///< Eq (34)
    Vec3 s_a_hat = Vec3::Zero();       ///< Eq (36)
    double intro = 1.0;                ///< f_bar(t)
    bool virtual_saturated = false;    ///< Eq (18) active
    bool zeta1_saturated = false;
    bool zeta2_saturated = false;
    bool guidance_floored = false;     ///< a GuidanceLaw floor was active
    bool tilt_limited = false;         ///< GuidanceLaw::Params::max_tilt was active
    bool motor_clipped = false;        ///< a motor force met Params::max_motor_force

    /// The booleans as AgentDiagnostics.flags carries them: bit 0 Eq (18) active, 1 zeta_1 clipped,
    /// 2 zeta_2 clipped, 3 a guidance floor, 4 the tilt limit, 5 a motor force clipped.
    std::uint16_t flags() const {
      return static_cast<std::uint16_t>((virtual_saturated ? 1 : 0) | (zeta1_saturated ? 2 : 0) |
                                        (zeta2_saturated ? 4 : 0) | (guidance_floored ? 8 : 0) |
                                        (tilt_limited ? 16 : 0) | (motor_clipped ? 32 : 0));
    }
  };

  /// Why a step produced no command.
  enum class Fault { kNone, kOutOfOrderStep, kNonFiniteMeasurement, kNonFiniteNeighbour, kNonFiniteOutput };

  struct Output {
    bool valid = false;  ///< false: hold the last command or cut thrust; the controller did not advance
    Fault fault = Fault::kNone;
    Vec4 motor_forces = Vec4::Zero();  ///< u_{i,1..4} [N]
    double thrust = 0.0;               ///< T [N]
    Vec3 tau = Vec3::Zero();           ///< [N]
    Diagnostics diag;
  };

  /// initial: the measured state at start_step (paper: k = 0 with everything but the position zero).
  /// The virtual agent starts at the measured position, at rest (Section 4: the UAVs start at rest, so
  /// at k = 0 this is the paper's start).  On a restart mid-flight the position loop then brakes the UAV
  /// towards the stopped plan, and the saturated plan (Eq 18, u_max = 0.2 m/s^2) brings it back to the
  /// formation.  Starting the plan with the measured velocity instead left the plan itself to brake at
  /// 0.2 m/s^2: after a 1.5 s command blackout of UAV 1 at 13.53 s (held command, then the level
  /// failsafe, then the restart at 2.3 m/s) the plan overshot by 19 m and the formation error was still
  /// 8.2 m at 100 s.  At rest, that run and 128 others of held commands, failsafes and restarts end
  /// below 1.1 cm (docs/faults.md, "Crash and restart").  At rest needs GuidanceLaw's tilt limit: without
  /// it the braking tilts the UAV into the growing x-pitch oscillation, and 12 of those 129 diverge.
  UavController(const Params& params, const UavState& initial, std::int64_t start_step = 0);

  const Params& params() const { return p_; }
  std::int64_t next_step() const { return next_step_; }

  /// The observer's prediction (x_hat, v_hat) of the state at next_step(): what the agent flies on when a
  /// measurement is lost (the observer integrates the applied input and its uncertainty estimate).
  UavState predicted_state() const { return {observer_.state().x_hat, observer_.state().v_hat}; }

  /// This UAV's virtual error for step next_step().
  VirtualError virtual_error() const { return virtual_agent_.error(next_reference_); }

  /// Runs step k (must equal next_step()).  Never throws; an invalid input leaves the state untouched.
  Output step(std::int64_t k, const UavState& measured, std::span<const NeighbourError> neighbours);

 private:
  double time(std::int64_t k) const { return static_cast<double>(k) * p_.t_step; }

  Params p_;
  FormationReference reference_;
  std::int64_t start_step_;
  std::int64_t next_step_;
  ReferenceSample next_reference_;  ///< Eq (46) at t_{next_step}
  VirtualAgent virtual_agent_;
  NeuralObserver observer_;
  PositionController position_;
  AttitudeController attitude_;
  SmoothedDifferentiator zeta1_;
  SmoothedDifferentiator zeta2_;
  Vec3 g_a_;
};

/// The differentiator settings the variant calls for: Eq (39) for TSC, Eqs (32)-(33) for TOC.
SmoothedDifferentiator::Params zeta_params(const UavController::Params& p, int order);

}  // namespace hfc::agents
