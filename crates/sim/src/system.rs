//! The complete attitude stability system flown on the nonlinear model (docs/attitude-system.md
//! §4); a flight is built and validated by [`crate::Study::system`] ([`crate::study::system`])
//! and flown here: the despin controller of `design::system` (pitch lead on θ and DANDE on r,
//! realised as state space), the motor's voltage limit, the rotor-mounted thrusters
//! (`model::nonlinear::thrusters`) with ANC and spin-axis control, sensor errors and faults.
//!
//! # State and integration
//! x = [plant (8, docs/physics.md §6.1) | x_θ (1) | x_n (2) | χ], χ the rotor angle relative to
//! the platform (χ̇ = Ω), which points the thrusters. Classical RK4 at the fixed step
//! `[system.evaluation] step_s` (0.02 s: ω h = 0.077 at nutation, |λ| h ≤ 0.04 for the
//! controller's fastest pole, 1.9 1/s); the thruster logic, the sensor samples and the faults
//! act between steps, so a pulse lasts a whole number of steps (the scenario checks that the
//! quantum is a whole number of steps) and its torque turns with χ inside the step.
//!
//! # Logic between steps
//! * **DANDE** is on unless a fault (`dande_fails`, `motor_stuck`) has switched it off.
//! * **Motor**: e = e0 + δe clipped to ±`motor_voltage_limit_v` (±`saturated_limit_v` after a
//!   `motor_saturated` fault); after `motor_stuck` δe stays at its value at the fault time.
//! * **ANC** (when DANDE is off): the nutation momentum h_n = (J_x p, J_z r) in platform axes; when
//!   the nutation angle |h_n|/|H| exceeds `anc.threshold_deg`, a pulse of angular impulse
//!   min(|h_n|, the longest pulse's) is fired against h_n by the thruster whose angle crosses
//!   the firing angle (pulses phased with the sensed nutation).
//! * **Spin-axis control**: the spin-axis error is the direction of the total angular momentum H
//!   in the stability frame, h_S = C_SB H/|H| (its Z component ≈ the roll φ, the N–S error; its
//!   X component ≈ −ψ). When |h_S,z| exceeds `spin_axis.deadband_deg` a precession manoeuvre
//!   starts: pulses push H towards Y_S until |(h_S,x, h_S,z)| < `spin_axis.target_deg`. Each
//!   pulse also adds its impulse to the nutation, so once there is nutation a pulse waits until
//!   the nutation momentum points against it ([`NUTATION_PHASE_WINDOW_DEG`]): pulse pairs half a
//!   nutation cycle apart, which precess H and cancel their nutation (without it, DANDE saturates
//!   on every pulse's 0.0124° and a saturated DANDE drives the pitch; and when DANDE is off, ANC
//!   would undo each pulse's precession). While DANDE is on a pulse instead waits until the
//!   nutation is below [`QUIET_NUTATION_FRACTION_OF_BIT`] of one minimum bit's: DANDE damps
//!   each pulse's nutation alone. ANC waits while a manoeuvre runs.
//!   The attitude determination behind h_S (Earth sensor and, for the yaw-plane part, a Sun
//!   sensor on the rotor) is idealised.
//!
//! # Measurements
//! θ (Earth sensor) with bias and white noise, r (nutation sensor) with bias and white noise,
//! sampled once per step and held over it (default off).
//!
//! # Figures
//! N–S error = roll φ, E–W error = pitch θ (3-2-1 angles of the platform relative to the LVLH
//! stability frame, docs/physics.md §4.11), maximum |·| after `evaluation.transient_s`, against
//! the 0.047° budget ([`crate::metrics::POINTING_BUDGET_DEG`]); nutation angle |h_n|/|H|; the
//! armature voltage |e0 + δe|; thruster pulses, impulse and propellant. The 2 % (1/e) time of the
//! initial nutation is read up to the first pulse; each later pulse's nutation (DANDE on) has
//! its own 2 % time, the longest reported.
//!
//! The LVLH frame keeps the spin axis on the orbit normal; in it the inclination has no effect
//! (docs/physics.md §4.9), which the runs in the three orbits therefore do not test.

