//! Resting contact: the tip held on the surface where the free and the contact dynamics
//! both press it there (docs/model.md §11.3, and a finding on §7).
//!
//! With the contact-gated disturbance of the variable scenarios (d ≈ 50 N > f_D = 10 N)
//! the force loop pulls the tip back to the wall in free space (ẍ = +100 m/s² at rest)
//! while in contact the disturbance pushes it out (ẍ = 10 (f_D − d) ≈ −400 m/s²). Each
//! bounce is then shorter and slower than the last; the loop's damping takes a share of
//! the speed that shrinks with it, so the bounces never end but come ever closer and
//! smaller, and a sampled force chatters between 0 and d at whatever rate the solver's
//! step (or, located exactly, ever more steps) allows. Their limit rests on the surface
//! with the contact dynamics acting a share α of the time, the Filippov solution, where
//! α a_contact + (1 − α) a_free = 0 (α = f_D / d for the rigid tool). So an impact whose
//! contact would last less than a given time (the robot's `contact.restTime`) comes to
//! rest: the system moves with the mix α f_contact + (1 − α) f_free, α held so that the
//! penetration and its rate decay to zero, until α leaves [0, 1] (the free dynamics
//! pulls the tip away, or the contact dynamics alone presses it in). The measured force
//! and the torques are then the same mix: what a force sensor averaging over the chatter
//! reads. Longer bounces are located one by one.

use nalgebra::SVector;

use crate::contact::{ContactMode, Guards};
use crate::dopri5::Switched;

/// The phase of the contact an integrator holds over a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactPhase {
    /// A branch of the normal law.
    Law(ContactMode),
    /// Resting on the surface: the Filippov mix of the free and the pushing branch.
    Resting,
}

impl ContactPhase {
    /// Whether the tip touches the wall in this phase.
    pub fn in_contact(self) -> bool {
        self != ContactPhase::Law(ContactMode::Free)
    }
}

/// The rate (1/s) at which a resting tip's residual penetration and its rate decay
/// (critically damped): the error control follows it with steps of a fraction of a
/// millisecond.
pub const HOLD_RATE: f64 = 1e3;

/// The share α of the contact branch in the resting mix for the tip's normal
/// accelerations `a_free` and `a_contact` in the two branches: the mix accelerates the
/// tip by −2ω δ̇ − ω² δ, ω = [`HOLD_RATE`], so that δ and δ̇ go to zero.
#[inline]
pub fn resting_share(a_free: f64, a_contact: f64, penetration: f64, rate: f64) -> f64 {
    let target = -2.0 * HOLD_RATE * rate - HOLD_RATE * HOLD_RATE * penetration;
    (target - a_free) / (a_contact - a_free)
}

/// Whether an onset at normal speed `speed` comes to rest: the free branch presses the
/// tip on, the contact branch pushes it off, and the contact would last less than
/// `min_bounce` (a bounce under constant deceleration lasts 2 v / |a_contact|).
#[inline]
pub fn comes_to_rest(speed: f64, a_free: f64, a_contact: f64, min_bounce: f64) -> bool {
    a_free > 0.0 && a_contact < 0.0 && 2.0 * speed < -a_contact * min_bounce
}

/// A system with a contact: what [`WithResting`] needs of it.
pub trait ContactDynamics<const N: usize> {
    /// The law's guards (penetration, unclipped wall force) at (t, x).
    fn law_guards(&self, t: f64, x: &SVector<f64, N>) -> Guards;

    /// ẋ with the law in `mode`, and the tip's normal acceleration it gives.
    fn field(&self, t: f64, x: &SVector<f64, N>, mode: ContactMode) -> (SVector<f64, N>, f64);

    /// [`Self::field`] in the free and the pushing branch, at once (a system whose two
    /// fields share most of their work shares it).
    fn free_and_pushing(&self, t: f64, x: &SVector<f64, N>) -> [(SVector<f64, N>, f64); 2] {
        [
            self.field(t, x, ContactMode::Free),
            self.field(t, x, ContactMode::Pushing),
        ]
    }

    /// The rate of the penetration, the tip's normal speed.
    fn penetration_rate(&self, x: &SVector<f64, N>) -> f64;

    /// A contact that would last less than this comes to rest (s); 0 never.
    fn min_bounce(&self) -> f64;

    /// See [`Switched::error_components`].
    fn error_components(&self) -> usize {
        N
    }
}

/// α at (t, x): the share of the pushing branch that holds the tip on the surface.
pub fn share_at<D: ContactDynamics<N>, const N: usize>(d: &D, t: f64, x: &SVector<f64, N>) -> f64 {
    let guards = d.law_guards(t, x);
    let [(_, a_free), (_, a_contact)] = d.free_and_pushing(t, x);
    resting_share(a_free, a_contact, guards.penetration, d.penetration_rate(x))
}

/// A [`ContactDynamics`] as a switched system whose modes are the law's branches and
/// resting.
pub struct WithResting<'a, D>(pub &'a D);

