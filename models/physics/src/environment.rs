//! The wall, its disturbance and its friction, docs/model.md §3: a pure function of time and
//! tip state, so the environment FMU has no state of its own to integrate.
//!
//! Decisions where docs/model.md §3 leaves room:
//! - The clip at ≥ 0 applies to the wall's own force Fn only; the disturbance d is an
//!   external push added after the clip (with A > B it can pull, as the user asked).
//! - `normal` (the FMU's `force.normal`) is Fn + d whenever d applies, so with
//!   gating = always it reads d in free space.
//! - Friction needs a surface: Ft acts only while δ > 0, and its normal load
//!   Fn + d is taken as ≥ 0, so friction only ever dissipates.

use nalgebra::Vector2;

pub use crate::contact::ContactOutput;
use crate::contact::{ContactMode, Friction, Guards, NormalLaw, contact_output};
use crate::math;

fmi_values::choice_enum! {
    /// Constitutive law of the wall's normal force (`wall.model`).
    #[derive(Default)]
    pub enum WallModel {
        /// Free space: the wall exerts no force (δ and the in-contact flag are still
        /// reported, so a contact-gated disturbance still acts for δ > 0).
        None = 0 => "none",
        /// Spring: K δ.
        Elastic = 1 => "elastic",
        /// Spring and damper in parallel, the paper's Eq. (9): K δ + D δ̇.
        #[default]
        KelvinVoigt = 2 => "kelvin-voigt",
        /// Nonlinear spring and penetration-scaled damper: K δⁿ + λ δⁿ δ̇.
        HuntCrossley = 3 => "hunt-crossley",
    }
}

fmi_values::choice_enum! {
    /// When the normal disturbance acts (`disturbance.gating`).
    #[derive(Default)]
    pub enum DisturbanceGating {
        /// Only while the tip penetrates the wall: it acts at the contact interface.
        #[default]
        Contact = 0 => "only while in contact",
        /// At all times, in free space too.
        Always = 1 => "always",
    }
}

/// Normal disturbance d(t) = A sin(2π t / T + φ) + B, the paper's Eq. (10); it pushes
/// the tool out of the wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disturbance {
    /// `disturbance.enabled`.
    pub enabled: bool,
    /// A, `disturbance.A` (N).
    pub amplitude: f64,
    /// B, `disturbance.B` (N).
    pub offset: f64,
    /// T, `disturbance.T` (s).
    pub period: f64,
    /// φ, `disturbance.phi` (rad).
    pub phase: f64,
    /// `disturbance.gating`.
    pub gating: DisturbanceGating,
}

impl Default for Disturbance {
    /// docs/model.md §3 values, switched off as in the fixed-environment runs.
    fn default() -> Self {
        Self {
            enabled: false,
            amplitude: 10.0,
            offset: 50.0,
            period: 22.0,
            phase: 0.0,
            gating: DisturbanceGating::Contact,
        }
    }
}

/// Parameters of the environment FMU (docs/model.md §3, names in §10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentParams {
    /// `wall.model`.
    pub model: WallModel,
    /// Wall surface x (m), `wall.x`; the wall occupies x > `wall_x`.
    pub wall_x: f64,
    /// K_env (N/m, or N/mⁿ for hunt-crossley), `wall.k`.
    pub k: f64,
    /// D_env (N·s/m), `wall.d`, used by kelvin-voigt.
    pub d: f64,
    /// Hunt-crossley exponent n, `wall.n`.
    pub n: f64,
    /// Hunt-crossley damping λ (N·s/mⁿ⁺¹), `wall.lambda`.
    pub lambda: f64,
    /// The normal disturbance.
    pub disturbance: Disturbance,
    /// Coulomb friction coefficient μ, `friction.mu`.
    pub mu: f64,
    /// Tangential speed (m/s) over which friction's tanh saturates, `friction.vEps`.
    pub v_eps: f64,
}

impl Default for EnvironmentParams {
    /// docs/model.md §3 defaults (the paper's Table III wall, no disturbance, no friction).
    fn default() -> Self {
        Self {
            model: WallModel::KelvinVoigt,
            wall_x: 0.5,
            k: 1e6,
            d: 1e2,
            n: 1.5,
            lambda: 0.0,
            disturbance: Disturbance::default(),
            mu: 0.0,
            v_eps: 1e-3,
        }
    }
}

