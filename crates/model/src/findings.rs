//! The audited contradictions of the paper's model, as data (docs/physics.md §4, re-verified).
//!
//! Every number is computed here from the printed matrices ([`crate::paper`]), the reconstructed
//! parameters ([`crate::identify`]) and our models ([`crate::paper_form`],
//! [`crate::consistent`]); none is typed in. Axes: Z_S nadir, Y_S = +orbit normal, X_S = Y_S × Z_S.
//! `relative_difference` is |paper − ours| / max(|paper|, |ours|), in [0, 2] (2 = opposite sign).
//!
//! Verified values (docs/physics.md §4 gives each; §9 lists where the reconstruction note
//! differed):
//! * F1: printed formulas with positive h, b, k give A22 = +9.7138e−4 (anti-damping).
//! * F2: A33 printed −1.1912e−6, structure requires +1.19122e−6; the nutation real part of Eq. 2
//!   moves from −2.6714e−6 to −1.4802e−6.
//! * F3: G_Z/J_z from the printed A35 is −1.0804e−7, from the corrected one +1.0896e−7 (the sign
//!   of the textbook 3n0² I_YZ/J_z = +7.85e−8).
//! * F4: A14, A25, A35 printed vs textbook 3n0²(…): +4.6715e−8, −6.5558e−7, −5.5847e−8.
//! * F5: Eq. 6 has a real pole at +4.8936e−4 s⁻¹; the consistent model has none (largest real
//!   part ≈ 0: the undamped orbital roll–yaw mode ±i n0).
//! * F6, F7: no orbit-rate coupling (A46 = −n0 = −8.6956e−4 s⁻¹ missing) and no roll bias
//!   (−(n0² + 3n0²) I_YZ/J_x = −9.680e−8 rad/s² missing).
//! * F8: the δH_Y = 0 elimination with gravity gradient: the paper form's pitch pair
//!   −4.836e−4 ± 6.547e−4j becomes −4.256e−4 and −2.708e−4 ± 5.988e−4j with δΩ kept.
//! * F9: rotor-rate reading: in orbit the nutation frequency is 3.868568 rad/s with Ω_R0 relative
//!   to the platform, 3.867984 with the rotor's inertial momentum fixed at h (n0 = 0 paper
//!   form: 3.868616). The reconstruction note's "3.86925 against the orbit rate" is the
//!   inertial-fixed reading with the rotor spinning against the orbit rate (docs/physics.md §9);
//!   the relative reading against the orbit rate gives 3.868663
//!   (tests/oracles/dualspin_consistent.json).
//! * F10 (new; the reconstruction note disagreed, docs/physics.md §9): the paper's δn·angle terms
//!   (+δnψ in φ̇, −δnφ in ψ̇) match no Euler sequence; 3-2-1 angles have no δn·φ term in ψ̇
//!   ([`crate::kinematics`]).

use crate::DualspinError;
use crate::consistent::ConsistentModel;
use crate::identify::{A35Reading, identify, identify_from_paper, paper_mean_motion_rad_s};
use crate::modes::{eigenvalues, highest_frequency, most_unstable};
use crate::paper::{EQ2, EQ6};
use crate::paper_form::{PaperElements, PaperGravityGradient};
use crate::params::{GravityGradientCoeffs, ParamValues, PhysicalParams};
use crate::states::{PHI, PSI};
use serde::Serialize;

/// One audited item: what the paper has, what a consistent derivation gives, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    /// Short identifier, `F1` … `F9`.
    pub id: &'static str,
    /// One-line title.
    pub title: &'static str,
    /// What the two values are, with units.
    pub quantity: &'static str,
    /// The paper's value (printed, or its printed formula evaluated).
    pub paper_value: f64,
    /// Our value.
    pub our_value: f64,
    /// |paper − ours| / max(|paper|, |ours|); 0 when both are zero.
    pub relative_difference: f64,
    /// Why ours differs.
    pub explanation: &'static str,
}

impl std::fmt::Display for Finding {
    /// One line: `F2 A33 has the wrong sign — A33 (1/s): paper -1.1912e-6, ours 1.1912e-6
    /// (relative difference 2.000)`; the explanation is left to the caller.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {} — {}: paper {:.5e}, ours {:.5e} (relative difference {:.3})",
            self.id,
            self.title,
            self.quantity,
            self.paper_value,
            self.our_value,
            self.relative_difference
        )
    }
}

fn finding(
    id: &'static str,
    title: &'static str,
    quantity: &'static str,
    paper_value: f64,
    our_value: f64,
    explanation: &'static str,
) -> Finding {
    let scale = paper_value.abs().max(our_value.abs());
    let relative_difference = if scale == 0.0 {
        0.0
    } else {
        (paper_value - our_value).abs() / scale
    };
    Finding {
        id,
        title,
        quantity,
        paper_value,
        our_value,
        relative_difference,
        explanation,
    }
}