impl<D: ContactDynamics<N>, const N: usize> Switched<N> for WithResting<'_, D> {
    type Mode = ContactPhase;

    fn initial(&self, t: f64, x: &SVector<f64, N>) -> ContactPhase {
        ContactPhase::Law(self.0.law_guards(t, x).mode())
    }

    fn guards(&self, t: f64, x: &SVector<f64, N>, mode: ContactPhase) -> [f64; 2] {
        match mode {
            ContactPhase::Law(_) => self.0.law_guards(t, x).as_array(),
            ContactPhase::Resting => {
                let alpha = share_at(self.0, t, x);
                [alpha, 1.0 - alpha]
            }
        }
    }

    fn next(&self, t: f64, x: &SVector<f64, N>, mode: ContactPhase) -> ContactPhase {
        match mode {
            ContactPhase::Resting => {
                let alpha = share_at(self.0, t, x);
                if alpha < 0.0 {
                    ContactPhase::Law(ContactMode::Free)
                } else if alpha > 1.0 {
                    ContactPhase::Law(ContactMode::Pushing)
                } else {
                    ContactPhase::Resting
                }
            }
            ContactPhase::Law(from) => {
                let to = self.0.law_guards(t, x).mode();
                if from == ContactMode::Free && to != ContactMode::Free {
                    let [(_, a_free), (_, a_contact)] = self.0.free_and_pushing(t, x);
                    let speed = self.0.penetration_rate(x);
                    if comes_to_rest(speed, a_free, a_contact, self.0.min_bounce()) {
                        return ContactPhase::Resting;
                    }
                }
                ContactPhase::Law(to)
            }
        }
    }

    fn rate(&self, t: f64, x: &SVector<f64, N>, mode: ContactPhase) -> SVector<f64, N> {
        match mode {
            ContactPhase::Law(m) => self.0.field(t, x, m).0,
            ContactPhase::Resting => {
                let guards = self.0.law_guards(t, x);
                let [(free, a_free), (contact, a_contact)] = self.0.free_and_pushing(t, x);
                let alpha = resting_share(
                    a_free,
                    a_contact,
                    guards.penetration,
                    self.0.penetration_rate(x),
                );
                free + (contact - free) * alpha
            }
        }
    }

    fn error_components(&self) -> usize {
        self.0.error_components()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dopri5::{Counters, Memory, Settings, integrate};
    use nalgebra::Vector2;

    #[test]
    fn the_share_balances_the_two_accelerations() {
        // At rest on the surface: α · (−400) + (1 − α) · 100 = 0.
        assert!((resting_share(100.0, -400.0, 0.0, 0.0) - 0.2).abs() < 1e-15);
        // A residual penetration is pulled back: more free share.
        assert!(resting_share(100.0, -400.0, 1e-9, 0.0) > 0.2);
        assert!(comes_to_rest(1e-5, 100.0, -400.0, 1e-6));
        assert!(!comes_to_rest(1e-3, 100.0, -400.0, 1e-6), "a real bounce");
        assert!(
            !comes_to_rest(1e-5, 100.0, 50.0, 1e-6),
            "no disturbance: plain contact"
        );
        assert!(!comes_to_rest(1e-5, 100.0, -400.0, 0.0));
    }

    /// A unit mass at a floor x = 0 (x > 0 is inside): pushed toward it at 1 m/s² in free
    /// space; inside, a damped spring and a gated push of 4 m/s² out. Each bounce
    /// keeps a fixed share of its speed, so the bounces accumulate (Zeno).
    struct Gated;

    impl ContactDynamics<2> for Gated {
        fn law_guards(&self, _: f64, x: &SVector<f64, 2>) -> Guards {
            Guards {
                penetration: x[0],
                push: 1.0,
            }
        }
        fn field(&self, _: f64, x: &SVector<f64, 2>, mode: ContactMode) -> (SVector<f64, 2>, f64) {
            let a = if mode == ContactMode::Free {
                1.0
            } else {
                -4.0 - 1e4 * x[0] - 100.0 * x[1]
            };
            (Vector2::new(x[1], a), a)
        }
        fn penetration_rate(&self, x: &SVector<f64, 2>) -> f64 {
            x[1]
        }
        fn min_bounce(&self) -> f64 {
            1e-3
        }
    }

    #[test]
    fn bounces_accumulate_into_a_rest_instead_of_taking_ever_more_steps() {
        let mut x = Vector2::new(-1e-3, 0.0);
        let mut c = Counters::default();
        let mut memory = Memory::default();
        let mut switches = Vec::new();
        integrate(
            &WithResting(&Gated),
            0.0,
            &mut x,
            2.0,
            &Settings {
                tolerance: 1e-10,
                max_step: f64::INFINITY,
                min_dwell: 0.0,
                max_steps: crate::dopri5::MAX_STEPS,
            },
            &mut memory,
            &mut c,
            |s| switches.push(s),
        )
        .unwrap();
        assert_eq!(memory.mode, Some(ContactPhase::Resting), "{switches:?}");
        let rest = switches.last().unwrap();
        assert_eq!(rest.to, ContactPhase::Resting);
        // A finite number of located bounces before the rest, a few steps after it.
        assert!(switches.len() < 200, "{}", switches.len());
        assert!(c.steps < 5000, "{c:?}");
        assert!(x[0].abs() < 1e-9 && x[1].abs() < 1e-9, "{x}");
    }
}