/// The least look-ahead (m) of the free-space Hunt–Crossley chord of [`EnvironmentParams::law`]:
/// a tip at rest or moving away still gets a finite stiffness should it touch.
pub const HUNT_CROSSLEY_MIN_CHORD: f64 = 1e-6;

impl EnvironmentParams {
    /// d(t) (N) if the disturbance is enabled, else 0, regardless of contact: the
    /// gating is applied by [`Self::contact`].
    pub fn disturbance_at(&self, t: f64) -> f64 {
        let d = &self.disturbance;
        if d.enabled {
            d.amplitude * math::sin(std::f64::consts::TAU * t / d.period + d.phase) + d.offset
        } else {
            0.0
        }
    }

    /// The wall's own normal force at penetration δ and rate δ̇, unclipped. Outside the
    /// wall it is the law's smooth continuation (a Hunt–Crossley δⁿ is 0 there), which
    /// an integrator holding the pushing branch over a step evaluates.
    #[inline]
    pub fn push(&self, penetration: f64, rate: f64) -> f64 {
        match self.model {
            WallModel::None => 0.0,
            WallModel::Elastic => self.k * penetration,
            WallModel::KelvinVoigt => self.k * penetration + self.d * rate,
            WallModel::HuntCrossley => {
                math::powf(penetration.max(0.0), self.n) * (self.k + self.lambda * rate)
            }
        }
    }

    /// The guards of the contact mode at a tip x and normal speed vx.
    #[inline]
    pub fn guards(&self, tip_x: f64, tip_vx: f64) -> Guards {
        let penetration = tip_x - self.wall_x;
        Guards {
            penetration,
            push: self.push(penetration, tip_vx),
        }
    }

    fn friction(&self) -> Friction {
        Friction {
            mu: self.mu,
            v_eps: self.v_eps,
        }
    }

    /// The force on the tool for a tip at `tip_position` moving at `tip_velocity`
    /// (world frame, docs/model.md §1) at time `t`.
    pub fn contact(
        &self,
        t: f64,
        tip_position: Vector2<f64>,
        tip_velocity: Vector2<f64>,
    ) -> ContactOutput {
        self.contact_in(None, t, tip_position, tip_velocity)
    }

    /// [`Self::contact`] in `mode` (the branch an integrator holds over a step), or in the
    /// mode of the guards.
    #[inline]
    pub fn contact_in(
        &self,
        mode: Option<ContactMode>,
        t: f64,
        tip_position: Vector2<f64>,
        tip_velocity: Vector2<f64>,
    ) -> ContactOutput {
        let guards = self.guards(tip_position.x, tip_velocity.x);
        let mode = mode.unwrap_or_else(|| guards.mode());
        let gated = self.disturbance.gating == DisturbanceGating::Contact;
        let applies = self.disturbance.enabled && (mode != ContactMode::Free || !gated);
        let disturbance = if applies { self.disturbance_at(t) } else { 0.0 };
        contact_output(
            mode,
            guards,
            disturbance,
            gated,
            self.friction(),
            tip_velocity,
        )
    }

