//! The environment FMU alone (docs/model.md §3): a table of tip states moving into the wall
//! and out, and at every sample the outputs the §3 formulas give, computed here from the
//! formulas (not from the physics crate), for each wall model, with the disturbance and
//! its gating, and with friction.

use fmu_tests::{Fmu, Instance, assert_refused, fmi2Status};
use std::f64::consts::PI;

/// The environment's parameters (docs/model.md §3 and §10), defaults as §3 gives them.
#[derive(Clone, Copy, Debug)]
struct Params {
    model: i32,
    wall_x: f64,
    k: f64,
    d: f64,
    n: f64,
    lambda: f64,
    disturbance: bool,
    a: f64,
    b: f64,
    period: f64,
    phi: f64,
    gating: i32,
    mu: f64,
    v_eps: f64,
}

const DEFAULTS: Params = Params {
    model: 2,
    wall_x: 0.5,
    k: 1e6,
    d: 1e2,
    n: 1.5,
    lambda: 0.0,
    disturbance: false,
    a: 10.0,
    b: 50.0,
    period: 22.0,
    phi: 0.0,
    gating: 0,
    mu: 0.0,
    v_eps: 1e-3,
};

#[derive(Clone, Copy, Debug)]
struct Tip {
    x: f64,
    y: f64,
    vx: f64,
    vy: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Outputs {
    fx: f64,
    fy: f64,
    normal: f64,
    penetration: f64,
    in_contact: bool,
    power: f64,
}

/// docs/model.md §3, term by term.
fn expected(p: &Params, t: f64, tip: Tip) -> Outputs {
    // δ = x − wall.x, δ̇ = vx.
    let delta = tip.x - p.wall_x;
    let delta_rate = tip.vx;
    let in_contact = delta > 0.0;
    // Fn while δ > 0 by wall.model; 0 while δ ≤ 0; never pulling.
    let wall_force = if in_contact {
        match p.model {
            0 => 0.0,
            1 => p.k * delta,
            2 => p.k * delta + p.d * delta_rate,
            3 => p.k * delta.powf(p.n) + p.lambda * delta.powf(p.n) * delta_rate,
            other => panic!("wall.model {other}"),
        }
    } else {
        0.0
    };
    let fn_ = wall_force.max(0.0);
    // d(t) = A sin(2π t / T + φ) + B, while δ > 0 (gating 0) or always (gating 1).
    let d = if p.disturbance && (in_contact || p.gating == 1) {
        p.a * (2.0 * PI * t / p.period + p.phi).sin() + p.b
    } else {
        0.0
    };
    // Ft = −μ (Fn + d) tanh(vy / v_eps).
    let ft = -p.mu * (fn_ + d) * (tip.vy / p.v_eps).tanh();
    // F = (−(Fn + d), Ft) on the tool; power F·v.
    let fx = -(fn_ + d);
    Outputs {
        fx,
        fy: ft,
        normal: fn_ + d,
        penetration: delta,
        in_contact,
        power: fx * tip.vx + ft * tip.vy,
    }
}

/// Tip states relative to the wall: a smooth approach from 5 mm outside to 7 mm inside
/// and back, sliding back and forth along the wall, then special points: exactly at the
/// surface, leaving fast (the wall would pull), and far away.
fn table(wall_x: f64) -> Vec<Tip> {
    let n = 200;
    let duration = 0.2;
    let mut rows: Vec<Tip> = (0..n)
        .map(|i| {
            let t = duration * i as f64 / n as f64;
            let w = PI / duration;
            Tip {
                x: wall_x - 0.005 + 0.012 * (w * t).sin(),
                y: 0.3 + 0.05 * t,
                vx: 0.012 * w * (w * t).cos(),
                vy: 0.003 * (2.0 * w * t).sin(),
            }
        })
        .collect();
    for (dx, vx, vy) in [
        (0.0, 1.0, 0.01),
        (0.0, -1.0, -0.01),
        (1e-3, -30.0, 0.5),
        (1e-3, -2500.0, -0.5),
        (2e-3, 0.0, 0.0),
        (1e-9, 0.0, 1e-4),
        (-0.1, 0.3, 0.2),
        (0.05, 0.0, 0.0),
    ] {
        rows.push(Tip {
            x: wall_x + dx,
            y: 0.3,
            vx,
            vy,
        });
    }
    assert!(rows.iter().any(|r| r.x > wall_x) && rows.iter().any(|r| r.x < wall_x));
    rows
}

fn close(actual: f64, expected: f64) -> bool {
    (actual - expected).abs() <= 1e-12 * expected.abs().max(1.0)
}

fn read(inst: &Instance<'_>) -> Outputs {
    Outputs {
        fx: inst.real("force.fx"),
        fy: inst.real("force.fy"),
        normal: inst.real("force.normal"),
        penetration: inst.real("penetration"),
        in_contact: inst.boolean("inContact"),
        power: inst.real("power"),
    }
}

fn set_parameters(inst: &Instance<'_>, p: &Params) {
    let reals = [
        ("wall.x", p.wall_x),
        ("wall.k", p.k),
        ("wall.d", p.d),
        ("wall.n", p.n),
        ("wall.lambda", p.lambda),
        ("disturbance.A", p.a),
        ("disturbance.B", p.b),
        ("disturbance.T", p.period),
        ("disturbance.phi", p.phi),
        ("friction.mu", p.mu),
        ("friction.vEps", p.v_eps),
    ];
    for (name, value) in reals {
        assert_eq!(inst.set_real(name, value), fmi2Status::Ok, "{name}");
    }
    assert_eq!(inst.set_integer("wall.model", p.model), fmi2Status::Ok);
    assert_eq!(
        inst.set_integer("disturbance.gating", p.gating),
        fmi2Status::Ok
    );
    assert_eq!(
        inst.set_boolean("disturbance.enabled", p.disturbance),
        fmi2Status::Ok
    );
}

fn set_tip(inst: &Instance<'_>, tip: Tip) {
    let vrs = ["tip.x", "tip.y", "tip.vx", "tip.vy"].map(|n| inst.def.vr(n));
    assert_eq!(
        inst.setReal(&vrs, &[tip.x, tip.y, tip.vx, tip.vy]),
        fmi2Status::Ok
    );
}

/// Runs the table through one instance with parameters `p` from `start`, with step `h`,
/// comparing every sample; returns how many samples were in contact.
fn check_table(fmu: &Fmu, case: &str, p: &Params, start: f64, h: f64) -> usize {
    let inst = fmu.instantiate(case);
    set_parameters(&inst, p);
    assert_eq!(inst.setupExperiment(None, start, None), fmi2Status::Ok);
    assert_eq!(inst.enterInitializationMode(), fmi2Status::Ok);
    let rows = table(p.wall_x);
    let mut in_contact = 0;
    let mut t = start;
    for (k, &tip) in rows.iter().enumerate() {
        set_tip(&inst, tip);
        if k == 0 {
            // The outputs are defined in initialization mode already.
            let at_init = read(&inst);
            assert_eq!(inst.exitInitializationMode(), fmi2Status::Ok);
            assert_eq!(read(&inst), at_init);
        }
        let got = read(&inst);
        let want = expected(p, t, tip);
        let ok = close(got.fx, want.fx)
            && close(got.fy, want.fy)
            && close(got.normal, want.normal)
            && close(got.penetration, want.penetration)
            && close(got.power, want.power)
            && got.in_contact == want.in_contact;
        assert!(
            ok,
            "{case}: sample {k} at t = {t}, tip {tip:?}:\n  FMU      {got:?}\n  docs/model.md §3 {want:?}"
        );
        in_contact += usize::from(want.in_contact);
        assert_eq!(inst.doStep(t, h, 1), fmi2Status::Ok);
        t += h;
    }
    in_contact
}

fn fmu() -> Fmu {
    Fmu::open("environment")
}

#[test]
fn default_parameters_are_model_section_3() {
    let fmu = fmu();
    let inst = fmu.instantiate("defaults");
    inst.init(0.0, None);
    let real = |name: &str| inst.real(name);
    assert_eq!(
        (
            real("wall.x"),
            real("wall.k"),
            real("wall.d"),
            real("wall.n"),
            real("wall.lambda")
        ),
        (0.5, 1e6, 1e2, 1.5, 0.0)
    );
    assert_eq!(
        (
            real("disturbance.A"),
            real("disturbance.B"),
            real("disturbance.T"),
            real("disturbance.phi")
        ),
        (10.0, 50.0, 22.0, 0.0)
    );
    assert_eq!((real("friction.mu"), real("friction.vEps")), (0.0, 1e-3));
    let mut i = [0; 2];
    assert_eq!(
        inst.getInteger(
            &[fmu.vr("wall.model"), fmu.vr("disturbance.gating")],
            &mut i
        ),
        fmi2Status::Ok
    );
    assert_eq!(i, [2, 0], "kelvin-voigt, disturbance only in contact");
    assert!(!inst.boolean("disturbance.enabled"));
    // With the defaults, the default table agrees with the formulas.
    check_table(&fmu, "defaults", &DEFAULTS, 0.0, 1e-3);
}

#[test]
fn wall_models() {
    let fmu = fmu();
    for (case, p) in [
        (
            "none",
            Params {
                model: 0,
                ..DEFAULTS
            },
        ),
        (
            "elastic",
            Params {
                model: 1,
                k: 2e5,
                ..DEFAULTS
            },
        ),
        (
            "kelvin-voigt",
            Params {
                model: 2,
                ..DEFAULTS
            },
        ),
        (
            "kelvin-voigt soft",
            Params {
                model: 2,
                k: 3e4,
                d: 5e2,
                ..DEFAULTS
            },
        ),
        (
            "hunt-crossley",
            Params {
                model: 3,
                lambda: 1e3,
                ..DEFAULTS
            },
        ),
        (
            "hunt-crossley n = 2.3",
            Params {
                model: 3,
                n: 2.3,
                k: 5e7,
                ..DEFAULTS
            },
        ),
        (
            "wall elsewhere",
            Params {
                wall_x: 0.43,
                model: 1,
                ..DEFAULTS
            },
        ),
    ] {
        let contact = check_table(&fmu, case, &p, 0.0, 1e-3);
        assert!(contact > 50, "{case}: the table goes into the wall");
    }
}

#[test]
fn disturbance_and_its_gating() {
    let fmu = fmu();
    let disturbed = Params {
        disturbance: true,
        period: 0.07,
        phi: 0.3,
        a: 12.0,
        b: 40.0,
        ..DEFAULTS
    };
    for (case, p, start) in [
        (
            "in contact only",
            Params {
                gating: 0,
                ..disturbed
            },
            0.0,
        ),
        (
            "always",
            Params {
                gating: 1,
                ..disturbed
            },
            0.0,
        ),
        (
            "in contact only, late start",
            Params {
                gating: 0,
                ..disturbed
            },
            3.7,
        ),
        (
            "always, late start",
            Params {
                gating: 1,
                ..disturbed
            },
            3.7,
        ),
        (
            "no wall, in contact only",
            Params {
                gating: 0,
                model: 0,
                ..disturbed
            },
            0.0,
        ),
        (
            "hunt-crossley, always",
            Params {
                gating: 1,
                model: 3,
                lambda: 2e3,
                ..disturbed
            },
            1.0,
        ),
        (
            "enabled = false ignores the rest",
            Params {
                disturbance: false,
                gating: 1,
                ..disturbed
            },
            0.0,
        ),
    ] {
        check_table(&fmu, case, &p, start, 1e-3);
    }
    // The gating made a difference: in free space d acts only with gating = always.
    let free = Tip {
        x: 0.45,
        y: 0.3,
        vx: 0.2,
        vy: 0.0,
    };
    for (gating, want_fx) in [(0, 0.0), (1, -(12.0 * 0.3f64.sin() + 40.0))] {
        let inst = fmu.instantiate("gating");
        set_parameters(
            &inst,
            &Params {
                gating,
                ..disturbed
            },
        );
        inst.init(0.0, None);
        set_tip(&inst, free);
        assert!(close(inst.real("force.fx"), want_fx), "gating {gating}");
        assert!(!inst.boolean("inContact"));
    }
}

#[test]
fn friction() {
    let fmu = fmu();
    for (case, p) in [
        (
            "mu = 0.3",
            Params {
                mu: 0.3,
                ..DEFAULTS
            },
        ),
        (
            "mu = 0.8, wide band",
            Params {
                mu: 0.8,
                v_eps: 0.01,
                ..DEFAULTS
            },
        ),
        (
            "elastic, mu = 0.5",
            Params {
                mu: 0.5,
                model: 1,
                ..DEFAULTS
            },
        ),
        (
            "with disturbance in contact",
            Params {
                mu: 0.3,
                disturbance: true,
                period: 0.05,
                ..DEFAULTS
            },
        ),
        (
            "hunt-crossley, mu = 0.2",
            Params {
                mu: 0.2,
                model: 3,
                lambda: 500.0,
                ..DEFAULTS
            },
        ),
    ] {
        check_table(&fmu, case, &p, 0.0, 1e-3);
    }
}

#[test]
fn variable_step_sizes_and_start_times() {
    let fmu = fmu();
    let p = Params {
        disturbance: true,
        gating: 1,
        period: 0.5,
        ..DEFAULTS
    };
    for (start, h) in [(0.0, 1e-5), (0.25, 3e-3), (-1.0, 7e-4)] {
        check_table(&fmu, &format!("start {start}, h {h}"), &p, start, h);
    }
}

#[test]
fn invalid_parameters_are_named() {
    let fmu = fmu();
    type SetBad<'a> = &'a dyn Fn(&Instance<'_>) -> fmi2Status;
    let cases: [(&str, SetBad<'_>, &str); 8] = [
        (
            "wall.model",
            &|i| i.set_integer("wall.model", 7),
            "`wall.model` = 7",
        ),
        (
            "wall.model",
            &|i| i.set_integer("wall.model", -1),
            "`wall.model` = -1",
        ),
        (
            "disturbance.gating",
            &|i| i.set_integer("disturbance.gating", 2),
            "`disturbance.gating` = 2",
        ),
        ("wall.k", &|i| i.set_real("wall.k", -1.0), "wall.k"),
        ("wall.n", &|i| i.set_real("wall.n", 0.0), "wall.n"),
        (
            "disturbance.T",
            &|i| i.set_real("disturbance.T", 0.0),
            "disturbance.T",
        ),
        (
            "friction.vEps",
            &|i| i.set_real("friction.vEps", 0.0),
            "friction.vEps",
        ),
        ("wall.x", &|i| i.set_real("wall.x", f64::NAN), "wall.x"),
    ];
    for (name, set_bad, needle) in cases {
        let inst = fmu.instantiate("bad parameter");
        assert_eq!(
            set_bad(&inst),
            fmi2Status::Ok,
            "{name} is set before initialization"
        );
        assert_eq!(inst.setupExperiment(None, 0.0, None), fmi2Status::Ok);
        assert_eq!(inst.enterInitializationMode(), fmi2Status::Ok);
        assert_refused(
            inst.exitInitializationMode(),
            &inst.log,
            &["fmi2ExitInitializationMode", needle],
        );
        // The FMU stays in initialization mode; a valid value lets it continue.
        let default = fmu.var(name);
        let status = match name {
            "wall.model" => inst.set_integer(name, 2),
            "disturbance.gating" => inst.set_integer(name, 0),
            _ => inst.set_real(name, fmu_tests::real_start(default)),
        };
        assert_eq!(status, fmi2Status::Ok);
        assert_eq!(inst.exitInitializationMode(), fmi2Status::Ok, "{name}");
        assert_eq!(inst.doStep(0.0, 1e-3, 1), fmi2Status::Ok);
    }
}