use crate::SimError;
use crate::integrate::{FixedRk, OdeSystem};
use crate::metrics::POINTING_BUDGET_DEG;
use crate::nonlinear::controller::RealisedCompensator;
use crate::nonlinear::plant::{OrbitCache, sensed_value};
use crate::study::system::SystemStudy;
use design::SensedState;
use model::nonlinear::attitude::inertial_from_body;
use model::nonlinear::model::{QUAT, RATE, ROTOR};
use model::nonlinear::{
    EulerSequence, NONLINEAR_STATES, NonlinearModel, NonlinearState, OrbitSample, ReferenceFrame,
    Thrusters,
};
use model::states::{P, PHI, THETA};
use nalgebra::{Matrix3, SVector, Vector3};
use orbit::Orbit;
use scenario::{Fault, OrbitPreset, SystemSpec};
use serde::Serialize;

/// Attitude error beyond which a run is stopped as diverged, degrees (a hundred times the
/// budget; the small-angle sensing and the pointing figures mean nothing beyond it).
pub const DIVERGED_DEG: f64 = 5.0;

/// Most RK4 steps in one run (1e9 steps is 5.5 hours at 20 ns a step... bounded work): 30
/// Molniya orbits at 0.02 s are 6.5e7.
pub const MAX_STEPS: f64 = 1e9;

/// Half-width of the window in which a precession pulse is fired against the nutation it
/// meets, degrees: the residual nutation of a pulse pair is at most 2 sin(w/2) of one pulse's
/// (0.35 for 20°), and the window is open 2w/360 = 11 % of a nutation cycle, so a pulse waits a
/// few rotor revolutions at most.
pub const NUTATION_PHASE_WINDOW_DEG: f64 = 20.0;

/// DANDE's share of the symmetric voltage room min(V_max − e0, V_max + e0) around the stationary
/// voltage e0: its band-pass output is clipped to ±0.8 of it before the pitch command is added.
/// Clipped symmetrically, a saturated DANDE still gives no mean torque (the drive's own limits
/// are asymmetric about e0 = 7.79 V, −35.8/+20.2 V at 28 V, and clipping there rectifies the
/// nutation-frequency command into a pitch torque: 0.27° of E–W error after a 0.025° nutation
/// in the first runs); the remaining 20 % keeps the pitch loop's authority.
pub const DANDE_SHARE: f64 = 0.8;

/// While DANDE is on, a precession pulse waits until the nutation is below this fraction of the
/// nutation one minimum angular impulse bit gives (0.0124° at the defaults, so 1.24e−4°): each
/// pulse is then an isolated disturbance that DANDE damps (ln 100 / 0.2 = 23 s between the pulses
/// of a manoeuvre; the roll drifts 1e−3° per orbit, so the wait costs nothing), and no pulse
/// lands on a nutation DANDE is still damping. Without the wait the start-up manoeuvre fired
/// between 6 and 8 s and between 14 and 16 s into the initial 0.01° and the nutation 2 % time was 37.3 s instead of the
/// design's 19.6 s (docs/attitude-system.md §4). 1 % sits above the DANDE-damped residue the
/// I_YZ coupling leaves (< 1e−4°, `crates/sim/tests/system_flight.rs`) and below the 2 % level
/// of the initial nutation (2e−4°).
pub const QUIET_NUTATION_FRACTION_OF_BIT: f64 = 0.01;

/// One evaluation case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SystemCase {
    /// The orbit.
    pub orbit: OrbitPreset,
    /// The fault (at `[system.faults] at_s`).
    pub fault: Fault,
    /// Duration, s (`None`: `[system.evaluation] orbits` orbits).
    pub duration_s: Option<f64>,
}

/// Pointing after the transient.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SystemPointing {
    /// The budget, degrees.
    pub budget_deg: f64,
    /// Max |roll| after the transient, degrees.
    pub ns_after_transient_max_abs_deg: f64,
    /// Max |pitch| after the transient, degrees.
    pub ew_after_transient_max_abs_deg: f64,
    /// Both within the budget.
    pub within_budget_after_transient: bool,
    /// The transient excluded, s.
    pub transient_s: f64,
}

/// What the thrusters did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct ThrusterUse {
    /// Total impulse, N·s.
    pub impulse_n_s: f64,
    /// Pulses fired.
    pub pulses: u64,
    /// Of which ANC pulses.
    pub anc_pulses: u64,
    /// Precession manoeuvres started.
    pub manoeuvres: u64,
    /// Propellant, kg.
    pub propellant_kg: f64,
    /// Impulse per day, N·s/day.
    pub impulse_per_day_n_s: f64,
}