    /// The affine local model of the law about the tip state at time `t` (docs/model.md
    /// §11.1), valid until the next communication point, `horizon` seconds ahead.
    ///
    /// Exact for the elastic and Kelvin–Voigt walls (c0 = 0, k = K, d = D) and for no
    /// wall. For Hunt–Crossley, Fn = δⁿ (K + λ δ̇): inside the wall the tangent at the
    /// tip's (δ0, δ̇0), k = n δ0ⁿ⁻¹ (K + λ δ̇0), d = λ δ0ⁿ, c0 = Fn(δ0, δ̇0) − k δ0 − d δ̇0;
    /// outside, the chord from the surface to the penetration δc the tip would reach in
    /// `horizon` at its normal speed (at least [`HUNT_CROSSLEY_MIN_CHORD`]),
    /// k = K δcⁿ⁻¹, d = λ δcⁿ, c0 = 0. The disturbance enters as its tangent at `t`.
    pub fn law(
        &self,
        t: f64,
        tip_position: Vector2<f64>,
        tip_velocity: Vector2<f64>,
        horizon: f64,
    ) -> NormalLaw {
        let (c0, k, d) = match self.model {
            WallModel::None => (0.0, 0.0, 0.0),
            WallModel::Elastic => (0.0, self.k, 0.0),
            WallModel::KelvinVoigt => (0.0, self.k, self.d),
            WallModel::HuntCrossley => {
                let delta = tip_position.x - self.wall_x;
                let rate = tip_velocity.x;
                if delta > 0.0 {
                    let dn = math::powf(delta, self.n);
                    let k = self.n * dn / delta * (self.k + self.lambda * rate);
                    let d = self.lambda * dn;
                    (self.push(delta, rate) - k * delta - d * rate, k, d)
                } else {
                    let chord = (rate * horizon).max(HUNT_CROSSLEY_MIN_CHORD);
                    let cn = math::powf(chord, self.n);
                    (0.0, self.k * cn / chord, self.lambda * cn)
                }
            }
        };
        let dist = &self.disturbance;
        let (offset, offset_rate) = if dist.enabled {
            let omega = std::f64::consts::TAU / dist.period;
            let rate = dist.amplitude * omega * math::cos(omega * t + dist.phase);
            (self.disturbance_at(t) - rate * t, rate)
        } else {
            (0.0, 0.0)
        };
        NormalLaw {
            surface: self.wall_x,
            c0,
            k,
            d,
            offset,
            offset_rate,
            gated: dist.gating == DisturbanceGating::Contact,
            friction: self.friction(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tip(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    fn with_model(model: WallModel) -> EnvironmentParams {
        EnvironmentParams {
            model,
            ..EnvironmentParams::default()
        }
    }

    #[track_caller]
    fn assert_close(actual: f64, expected: f64, tol: f64) {
        assert!(
            (actual - expected).abs() <= tol,
            "{actual} != {expected} (tol {tol})"
        );
    }

    #[test]
    fn defaults_are_model_section_3() {
        let p = EnvironmentParams::default();
        assert_eq!(p.model, WallModel::KelvinVoigt);
        assert_eq!(
            (p.wall_x, p.k, p.d, p.n, p.lambda),
            (0.5, 1e6, 1e2, 1.5, 0.0)
        );
        assert_eq!((p.mu, p.v_eps), (0.0, 1e-3));
        let d = p.disturbance;
        assert!(!d.enabled);
        assert_eq!(
            (d.amplitude, d.offset, d.period, d.phase),
            (10.0, 50.0, 22.0, 0.0)
        );
        assert_eq!(d.gating, DisturbanceGating::Contact);
    }

    #[test]
    fn enum_codes_round_trip() {
        for m in [
            WallModel::None,
            WallModel::Elastic,
            WallModel::KelvinVoigt,
            WallModel::HuntCrossley,
        ] {
            assert_eq!(WallModel::try_from(m as i32), Ok(m));
        }
        assert_eq!(WallModel::try_from(4), Err(4));
        assert_eq!(WallModel::try_from(-1), Err(-1));
        assert_eq!(
            DisturbanceGating::try_from(0),
            Ok(DisturbanceGating::Contact)
        );
        assert_eq!(
            DisturbanceGating::try_from(1),
            Ok(DisturbanceGating::Always)
        );
        assert_eq!(DisturbanceGating::try_from(2), Err(2));
    }

    #[test]
    fn elastic_wall() {
        let p = with_model(WallModel::Elastic);
        // 1 mm inside, moving in: K δ = 1000 N, the velocity does not matter.
        let c = p.contact(0.0, tip(0.501, 0.3), tip(0.2, 0.0));
        assert!(c.in_contact);
        assert_close(c.penetration, 1e-3, 1e-15);
        assert_close(c.normal, 1000.0, 1e-9);
        assert_close(c.force.x, -1000.0, 1e-9);
        assert_eq!(c.force.y, 0.0);
        assert_close(c.power, -200.0, 1e-9);
        // At the surface and outside: nothing.
        for x in [0.5, 0.4] {
            let c = p.contact(0.0, tip(x, 0.3), tip(0.2, 0.0));
            assert!(!c.in_contact);
            assert_eq!((c.normal, c.force, c.power), (0.0, Vector2::zeros(), 0.0));
        }
        assert_close(
            p.contact(0.0, tip(0.4, 0.3), tip(0.0, 0.0)).penetration,
            -0.1,
            1e-15,
        );
    }

    #[test]
    fn kelvin_voigt_wall() {
        let p = EnvironmentParams::default();
        // δ = 2 mm, δ̇ = 0.5 m/s: 1e6·2e-3 + 1e2·0.5 = 2050 N.
        let c = p.contact(0.0, tip(0.502, 0.0), tip(0.5, 0.0));
        assert_close(c.normal, 2050.0, 1e-9);
        assert_close(c.force.x, -2050.0, 1e-9);
        assert_close(c.power, -1025.0, 1e-9);
        // Moving out: 2000 − 100·1 = 1900 N.
        let c = p.contact(0.0, tip(0.502, 0.0), tip(-1.0, 0.0));
        assert_close(c.normal, 1900.0, 1e-9);
        assert_close(c.power, 1900.0, 1e-9);
        // Moving out fast: 2000 − 100·30 would pull; the wall lets go instead.
        let c = p.contact(0.0, tip(0.502, 0.0), tip(-30.0, 0.0));
        assert!(c.in_contact);
        assert_eq!((c.normal, c.force.x, c.power), (0.0, 0.0, 0.0));
        // At the surface, even moving in: δ = 0 is not contact.
        let c = p.contact(0.0, tip(0.5, 0.0), tip(1.0, 0.0));
        assert!(!c.in_contact);
        assert_eq!(c.normal, 0.0);
    }

    #[test]
    fn no_wall_is_free_space() {
        let p = with_model(WallModel::None);
        let c = p.contact(0.0, tip(0.6, 0.0), tip(1.0, 1.0));
        assert!(c.in_contact, "penetration is still reported");
        assert_close(c.penetration, 0.1, 1e-15);
        assert_eq!((c.normal, c.force, c.power), (0.0, Vector2::zeros(), 0.0));
    }

    #[test]
    fn hunt_crossley_wall() {
        let p = EnvironmentParams {
            model: WallModel::HuntCrossley,
            lambda: 1e3,
            ..EnvironmentParams::default()
        };
        // δ = 0.01 m so δ^1.5 = 1e-3; δ̇ = 0.1: 1e-3·(1e6 + 1e3·0.1) = 1000.1 N.
        let c = p.contact(0.0, tip(0.51, 0.0), tip(0.1, 0.0));
        assert_close(c.normal, 1000.1, 1e-9);
        assert_close(c.power, -100.01, 1e-10);
        // δ̇ = −0.5: 1e-3·(1e6 − 500) = 999.5 N.
        assert_close(
            p.contact(0.0, tip(0.51, 0.0), tip(-0.5, 0.0)).normal,
            999.5,
            1e-9,
        );
        // δ̇ < −K/λ = −1000 m/s would pull: clipped.
        assert_eq!(
            p.contact(0.0, tip(0.51, 0.0), tip(-2000.0, 0.0)).normal,
            0.0
        );
        // Exponent 1.5 with no damping: δ = 4e-4 gives 1e6·8e-6 = 8 N.
        let p = EnvironmentParams { lambda: 0.0, ..p };
        assert_close(
            p.contact(0.0, tip(0.5004, 0.0), tip(3.0, 0.0)).normal,
            8.0,
            1e-9,
        );
        assert_eq!(p.contact(0.0, tip(0.5, 0.0), tip(3.0, 0.0)).normal, 0.0);
        assert_eq!(p.contact(0.0, tip(0.3, 0.0), tip(3.0, 0.0)).normal, 0.0);
    }

    fn disturbed(gating: DisturbanceGating) -> EnvironmentParams {
        EnvironmentParams {
            disturbance: Disturbance {
                enabled: true,
                gating,
                ..Disturbance::default()
            },
            ..EnvironmentParams::default()
        }
    }

    #[test]
    fn disturbance_values() {
        let p = disturbed(DisturbanceGating::Contact);
        assert_close(p.disturbance_at(0.0), 50.0, 1e-12);
        assert_close(p.disturbance_at(5.5), 60.0, 1e-12);
        assert_close(p.disturbance_at(11.0), 50.0, 1e-12);
        assert_close(p.disturbance_at(16.5), 40.0, 1e-12);
        assert_close(p.disturbance_at(22.0), 50.0, 1e-12);
        assert_close(p.disturbance_at(22.0 / 12.0), 55.0, 1e-12);
        let shifted = EnvironmentParams {
            disturbance: Disturbance {
                phase: std::f64::consts::FRAC_PI_2,
                ..p.disturbance
            },
            ..p
        };
        assert_close(shifted.disturbance_at(0.0), 60.0, 1e-12);
        assert_eq!(EnvironmentParams::default().disturbance_at(5.5), 0.0);
    }

    #[test]
    fn disturbance_gating() {
        let t = 5.5; // d = 60 N
        let inside = (tip(0.501, 0.0), tip(0.0, 0.0)); // Fn = 1000 N
        let outside = (tip(0.45, 0.0), tip(0.3, 0.0));

        let contact = disturbed(DisturbanceGating::Contact);
        let c = contact.contact(t, inside.0, inside.1);
        assert_close(c.normal, 1060.0, 1e-9);
        assert_close(c.force.x, -1060.0, 1e-9);
        let c = contact.contact(t, outside.0, outside.1);
        assert_eq!((c.normal, c.force.x, c.power), (0.0, 0.0, 0.0));

        let always = disturbed(DisturbanceGating::Always);
        assert_close(always.contact(t, inside.0, inside.1).normal, 1060.0, 1e-9);
        let c = always.contact(t, outside.0, outside.1);
        assert!(!c.in_contact);
        assert_close(c.normal, 60.0, 1e-12);
        assert_close(c.force.x, -60.0, 1e-12);
        assert_close(c.power, -18.0, 1e-12);

        // The clip is the wall's: a wall letting go still leaves the push.
        let c = contact.contact(t, tip(0.502, 0.0), tip(-30.0, 0.0));
        assert_close(c.normal, 60.0, 1e-12);
    }

    #[test]
    fn friction_opposes_sliding() {
        let p = EnvironmentParams {
            mu: 0.3,
            ..disturbed(DisturbanceGating::Always)
        };
        let t = 5.5; // d = 60 N, Fn = 1000 N at δ = 1 mm at rest in x
        let c = p.contact(t, tip(0.501, 0.2), tip(0.0, 1.0));
        assert_close(c.force.y, -0.3 * 1060.0 * math::tanh(1000.0), 1e-9);
        assert!(c.force.y < 0.0);
        assert_close(c.power, c.force.y, 1e-12);
        let c = p.contact(t, tip(0.501, 0.2), tip(0.0, -1.0));
        assert!(c.force.y > 0.0);
        assert!(c.power < 0.0, "friction dissipates");
        // Within the tanh band: vy = v_eps / 2.
        let c = p.contact(t, tip(0.501, 0.2), tip(0.0, 5e-4));
        assert_close(c.force.y, -0.3 * 1060.0 * math::tanh(0.5), 1e-9);
        assert_eq!(p.contact(t, tip(0.501, 0.2), tip(0.0, 0.0)).force.y, 0.0);
        // No surface, no friction, even though d pushes in free space.
        assert_eq!(p.contact(t, tip(0.4, 0.2), tip(0.0, 1.0)).force.y, 0.0);
        // A pulling disturbance gives no friction rather than a propulsive one.
        let pulling = EnvironmentParams {
            disturbance: Disturbance {
                offset: -2000.0,
                ..p.disturbance
            },
            ..p
        };
        let c = pulling.contact(t, tip(0.501, 0.2), tip(0.0, 1.0));
        assert_close(c.normal, 1000.0 - 1990.0, 1e-9);
        assert_eq!(c.force.y, 0.0);
    }

    #[test]
    fn power_is_force_dot_velocity() {
        let p = EnvironmentParams {
            mu: 0.5,
            ..EnvironmentParams::default()
        };
        let v = tip(0.01, -0.002);
        let c = p.contact(0.0, tip(0.5001, 0.1), v);
        // Fn = 100 + 1 = 101 N; Ft = −0.5·101·tanh(−2) > 0.
        assert_close(c.force.x, -101.0, 1e-6);
        assert_close(c.force.y, 50.5 * math::tanh(2.0), 1e-6);
        assert_close(c.power, c.force.x * 0.01 + c.force.y * -0.002, 1e-12);
        assert!(c.power < 0.0);
    }

    /// Tip states inside and outside the wall, moving in and out.
    fn tip_states() -> Vec<(Vector2<f64>, Vector2<f64>)> {
        let mut out = Vec::new();
        for x in [0.45, 0.4999999, 0.5, 0.5000001, 0.50001, 0.5004, 0.503] {
            for vx in [-2.0, -0.1, 0.0, 0.1, 3.0] {
                out.push((tip(x, 0.3), tip(vx, 0.02)));
            }
        }
        out
    }

    #[test]
    fn the_published_law_is_exact_for_the_linear_walls() {
        for model in [WallModel::None, WallModel::Elastic, WallModel::KelvinVoigt] {
            for (mu, gating) in [
                (0.0, DisturbanceGating::Contact),
                (0.4, DisturbanceGating::Always),
            ] {
                let p = EnvironmentParams {
                    model,
                    mu,
                    ..disturbed(gating)
                };
                let t = 7.3;
                for (at, v) in tip_states() {
                    // Taken about any tip state, the law gives the environment's force
                    // at every other one, bit for bit, at the time it was taken.
                    let law = p.law(t, tip(0.49, 0.3), tip(0.1, 0.0), 1e-3);
                    assert_eq!(
                        law.contact_in(None, t, at, v),
                        p.contact(t, at, v),
                        "{model:?} {at} {v}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_disturbance_tangent_is_second_order_in_time() {
        let p = disturbed(DisturbanceGating::Contact);
        let (t0, h) = (4.0, 1e-3);
        let law = p.law(t0, tip(0.501, 0.0), tip(0.0, 0.0), h);
        let d = &p.disturbance;
        let omega = std::f64::consts::TAU / d.period;
        // |d − tangent| <= A ω² h² / 2 over the step, and exact at t0.
        let bound = d.amplitude * omega * omega * h * h / 2.0;
        for k in 0..=10 {
            let t = t0 + h * k as f64 / 10.0;
            let err = (law.offset + law.offset_rate * t - p.disturbance_at(t)).abs();
            assert!(err <= bound * 1.0001 + 1e-12, "t = {t}: {err} > {bound}");
        }
        assert!((law.offset + law.offset_rate * t0 - p.disturbance_at(t0)).abs() < 1e-12);
        assert!(bound < 5e-6, "{bound}");
    }

    /// Hunt–Crossley's published tangent against the law over a step: the error is the
    /// Taylor remainder, |ΔFn| <= ½ max|∂²Fn/∂δ²| Δδ² (λ = 0).
    #[test]
    fn the_hunt_crossley_tangent_error_is_its_taylor_remainder() {
        let p = EnvironmentParams {
            model: WallModel::HuntCrossley,
            ..EnvironmentParams::default()
        };
        // 10 N of contact: δ0 = (10 / K)^(1/n) = 0.464 mm.
        let delta0 = math::powf(10.0 / p.k, 1.0 / p.n);
        let law = p.law(0.0, tip(0.5 + delta0, 0.0), tip(0.0, 0.0), 1e-3);
        let fn_at = |delta: f64| p.contact(0.0, tip(0.5 + delta, 0.0), tip(0.0, 0.0)).normal;
        assert!(
            (law.contact_in(None, 0.0, tip(0.5 + delta0, 0.0), tip(0.0, 0.0))
                .normal
                - 10.0)
                .abs()
                < 1e-9
        );
        for step in [1e-6, 1e-5, 5e-5] {
            for delta in [delta0 - step, delta0 + step] {
                let model = law
                    .contact_in(None, 0.0, tip(0.5 + delta, 0.0), tip(0.0, 0.0))
                    .normal;
                let err = (model - fn_at(delta)).abs();
                let lo = delta.min(delta0);
                let bound = 0.5 * p.n * (p.n - 1.0) * p.k * math::powf(lo, p.n - 2.0) * step * step;
                assert!(err <= bound * 1.0001, "Δδ = {step}: {err} > {bound}");
            }
        }
        // 10 µm around 10 N (0.1 m/s for 0.1 ms): 1.7 mN, 0.017 % of the force.
        let err = (law
            .contact_in(None, 0.0, tip(0.5 + delta0 + 1e-5, 0.0), tip(0.0, 0.0))
            .normal
            - fn_at(delta0 + 1e-5))
        .abs();
        assert!(err < 2e-3 && err > 1e-3, "{err}");
        // Outside: the chord to the penetration one step ahead at the tip's speed.
        let law = p.law(0.0, tip(0.49995, 0.0), tip(0.1, 0.0), 1e-3);
        let chord = 1e-4f64;
        assert!((law.k - p.k * math::powf(chord, p.n - 1.0)).abs() < 1e-6 * law.k);
        assert_eq!((law.c0, law.d), (0.0, 0.0));
        let law = p.law(0.0, tip(0.49995, 0.0), tip(-0.1, 0.0), 1e-3);
        assert!(
            (law.k - p.k * math::powf(HUNT_CROSSLEY_MIN_CHORD, p.n - 1.0)).abs() < 1e-6 * law.k
        );
    }
}
