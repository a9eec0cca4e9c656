//! The contact force on the tool from a normal law (docs/model.md §3), in the two forms the
//! system uses: the environment's own law, and the affine local model of it that the
//! environment publishes for the robot to evaluate inside its substeps (docs/model.md §11.1,
//! [`NormalLaw`]).
//!
//! Both go through [`ContactMode`]: which branch of the law acts (free space, the wall
//! pushing, the wall letting go while the tip is still inside) follows from the signs of
//! two guard functions, the penetration δ and the unclipped wall force. An integrator that
//! keeps the mode fixed over a step evaluates a smooth right-hand side and locates the
//! crossings of the guards (the contact onsets and lift-offs) instead of stepping over
//! them.

use nalgebra::Vector2;

use crate::math;

/// Which branch of the normal law acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactMode {
    /// δ ≤ 0: no wall force, and a contact-gated disturbance is off.
    Free,
    /// δ > 0 and the wall's own force is positive: it pushes.
    Pushing,
    /// δ > 0 but the wall's own force would pull: the wall lets go (Fn = 0), while a
    /// contact-gated disturbance still acts.
    Clipped,
}

/// The two functions whose signs give the mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Guards {
    /// δ = tip.x − surface (m), > 0 inside the wall.
    pub penetration: f64,
    /// The wall's unclipped normal force (N).
    pub push: f64,
}

impl Guards {
    /// The mode these guards give. A NaN push counts as pushing, so that it reaches the
    /// output instead of being clipped away.
    pub fn mode(&self) -> ContactMode {
        if self.penetration.is_nan() || self.penetration <= 0.0 {
            ContactMode::Free
        } else if self.push <= 0.0 {
            ContactMode::Clipped
        } else {
            ContactMode::Pushing
        }
    }

    /// The guards as numbers, in a fixed order (penetration, push), for an integrator
    /// that locates their sign changes.
    pub fn as_array(&self) -> [f64; 2] {
        [self.penetration, self.push]
    }
}

/// Tangential Coulomb friction Ft = −μ (Fn + d)⁺ tanh(vy / v_eps), acting only on the
/// surface (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// μ (`friction.mu`, `law.mu`).
    pub mu: f64,
    /// The tangential speed over which the tanh saturates, m/s (`friction.vEps`,
    /// `law.vEps`).
    pub v_eps: f64,
}

/// What the contact gives for one tip state.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ContactOutput {
    /// F on the tool tip, (−(Fn + d), Ft) (N): `force.fx`, `force.fy`.
    pub force: Vector2<f64>,
    /// Fn + d, with d counted only when it applies (N): `force.normal`.
    pub normal: f64,
    /// δ = x − surface, signed, > 0 inside the wall (m): `penetration`.
    pub penetration: f64,
    /// δ > 0: `inContact`.
    pub in_contact: bool,
    /// F·v, the power delivered to the tool (W): `power`.
    pub power: f64,
}

/// The contact output in `mode`, from the wall's unclipped force `guards.push`, the
/// disturbance value `disturbance` (already zero if it is switched off), whether it is
/// gated by contact, and the friction law. Both the environment's law and the published
/// model assemble their force here, so the two agree wherever their guards do.
#[inline]
pub fn contact_output(
    mode: ContactMode,
    guards: Guards,
    disturbance: f64,
    gated: bool,
    friction: Friction,
    tip_velocity: Vector2<f64>,
) -> ContactOutput {
    let in_contact = mode != ContactMode::Free;
    let wall = if mode == ContactMode::Pushing {
        guards.push
    } else {
        0.0
    };
    let d = if in_contact || !gated {
        disturbance
    } else {
        0.0
    };
    let normal = wall + d;
    let tangential = if in_contact && friction.mu != 0.0 {
        -friction.mu * normal.max(0.0) * math::tanh(tip_velocity.y / friction.v_eps)
    } else {
        0.0
    };
    let force = Vector2::new(-normal, tangential);
    ContactOutput {
        force,
        normal,
        penetration: guards.penetration,
        in_contact,
        power: force.dot(&tip_velocity),
    }
}

/// The affine local model of the normal law that the environment publishes (docs/model.md
/// §11.1, the `law.*` signals): while δ = tip.x − x_s > 0, Fn ≈ max(0, c0 + k δ + d δ̇),
/// plus the disturbance offset + offsetRate · t (absolute time), and the friction law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalLaw {
    /// x_s, the surface (`law.x`, m).
    pub surface: f64,
    /// `law.c0` (N).
    pub c0: f64,
    /// `law.k` (N/m).
    pub k: f64,
    /// `law.d` (N·s/m).
    pub d: f64,
    /// `law.offset` (N): the disturbance's value at t = 0 of its tangent.
    pub offset: f64,
    /// `law.offsetRate` (N/s).
    pub offset_rate: f64,
    /// `law.offsetGated`: the disturbance acts only while δ > 0.
    pub gated: bool,
    /// `law.mu`, `law.vEps`.
    pub friction: Friction,
}

impl NormalLaw {
    /// The guards at a tip x and normal speed vx.
    #[inline]
    pub fn guards(&self, tip_x: f64, tip_vx: f64) -> Guards {
        let penetration = tip_x - self.surface;
        Guards {
            penetration,
            push: self.c0 + self.k * penetration + self.d * tip_vx,
        }
    }

