//! The environment's normal law as an interface model (docs/model.md §11.1): the ports the
//! environment publishes and the robot reads, and the law's reader and writer.

use contact_physics::contact::{Friction, NormalLaw};
use fmi_export::{Boolean, Real, Values, VarType};

pub const VALID: &str = "law.valid";
pub const X: &str = "law.x";
pub const C0: &str = "law.c0";
pub const K: &str = "law.k";
pub const D: &str = "law.d";
pub const OFFSET: &str = "law.offset";
pub const OFFSET_RATE: &str = "law.offsetRate";
pub const OFFSET_GATED: &str = "law.offsetGated";
pub const MU: &str = "law.mu";
pub const V_EPS: &str = "law.vEps";

/// The ports of the normal force: what the measured normal force depends on.
pub const NORMAL: [&str; 8] = [VALID, X, C0, K, D, OFFSET, OFFSET_RATE, OFFSET_GATED];
/// The ports of the friction law, which only the tangential force reads.
pub const FRICTION: [&str; 2] = [MU, V_EPS];
/// Every port, in the order of [`Variables::handles`], of the FMUs' declarations and of the
/// study's connections.
pub const PORTS: [&str; 10] = crate::concat(&[&NORMAL, &FRICTION]);

/// The [`Variables`] of an FMU that declares the ports with `declare_variables!` under the
/// handle names `LAW_VALID`, `LAW_X`, ... (the port's name in upper snake case): both FMUs of
/// the law do, and their tests check each handle against [`PORTS`].
#[macro_export]
macro_rules! normal_law_variables {
    () => {
        $crate::normal_law::Variables {
            valid: LAW_VALID,
            x: LAW_X,
            c0: LAW_C0,
            k: LAW_K,
            d: LAW_D,
            offset: LAW_OFFSET,
            offset_rate: LAW_OFFSET_RATE,
            offset_gated: LAW_OFFSET_GATED,
            mu: LAW_MU,
            v_eps: LAW_V_EPS,
        }
    };
}

/// Where one FMU's values hold the law's ports.
#[derive(Clone, Copy, Debug)]
pub struct Variables {
    pub valid: Boolean,
    pub x: Real,
    pub c0: Real,
    pub k: Real,
    pub d: Real,
    pub offset: Real,
    pub offset_rate: Real,
    pub offset_gated: Boolean,
    pub mu: Real,
    pub v_eps: Real,
}

impl Variables {
    /// The law the values hold, if `law.valid` says they hold one.
    #[inline]
    pub fn read(&self, v: &Values) -> Option<NormalLaw> {
        v[self.valid].then(|| NormalLaw {
            surface: v[self.x],
            c0: v[self.c0],
            k: v[self.k],
            d: v[self.d],
            offset: v[self.offset],
            offset_rate: v[self.offset_rate],
            gated: v[self.offset_gated],
            friction: Friction {
                mu: v[self.mu],
                v_eps: v[self.v_eps],
            },
        })
    }

    /// Publishes `law`: every port, `law.valid` true.
    #[inline]
    pub fn write(&self, v: &mut Values, law: &NormalLaw) {
        v[self.valid] = true;
        v[self.x] = law.surface;
        v[self.c0] = law.c0;
        v[self.k] = law.k;
        v[self.d] = law.d;
        v[self.offset] = law.offset;
        v[self.offset_rate] = law.offset_rate;
        v[self.offset_gated] = law.gated;
        v[self.mu] = law.friction.mu;
        v[self.v_eps] = law.friction.v_eps;
    }

    /// (type, value reference) of each port, in the order of [`PORTS`].
    pub fn handles(&self) -> [(VarType, u32); 10] {
        let r = |h: Real| (VarType::Real, h.0);
        let b = |h: Boolean| (VarType::Boolean, h.0);
        [
            b(self.valid),
            r(self.x),
            r(self.c0),
            r(self.k),
            r(self.d),
            r(self.offset),
            r(self.offset_rate),
            b(self.offset_gated),
            r(self.mu),
            r(self.v_eps),
        ]
    }
}