/// Computes all findings for the reconstructed Palapa B2R parameters and the printed matrices.
pub fn findings() -> Result<Vec<Finding>, DualspinError> {
    let id = identify_from_paper()?;
    let p = id.params;
    let n0 = paper_mean_motion_rad_s();
    let w2 = n0 * n0;
    let printed_formulas = PaperElements::from_printed_formulas(&p);
    let ours_no_gg = PaperElements::from_params(&p, PaperGravityGradient::None);
    let textbook =
        PaperElements::from_params(&p, PaperGravityGradient::Textbook { w2_rad2_s2: w2 });
    let printed_a35 = identify(&EQ6, n0, A35Reading::AsPrinted)?;
    let consistent = ConsistentModel::new(&p).circular();
    let slow_pair_im = |ev: Vec<lti::Complex64>| {
        ev.iter()
            .filter(|z| z.im > 0.0 && z.im < 0.1)
            .map(|z| z.im)
            .fold(0.0, f64::max)
    };
    let inertial_fixed = inertial_fixed_reading(&p)?;
    // F8 isolates the rotor elimination: both models with gravity gradient (w2 = n0²) but without
    // the orbit-rate terms (n0 = 0 in the gyroscopic and kinematic entries).
    let gg_only = ConsistentModel::new(&p.with_mean_motion(0.0)?).a(w2, 0.0);

    Ok(vec![
        finding(
            "F1",
            "Printed element formulas have the wrong overall sign",
            "A22 (1/s) from the printed formula vs our formula, both with positive h, N/R_dc, k",
            printed_formulas.a22,
            ours_no_gg.a22,
            "The gyroscopic group (A13, A21, A31) and the motor group (A22, A23, A32, A33, B21, \
             B31) are printed with the opposite sign to the physics: with positive rotor momentum, \
             motor gain and back-EMF damping they give A22 > 0, i.e. anti-damping of the spin-axis \
             rate. The printed numbers need h < 0, N/R_dc < 0, k < 0. Our formulas (paper_form) \
             derive J_x p' = h r and the platform reaction -dT_m = k dOmega - b de.",
        ),
        finding(
            "F2",
            "A33 has the wrong sign",
            "A33 (1/s)",
            EQ2.a33,
            id.a33_predicted,
            "Eliminating dOmega gives A33/A23 = A32/A22 = B31/B21 = -I_YZ/J_z; the printed \
             numbers give -0.034627, -0.034626 and +0.034626. A33 = +I_YZ^2 k/(I_S Delta) is \
             positive for any sign of I_YZ when k > 0, so A33 should be +1.1912e-6.",
        ),
        finding(
            "F2b",
            "Nutation damping with A33 corrected",
            "real part of the nutation eigenvalue of Eq. 2 (1/s)",
            highest_frequency(&EQ2.a_matrix(0.0)).re,
            highest_frequency(&ours_no_gg.a_matrix(0.0)).re,
            "The A33 sign error overstates the open-loop nutation damping by 80 %; the frequency \
             (3.8686 rad/s) is unchanged.",
        ),
        finding(
            "F3",
            "A35 typo",
            "G_Z/J_z (1/s^2) identified with A35 as printed vs corrected",
            printed_a35.params.paper_gg().gz_nm_per_rad,
            p.paper_gg().gz_nm_per_rad,
            "The printed A35 = I_YZ/Delta G_Y - (-I_Y/Delta) G_Z has a doubled minus; inverting \
             M = [[I_Y, I_YZ], [I_YZ, J_z]] gives (I_YZ G_Y - I_Y G_Z)/Delta. Read as printed, the \
             identified G_Z is negative, against the textbook G_Z = 3 n0^2 I_YZ > 0.",
        ),
        finding(
            "F4a",
            "Gravity-gradient roll entry disagrees with the textbook",
            "A14 (1/s^2)",
            EQ6.a14,
            textbook.a14,
            "Textbook A14 = 3 n0^2 (J_z - I_Y - I_S)/J_x with the total spin-axis inertia, n0 = \
             2 pi/7225.67 s. Printed: -6.19e-7 (G_X = 0.885 n0^2 J_z); textbook: +4.67e-8. No \
             single scale factor, sign flip or platform-only inertia reconciles A14, A25, A35.",
        ),
        finding(
            "F4b",
            "Gravity-gradient pitch entry disagrees with the textbook",
            "A25 (1/s^2)",
            EQ6.a25,
            textbook.a25,
            "Textbook A25 = 3 n0^2 [J_z (J_z - J_x) + I_YZ^2]/Delta < 0 (restoring, J_x > J_z); \
             the printed value is positive (destabilising).",
        ),
        finding(
            "F4c",
            "Gravity-gradient yaw entry disagrees with the textbook",
            "A35 (1/s^2)",
            EQ6.a35,
            textbook.a35,
            "Textbook A35 = 3 n0^2 I_YZ (J_x - J_z - I_Y)/Delta.",
        ),
        finding(
            "F5",
            "Eq. 6 diverges in pitch, against the paper's own claim",
            "largest real part of the open-loop eigenvalues (1/s): Eq. 6 vs consistent 7-state",
            most_unstable(&EQ6.a_matrix(0.0)).re,
            most_unstable(&consistent.a).re,
            "The printed A25 > 0 makes a real pole at +4.89e-4 1/s (e-folding 34 min), \
             contradicting both physics (J_x > J_z: gravity gradient stabilises pitch) and the \
             paper's statement that gravity gradient stabilises the longitudinal motion. The \
             consistent model has no divergence: its slow modes are damped by the motor and the \
             orbital roll-yaw mode is undamped (+-i n0).",
        ),
        finding(
            "F6",
            "Missing orbit-rate coupling in the kinematics",
            "A46 = d(phi')/d(psi) (1/s) in a circular orbit",
            EQ6.a_matrix(0.0)[(PHI, PSI)],
            consistent.a[(PHI, PSI)],
            "phi' = p - nu_dot psi and psi' = r + nu_dot phi with nu_dot = n0 - dn; the paper keeps \
             only the dn parts, so in a circular orbit its stability axes are inertial in roll \
             and yaw. Rows 1-3 also lack the n0 gyroscopic terms (-2 I_YZ n0 q/J_x, ...). The \
             consistent model has the orbital roll-yaw mode at +-i n0.",
        ),
        finding(
            "F7",
            "Missing roll torque bias",
            "constant term of p' (rad/s^2)",
            0.0,
            consistent.bias[0],
            "At the nominal H0 = (0, J_y n0 + h, I_YZ n0), so omega0 x H0 and the gravity-gradient \
             torque at zero attitude give p' = -(n0^2 + 3 mu/R^3) I_YZ/J_x: an affine term the \
             linear model must carry (ConsistentModel::bias) and a small steady roll offset.",
        ),
        finding(
            "F8",
            "Rotor elimination by dH_Y = 0 is invalid with gravity gradient",
            "frequency of the slow pitch pair (rad/s), gravity gradient without orbit-rate \
             terms: paper form (textbook G, dOmega eliminated) vs 7-state (dOmega kept)",
            slow_pair_im(eigenvalues(&textbook.a_matrix(0.0))),
            slow_pair_im(eigenvalues(&gg_only)),
            "dH_Y/dt = T_y = 3 w2 (J_z - J_x) theta is not zero, so dOmega must stay a state. With \
             it, the pitch pair -4.84e-4 +- 6.55e-4j of the paper form becomes a real pole \
             -4.26e-4 and a pair -2.71e-4 +- 5.99e-4j (the same slow modes as the full \
             consistent model in orbit).",
        ),
        finding(
            "F9",
            "Which rotor rate is Omega_R0",
            "nutation frequency in orbit (rad/s): inertial rotor momentum fixed vs relative rate",
            highest_frequency(&inertial_fixed).im,
            highest_frequency(&consistent.a).im,
            "The paper's n0 -> 0 reduction cannot tell the readings apart; in orbit they differ by \
             about I_S n0/J_t. We take Omega_R0 relative to the platform (what the despin motor \
             measures and what the back-EMF depends on): h = I_S Omega_R0.",
        ),
        finding(
            "F10",
            "The paper's drift-rate kinematics match no Euler sequence",
            "coefficient of dn*phi in psi' (dimensionless): paper Eq. 1 vs 3-2-1 angles",
            dn_phi_coefficient_in_psi_rate(|dn| EQ6.a_matrix(dn)),
            dn_phi_coefficient_in_psi_rate(|dn| ConsistentModel::new(&p).a(w2, n0 - dn)),
            "theta' = q + dn is zeroth order, so the Euler-rate kinematics add dn*angle products \
             whose coefficients depend on the sequence: 3-2-1 gives phi' = p - nu_dot psi, psi' = \
             r + n0 phi; 1-2-3 gives p - n0 psi, r + nu_dot phi; pitch-first 2-1-3 gives n0 in \
             both. The paper's (and the reconstruction note's, docs/physics.md §9) nu_dot in both \
             rows is the linearised-DCM approximation. The products are second order but dn reaches 0.53 n0 at e = 0.2, so \
             a time-varying model must use the simulation's angles (model::AttitudeAngles).",
        ),
    ])
}

/// ∂(ψ̇)/∂φ per unit δn, by a central difference in δn of an exactly affine function (exact up to
/// rounding).
fn dn_phi_coefficient_in_psi_rate<const N: usize>(
    a_of_dn: impl Fn(f64) -> nalgebra::SMatrix<f64, N, N>,
) -> f64 {
    let h = 1e-4;
    (a_of_dn(h)[(PSI, PHI)] - a_of_dn(-h)[(PSI, PHI)]) / (2.0 * h)
}

/// The circular-orbit A for the alternative reading: rotor inertial momentum I_S (Ω + n0) = h.
fn inertial_fixed_reading(
    p: &PhysicalParams,
) -> Result<crate::consistent::ConsistentA, DualspinError> {
    let v = *p.values();
    let rel = crate::params::rotor_rate_rel_from_inertial_momentum(
        p.rotor_momentum_rel_nms(),
        v.is_rotor_kgm2,
        v.mean_motion_rad_s,
    );
    let q = PhysicalParams::new(ParamValues {
        rotor_rate_rel_platform_rad_s: rel,
        paper_gg: GravityGradientCoeffs::default(),
        ..v
    })?;
    Ok(ConsistentModel::new(&q).circular().a)
}