    /// The contact output at time `t` for a tip at `tip` moving at `tip_velocity`, in
    /// `mode` (the mode an integrator holds over a step), or in the mode of the guards.
    #[inline]
    pub fn contact_in(
        &self,
        mode: Option<ContactMode>,
        t: f64,
        tip: Vector2<f64>,
        tip_velocity: Vector2<f64>,
    ) -> ContactOutput {
        let guards = self.guards(tip.x, tip_velocity.x);
        contact_output(
            mode.unwrap_or_else(|| guards.mode()),
            guards,
            self.offset + self.offset_rate * t,
            self.gated,
            self.friction,
            tip_velocity,
        )
    }

    /// The first coefficient that is not a finite number, or a negative stiffness or
    /// damping, as (the robot input's name, its value, the rule).
    pub fn defect(&self) -> Option<(&'static str, f64, &'static str)> {
        let finite = [
            ("law.x", self.surface),
            ("law.c0", self.c0),
            ("law.k", self.k),
            ("law.d", self.d),
            ("law.offset", self.offset),
            ("law.offsetRate", self.offset_rate),
            ("law.mu", self.friction.mu),
            ("law.vEps", self.friction.v_eps),
        ];
        if let Some(&(name, x)) = finite.iter().find(|(_, x)| !x.is_finite()) {
            return Some((name, x, "must be finite"));
        }
        [
            ("law.k", self.k),
            ("law.d", self.d),
            ("law.mu", self.friction.mu),
        ]
        .into_iter()
        .find(|(_, x)| *x < 0.0)
        .map(|(name, x)| (name, x, "must be >= 0"))
        .or_else(|| {
            (self.friction.v_eps <= 0.0).then_some(("law.vEps", self.friction.v_eps, "must be > 0"))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> NormalLaw {
        NormalLaw {
            surface: 0.5,
            c0: 0.0,
            k: 1e6,
            d: 1e2,
            offset: 0.0,
            offset_rate: 0.0,
            gated: true,
            friction: Friction {
                mu: 0.0,
                v_eps: 1e-3,
            },
        }
    }

    #[test]
    fn the_mode_follows_the_signs_of_the_guards() {
        let g = |penetration, push| Guards { penetration, push }.mode();
        assert_eq!(g(-1e-3, 5.0), ContactMode::Free);
        assert_eq!(g(0.0, 5.0), ContactMode::Free, "δ = 0 is not contact");
        assert_eq!(g(1e-6, 5.0), ContactMode::Pushing);
        assert_eq!(g(1e-6, 0.0), ContactMode::Clipped);
        assert_eq!(g(1e-6, -3.0), ContactMode::Clipped);
        assert_eq!(g(1e-6, f64::NAN), ContactMode::Pushing, "NaN stays visible");
    }

    #[test]
    fn a_held_mode_extends_its_branch_smoothly() {
        // In the pushing branch the force goes on linearly past the surface (a stage of
        // a step that started inside), in the free one it stays zero inside the wall.
        let l = law();
        let inside = Vector2::new(0.5001, 0.0);
        let outside = Vector2::new(0.4999, 0.0);
        let v = Vector2::new(0.1, 0.0);
        let pushing = Some(ContactMode::Pushing);
        assert!((l.contact_in(pushing, 0.0, outside, v).normal - (-100.0 + 10.0)).abs() < 1e-9);
        assert_eq!(
            l.contact_in(Some(ContactMode::Free), 0.0, inside, v).normal,
            0.0
        );
        assert!((l.contact_in(None, 0.0, inside, v).normal - 110.0).abs() < 1e-9);
    }

    #[test]
    fn the_disturbance_is_an_affine_function_of_absolute_time() {
        let l = NormalLaw {
            offset: 50.0,
            offset_rate: 2.0,
            ..law()
        };
        let at = |t, x: f64| {
            l.contact_in(None, t, Vector2::new(x, 0.0), Vector2::zeros())
                .normal
        };
        assert!((at(3.0, 0.5001) - (100.0 + 56.0)).abs() < 1e-9);
        assert_eq!(at(3.0, 0.4), 0.0, "gated: nothing in free space");
        let always = NormalLaw { gated: false, ..l };
        let c = always.contact_in(None, 3.0, Vector2::new(0.4, 0.0), Vector2::zeros());
        assert!((c.normal - 56.0).abs() < 1e-12);
    }

    #[test]
    fn defects_name_the_robot_input() {
        assert_eq!(law().defect(), None);
        let bad = |f: fn(&mut NormalLaw)| {
            let mut l = law();
            f(&mut l);
            l.defect().map(|(n, _, r)| (n, r))
        };
        assert_eq!(bad(|l| l.k = -1.0), Some(("law.k", "must be >= 0")));
        assert_eq!(bad(|l| l.d = -1e-9), Some(("law.d", "must be >= 0")));
        assert_eq!(bad(|l| l.c0 = f64::NAN), Some(("law.c0", "must be finite")));
        assert_eq!(
            bad(|l| l.offset_rate = f64::INFINITY),
            Some(("law.offsetRate", "must be finite"))
        );
        assert_eq!(
            bad(|l| l.friction.v_eps = 0.0),
            Some(("law.vEps", "must be > 0"))
        );
    }
}