/// Nutation figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NutationFigures {
    /// Initial nutation angle, degrees.
    pub initial_deg: f64,
    /// The 2 % time of the initial nutation: the last time before the end of the transient and
    /// before the first thruster pulse (a pulse is a new nutation disturbance) at which the
    /// nutation exceeded 2 % of the initial, s (`None`: still above it then).
    pub settling_2pct_s: Option<f64>,
    /// The nutation damping time: as `settling_2pct_s` for 1/e of the initial, s.
    pub damping_time_1e_s: Option<f64>,
    /// The longest 2 % time of a pulse's nutation while DANDE is on: over the pulses, the time
    /// from the pulse to the last time the nutation exceeded 2 % of its largest value since the
    /// pulse (until the next pulse or the end), s (`None`: no such pulse settled).
    pub after_pulse_2pct_max_s: Option<f64>,
    /// Max nutation angle after the transient, degrees.
    pub after_transient_max_deg: f64,
    /// Max nutation angle over the run, degrees.
    pub max_deg: f64,
}

/// One recorded sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SystemSample {
    /// Time, s.
    pub t_s: f64,
    /// Roll (N–S), degrees.
    pub roll_deg: f64,
    /// Pitch (E–W), degrees.
    pub pitch_deg: f64,
    /// Nutation angle, degrees.
    pub nutation_deg: f64,
    /// δe, V.
    pub delta_e_v: f64,
    /// Cumulative thruster impulse, N·s.
    pub impulse_n_s: f64,
}

/// The drive's commands over a flight from the fault time `[system.faults] at_s` on, before the
/// drive's clips: every DANDE band-pass output and every δe (pitch plus clipped DANDE) the
/// control law formed, at the steps and at every RK4 stage. What decides whether a saturated
/// drive would have changed the flight ([`crate::SystemStudy::run_with_saturated`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CommandRange {
    /// Largest |DANDE output| before its clip, V (NaN if one was NaN).
    pub dande_max_abs_v: f64,
    /// Smallest δe before the drive's clip, V (NaN if one was NaN).
    pub delta_e_min_v: f64,
    /// Largest δe before the drive's clip, V (NaN if one was NaN).
    pub delta_e_max_v: f64,
}

impl CommandRange {
    /// No command yet.
    const EMPTY: Self = Self {
        dande_max_abs_v: 0.0,
        delta_e_min_v: f64::INFINITY,
        delta_e_max_v: f64::NEG_INFINITY,
    };

    /// Widens `bound` to `v` (a NaN makes the bound NaN, and it stays NaN).
    #[inline]
    fn widen(bound: &mut f64, v: f64, beyond: impl Fn(f64, f64) -> bool) {
        if !bound.is_nan() && (v.is_nan() || beyond(v, *bound)) {
            *bound = v;
        }
    }

    #[inline]
    fn observe(&mut self, dande_v: Option<f64>, delta_e_v: f64) {
        if let Some(d) = dande_v {
            Self::widen(&mut self.dande_max_abs_v, d.abs(), |v, b| v > b);
        }
        Self::widen(&mut self.delta_e_min_v, delta_e_v, |v, b| v < b);
        Self::widen(&mut self.delta_e_max_v, delta_e_v, |v, b| v > b);
    }

    /// Whether every command lies strictly inside the clips of a drive saturated at `limit_v`
    /// (so those clips return each command unchanged, and no time counts as saturated):
    /// |DANDE| ≤ `DANDE_SHARE` (limit − |e0|) and −limit − e0 < δe < limit − e0.
    pub fn within_saturated(&self, limit_v: f64, e0_v: f64) -> bool {
        let dande_limit = DANDE_SHARE * (limit_v - e0_v.abs()).max(0.0);
        self.dande_max_abs_v <= dande_limit
            && self.delta_e_min_v > -limit_v - e0_v
            && self.delta_e_max_v < limit_v - e0_v
    }
}

/// The result of one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SystemResult {
    /// The case.
    pub case: SystemCase,
    /// Orbit period, s.
    pub period_s: f64,
    /// Perigee altitude, km.
    pub perigee_altitude_km: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Orbits simulated.
    pub orbits: f64,
    /// Pointing.
    pub pointing: SystemPointing,
    /// Nutation.
    pub nutation: NutationFigures,
    /// Thrusters.
    pub thrusters: ThrusterUse,
    /// Peak armature voltage |e0 + δe|, V.
    pub max_abs_voltage_v: f64,
    /// Peak |δe|, V.
    pub max_abs_delta_e_v: f64,
    /// The armature-voltage limit in force at the start, V.
    pub voltage_limit_v: f64,
    /// Time spent with the armature voltage at its limit, s.
    pub saturated_s: f64,
    /// Whether the run stopped on a non-finite state or an attitude error beyond
    /// [`DIVERGED_DEG`].
    pub diverged: bool,
    /// When, s.
    pub diverged_at_s: Option<f64>,
    /// RK4 steps taken.
    pub steps: u64,
    /// The drive's commands from the fault time on, before their clips (`None`: the flight
    /// ended before the fault time). Not written out.
    #[serde(skip)]
    pub commands_after_fault_time: Option<CommandRange>,
    /// Samples every `output_step_s`.
    #[serde(skip)]
    pub samples: Vec<SystemSample>,
}

/// The ODE of the closed system (module docs); the logic's decisions are held in its fields.
struct SystemOde {
    model: NonlinearModel,
    seq: EulerSequence,
    orbit: OrbitCache,
    pitch: RealisedCompensator,
    dande: RealisedCompensator,
    thrusters: Thrusters,
    dande_on: bool,
    stuck_delta_e_v: Option<f64>,
    delta_e_min_v: f64,
    delta_e_max_v: f64,
    dande_limit_v: f64,
    theta_error_rad: f64,
    r_error_rad_s: f64,
    pulse_sign: f64,
    /// The commands from the fault time on (`None` before it).
    commands: Option<CommandRange>,
}

const XC: usize = NONLINEAR_STATES;
const CHI: usize = NONLINEAR_STATES + 3;
const DIM: usize = NONLINEAR_STATES + 4;

fn plant(x: &[f64]) -> NonlinearState {
    let mut p = [0.0; NONLINEAR_STATES];
    p.copy_from_slice(&x[..NONLINEAR_STATES]);
    p
}

fn body_from_inertial(x: &NonlinearState) -> Matrix3<f64> {
    inertial_from_body(&[x[QUAT], x[QUAT + 1], x[QUAT + 2], x[QUAT + 3]]).transpose()
}

impl SystemOde {
    /// (θ sensed, r sensed, δe applied) at `x`; from the fault time on, the commands before
    /// their clips widen [`SystemOde::commands`].
    #[inline]
    fn control(
        &mut self,
        x: &[f64],
        pl: &NonlinearState,
        c_bi: &Matrix3<f64>,
        o: &OrbitSample,
    ) -> (f64, f64, f64) {
        let theta = sensed_value(SensedState::Theta, &self.model, pl, c_bi, o, self.seq)
            + self.theta_error_rad;
        let r = pl[RATE + 2] + self.r_error_rad_s;
        let de = match self.stuck_delta_e_v {
            Some(v) => v,
            None => {
                let mut de = self.pitch.feedback_v(&x[XC..XC + 1], theta);
                let mut dande = None;
                if self.dande_on {
                    let d = self.dande.feedback_v(&x[XC + 1..XC + 3], r);
                    dande = Some(d);
                    de += d.clamp(-self.dande_limit_v, self.dande_limit_v);
                }
                if let Some(c) = self.commands.as_mut() {
                    c.observe(dande, de);
                }
                de.clamp(self.delta_e_min_v, self.delta_e_max_v)
            }
        };
        (theta, r, de)
    }
}

impl OdeSystem for SystemOde {
    fn dim(&self) -> usize {
        DIM
    }

    #[inline]
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let pl = plant(x);
        let o = *self.orbit.at(t);
        let c_bi = body_from_inertial(&pl);
        let (theta, r, de) = self.control(x, &pl, &c_bi, &o);
        let (ext, axial) = if self.pulse_sign != 0.0 {
            self.thrusters.torque_nm(self.pulse_sign, x[CHI])
        } else {
            (Vector3::zeros(), 0.0)
        };
        let f = self.model.rhs_with_torques(&pl, &c_bi, &o, de, &ext, axial);
        dx[..NONLINEAR_STATES].copy_from_slice(&f);
        self.pitch
            .state_rate(&x[XC..XC + 1], theta, &mut dx[XC..XC + 1]);
        self.dande
            .state_rate(&x[XC + 1..XC + 3], r, &mut dx[XC + 1..XC + 3]);
        dx[CHI] = pl[ROTOR];
    }
}

/// A small deterministic Gaussian generator (xorshift64* and Box–Muller), so that runs repeat.
struct Noise {
    state: u64,
}

impl Noise {
    fn new(seed: u64) -> Self {
        Self {
            state: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
        }
    }
    fn uniform(&mut self) -> f64 {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        let v = self.state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((v >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn gaussian(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The orbit of a case.
pub fn case_orbit(preset: OrbitPreset) -> Result<Orbit, SimError> {
    preset.orbit().map_err(|e| SimError::InvalidArgument {
        what: "orbit",
        expected: "a valid orbit preset",
        found: e.to_string(),
    })
}

/// A pending pulse: thruster sense, steps left.
#[derive(Debug, Clone, Copy)]
struct Pulse {
    sign: f64,
    steps_left: u64,
}

/// Firing-phase tracker of one thruster: the previous wrapped difference between the pulse
/// centre's rotor angle and the firing angle.
#[derive(Debug, Clone, Copy, Default)]
struct Phase {
    prev: Option<f64>,
}

impl Phase {
    /// Whether the difference `d` (wrapped to (−π, π]) crossed zero since the last call.
    fn crossed(&mut self, d: f64) -> bool {
        let hit = matches!(self.prev, Some(p) if p.signum() != d.signum() && (p - d).abs() < 1.0);
        self.prev = Some(d);
        hit
    }
    fn reset(&mut self) {
        self.prev = None;
    }
}

/// The 2 % time of one pulse's nutation ([`NutationFigures::after_pulse_2pct_max_s`]).
#[derive(Debug, Clone, Copy)]
struct PulseSettling {
    fired_s: f64,
    peak_deg: f64,
    last_above_s: f64,
    above: bool,
}

impl PulseSettling {
    fn new(fired_s: f64) -> Self {
        Self {
            fired_s,
            peak_deg: 0.0,
            last_above_s: fired_s,
            above: true,
        }
    }
    fn observe(&mut self, t: f64, nut_deg: f64) {
        self.peak_deg = self.peak_deg.max(nut_deg);
        self.above = nut_deg > 0.02 * self.peak_deg;
        if self.above {
            self.last_above_s = t;
        }
    }
    /// The pulse's 2 % time, if its nutation was below 2 % of its peak at the last sample.
    fn settled_s(self) -> Option<f64> {
        (!self.above).then_some(self.last_above_s - self.fired_s)
    }
}

fn max_opt(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, None) => x,
        (None, y) => y,
    }
}

fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// Flies the validated `study` ([`crate::study::system`]), keeping a sample every
/// `output_step_s` when `keep_samples`.
pub(crate) fn fly(study: &SystemStudy, keep_samples: bool) -> SystemResult {
    let spec: &SystemSpec = &study.spec;
    let ev = &spec.evaluation;
    let case = &study.case;
    let orbit = study.orbit;
    let period_s = orbit.period_s();
    let duration_s = study.duration_s;
    let h = ev.step_s;
    let n_steps = study.n_steps;
    let params = &study.params;
    let model = &study.model;
    let e0 = model.nominal_voltage_v();
    let limit = spec.motor_voltage_limit_v;
    let th = spec.thrusters;
    let seq = EulerSequence::Euler321;
    let frame = ReferenceFrame::Lvlh;
    let mut sys = SystemOde {
        model: model.clone(),
        seq,
        orbit: OrbitCache::new(orbit, frame),
        pitch: study.pitch.clone(),
        dande: study.dande.clone(),
        thrusters: th,
        dande_on: true,
        stuck_delta_e_v: None,
        delta_e_min_v: -limit - e0,
        delta_e_max_v: limit - e0,
        dande_limit_v: DANDE_SHARE * (limit - e0.abs()),
        theta_error_rad: 0.0,
        r_error_rad_s: 0.0,
        pulse_sign: 0.0,
        commands: None,
    };
    // Initial state: roll and pitch errors, nutation as a transverse rate p0 = ν0 |H| / J_x,
    // plus the study's offset.
    let jx = params.jx_kgm2();
    let jz = params.jz_kgm2();
    let h_nom =
        params.jy_total_kgm2() * params.mean_motion_rad_s() + params.rotor_momentum_rel_nms();
    let mut lin = SVector::<f64, 7>::zeros();
    lin[P] = ev.initial_nutation_deg.to_radians() * h_nom / jx;
    lin[PHI] = ev.initial_pointing_deg.to_radians();
    lin[THETA] = ev.initial_pointing_deg.to_radians();
    for (k, d) in study.initial_offset.iter().enumerate() {
        lin[k] += d;
    }
    let mut x = vec![0.0; DIM];
    let o0 = *sys.orbit.at(0.0);
    x[..NONLINEAR_STATES].copy_from_slice(&model.state_from_linear(&lin, &o0, seq));
    let mut rk = FixedRk::rk4(DIM);
    let mut noise = Noise::new(spec.sensors.seed);
    let (earth_bias, earth_sd) = (
        spec.sensors.earth_bias_deg.to_radians(),
        spec.sensors.earth_noise_deg.to_radians(),
    );
    let (rate_bias, rate_sd) = (spec.sensors.rate_bias_rad_s, spec.sensors.rate_noise_rad_s);
    let deg = f64::to_degrees;
    let nutation_of = |pl: &NonlinearState, hb: &Vector3<f64>| {
        (jx * pl[RATE]).hypot(jz * pl[RATE + 2]) / hb.norm()
    };
    let mut out = SystemResult {
        case: *case,
        period_s,
        perigee_altitude_km: orbit.perigee_altitude_km(),
        duration_s,
        orbits: duration_s / period_s,
        pointing: SystemPointing {
            budget_deg: POINTING_BUDGET_DEG,
            ns_after_transient_max_abs_deg: 0.0,
            ew_after_transient_max_abs_deg: 0.0,
            within_budget_after_transient: false,
            transient_s: ev.transient_s,
        },
        nutation: NutationFigures {
            initial_deg: 0.0,
            settling_2pct_s: None,
            damping_time_1e_s: None,
            after_pulse_2pct_max_s: None,
            after_transient_max_deg: 0.0,
            max_deg: 0.0,
        },
        thrusters: ThrusterUse::default(),
        max_abs_voltage_v: 0.0,
        max_abs_delta_e_v: 0.0,
        voltage_limit_v: limit,
        saturated_s: 0.0,
        diverged: false,
        diverged_at_s: None,
        steps: 0,
        commands_after_fault_time: None,
        samples: Vec::new(),
    };
    let mut pulse: Option<Pulse> = None;
    let mut manoeuvring = false;
    let mut phases = [Phase::default(), Phase::default()];
    let mut impulse = 0.0;
    let mut last_above_2pct: Option<f64> = Some(0.0);
    let mut last_above_1e: Option<f64> = Some(0.0);
    // Whether the nutation was above 2 % (1/e) of the initial at the last step counted (the
    // last before the first pulse or the end of the transient): then it never settled.
    let (mut above_2pct, mut above_1e) = (true, true);
    let mut after_pulse: Option<PulseSettling> = None;
    let sample_every = ((ev.output_step_s / h).round() as u64).max(1);
    let quantum_steps = (th.quantum_s / h).round();
    let mut fault_done = case.fault == Fault::None;
    let w_max_s = |omega: f64| {
        spec.spin_axis.max_pulse_fraction_of_spin * std::f64::consts::TAU / omega.abs()
    };
    for k in 0..=n_steps {
        let t = k as f64 * h;
        if sys.commands.is_none() && t >= spec.faults.at_s {
            sys.commands = Some(CommandRange::EMPTY);
        }
        // Faults.
        if !fault_done && t >= spec.faults.at_s {
            fault_done = true;
            match case.fault {
                Fault::DandeFails => sys.dande_on = false,
                Fault::MotorStuck => {
                    let pl = plant(&x);
                    let o = *sys.orbit.at(t);
                    let (_, _, de) = sys.control(&x, &pl, &body_from_inertial(&pl), &o);
                    sys.stuck_delta_e_v = Some(de);
                    sys.dande_on = false;
                }
                Fault::MotorSaturated => {
                    let l = spec.faults.saturated_limit_v.min(limit);
                    sys.delta_e_min_v = -l - e0;
                    sys.delta_e_max_v = l - e0;
                    sys.dande_limit_v = DANDE_SHARE * (l - e0.abs()).max(0.0);
                }
                Fault::None => {}
            }
        }
        // Sensors for the coming step.
        sys.theta_error_rad = earth_bias
            + earth_sd
                * if earth_sd > 0.0 {
                    noise.gaussian()
                } else {
                    0.0
                };
        sys.r_error_rad_s =
            rate_bias + rate_sd * if rate_sd > 0.0 { noise.gaussian() } else { 0.0 };
        // Measure.
        let pl = plant(&x);
        if !pl.iter().all(|v| v.is_finite()) {
            out.diverged = true;
            out.diverged_at_s = Some(t);
            break;
        }
        let o = *sys.orbit.at(t);
        let c_bi = body_from_inertial(&pl);
        let c_bs = c_bi * o.eci_from_stability;
        let ang = seq.angles_from_dcm(&c_bs);
        let (roll, pitch) = (deg(ang[0]), deg(ang[1]));
        let hb = model.angular_momentum_body(&pl);
        let nut = nutation_of(&pl, &hb);
        let (_, _, de) = sys.control(&x, &pl, &c_bi, &o);
        if k == 0 {
            out.nutation.initial_deg = deg(nut);
        }
        out.max_abs_delta_e_v = out.max_abs_delta_e_v.max(de.abs());
        if sys.stuck_delta_e_v.is_none()
            && (de <= sys.delta_e_min_v || de >= sys.delta_e_max_v)
            && k < n_steps
        {
            out.saturated_s += h;
        }
        out.max_abs_voltage_v = out.max_abs_voltage_v.max((e0 + de).abs());
        out.nutation.max_deg = out.nutation.max_deg.max(deg(nut));
        if t <= ev.transient_s && out.thrusters.pulses == 0 {
            above_2pct = deg(nut) > 0.02 * out.nutation.initial_deg;
            above_1e = deg(nut) > (-1.0f64).exp() * out.nutation.initial_deg;
            if above_2pct {
                last_above_2pct = Some(t);
            }
            if above_1e {
                last_above_1e = Some(t);
            }
        }
        if let Some(a) = after_pulse.as_mut() {
            a.observe(t, deg(nut));
        }
        if t > ev.transient_s {
            let p = &mut out.pointing;
            p.ns_after_transient_max_abs_deg = p.ns_after_transient_max_abs_deg.max(roll.abs());
            p.ew_after_transient_max_abs_deg = p.ew_after_transient_max_abs_deg.max(pitch.abs());
            out.nutation.after_transient_max_deg =
                out.nutation.after_transient_max_deg.max(deg(nut));
        }
        if keep_samples && (k % sample_every == 0 || k == n_steps) {
            out.samples.push(SystemSample {
                t_s: t,
                roll_deg: roll,
                pitch_deg: pitch,
                nutation_deg: deg(nut),
                delta_e_v: de,
                impulse_n_s: impulse,
            });
        }
        if roll.abs() > DIVERGED_DEG || pitch.abs() > DIVERGED_DEG {
            out.diverged = true;
            out.diverged_at_s = Some(t);
            break;
        }
        if k == n_steps {
            break;
        }
        // Thrusters.
        if pulse.is_some_and(|p| p.steps_left == 0) {
            pulse = None;
        }
        if pulse.is_none() {
            sys.pulse_sign = 0.0;
            let omega = pl[ROTOR];
            let chi = x[CHI];
            let fl = th.effective_thrust_n() * th.moment_arm_m;
            // What to push against, as (direction in the platform's x-z plane, angular impulse).
            let hn = Vector3::new(jx * pl[RATE], 0.0, jz * pl[RATE + 2]);
            let anc_wanted = !sys.dande_on && nut > spec.anc.threshold_deg.to_radians();
            let h_s = c_bs.transpose() * hb / hb.norm();
            let err = h_s.x.hypot(h_s.z);
            if !manoeuvring && h_s.z.abs() > spec.spin_axis.deadband_deg.to_radians() {
                manoeuvring = true;
                out.thrusters.manoeuvres += 1;
            }
            if manoeuvring && err < spec.spin_axis.target_deg.to_radians() {
                manoeuvring = false;
            }
            // A precession pulse adds its angular impulse to the nutation momentum as well as
            // moving H; fired when the nutation it meets points against it (within
            // NUTATION_PHASE_WINDOW_DEG), a pair of pulses half a nutation cycle apart moves H
            // twice and leaves no nutation. While a manoeuvre runs it also does ANC's work.
            let quiet = !sys.dande_on
                || nut < QUIET_NUTATION_FRACTION_OF_BIT * th.min_angular_impulse_nms() / hb.norm();
            let want = if manoeuvring && !quiet {
                None
            } else if manoeuvring {
                let d = c_bs * Vector3::new(-h_s.x, 0.0, -h_s.z);
                let small = hn.norm() < 0.25 * th.min_angular_impulse_nms();
                let phased = d.norm() > 0.0
                    && hn.norm() > 0.0
                    && (-hn).angle(&d) < NUTATION_PHASE_WINDOW_DEG.to_radians();
                (small || phased).then_some((d, err * hb.norm(), false))
            } else if anc_wanted {
                Some((-hn, hn.norm(), true))
            } else {
                None
            };
            match want {
                Some((d, need_nms, is_anc)) if d.norm() > 0.0 => {
                    let a = d.x.atan2(d.z);
                    // A manoeuvre fires minimum pulses (equal pulses pair off exactly); ANC
                    // one pulse of the nutation's size.
                    let w_req = if is_anc {
                        need_nms / fl
                    } else {
                        th.min_on_time_s.min(need_nms / fl)
                    };
                    let w = th
                        .quantised_on_time_s(w_req.min(w_max_s(omega)))
                        .min((w_max_s(omega) / th.quantum_s).floor().max(1.0) * th.quantum_s);
                    if w > 0.0 {
                        for (i, sign) in [1.0, -1.0].into_iter().enumerate() {
                            let fire_at = Thrusters::firing_angle_rad(sign, a);
                            let centre = chi + 0.5 * omega * w;
                            if phases[i].crossed(wrap(centre - fire_at)) {
                                let steps = ((w / th.quantum_s).round() * quantum_steps) as u64;
                                pulse = Some(Pulse {
                                    sign,
                                    steps_left: steps,
                                });
                                sys.pulse_sign = sign;
                                out.thrusters.pulses += 1;
                                let done = after_pulse.take().and_then(PulseSettling::settled_s);
                                out.nutation.after_pulse_2pct_max_s =
                                    max_opt(out.nutation.after_pulse_2pct_max_s, done);
                                if sys.dande_on {
                                    after_pulse = Some(PulseSettling::new(t));
                                }
                                if is_anc {
                                    out.thrusters.anc_pulses += 1;
                                }
                                impulse += th.effective_thrust_n() * w;
                                phases.iter_mut().for_each(Phase::reset);
                                break;
                            }
                        }
                    } else {
                        phases.iter_mut().for_each(Phase::reset);
                    }
                }
                _ => phases.iter_mut().for_each(Phase::reset),
            }
        }
        if let Some(p) = pulse.as_mut() {
            sys.pulse_sign = p.sign;
            p.steps_left = p.steps_left.saturating_sub(1);
        }
        rk.step(&mut sys, t, &mut x, h);
        out.steps += 1;
    }
    let done = after_pulse.take().and_then(PulseSettling::settled_s);
    out.nutation.after_pulse_2pct_max_s = max_opt(out.nutation.after_pulse_2pct_max_s, done);
    out.nutation.settling_2pct_s = last_above_2pct.filter(|_| !above_2pct);
    let p = &mut out.pointing;
    p.within_budget_after_transient = !out.diverged
        && p.ns_after_transient_max_abs_deg <= POINTING_BUDGET_DEG
        && p.ew_after_transient_max_abs_deg <= POINTING_BUDGET_DEG;
    out.thrusters.impulse_n_s = impulse;
    out.thrusters.propellant_kg = th.propellant_kg(impulse);
    out.thrusters.impulse_per_day_n_s = impulse / duration_s * 86_400.0;
    out.nutation.damping_time_1e_s = last_above_1e.filter(|_| !above_1e);
    out.commands_after_fault_time = sys.commands;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_command_range_is_inside_the_saturated_clips_only_strictly_and_never_with_a_nan() {
        let e0 = 7.79;
        let limit = 10.0;
        // The saturated drive: δe in (−17.79, 2.21) V, |DANDE| ≤ 0.8 (10 − 7.79) = 1.768 V.
        let mut c = CommandRange::EMPTY;
        assert!(c.within_saturated(limit, e0), "no command: nothing clipped");
        c.observe(Some(-1.0), -3.0);
        c.observe(None, 2.0);
        assert_eq!(
            (c.dande_max_abs_v, c.delta_e_min_v, c.delta_e_max_v),
            (1.0, -3.0, 2.0)
        );
        assert!(c.within_saturated(limit, e0));
        let mut at_limit = c;
        at_limit.observe(None, limit - e0);
        assert!(
            !at_limit.within_saturated(limit, e0),
            "a command on the clip counts"
        );
        let mut dande = c;
        dande.observe(Some(1.8), 0.0);
        assert!(!dande.within_saturated(limit, e0));
        let mut nan = c;
        nan.observe(Some(f64::NAN), 0.0);
        nan.observe(Some(0.5), 0.0);
        assert!(nan.dande_max_abs_v.is_nan(), "a NaN stays");
        assert!(!nan.within_saturated(limit, e0));
        let mut nan_de = c;
        nan_de.observe(None, f64::NAN);
        assert!(!nan_de.within_saturated(limit, e0));
    }
}
