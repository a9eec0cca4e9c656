use super::*;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

#[test]
fn observe_agrees_with_the_separate_outputs() {
    for kind in [ToolKind::Rigid, ToolKind::Spring, ToolKind::SpringDamper] {
        let p = PlantParams {
            tool: ToolParams {
                kind,
                ..ToolParams::default()
            },
            ..PlantParams::default()
        };
        let state = PlantState {
            q: Vector2::new(0.3, 1.1),
            qd: Vector2::new(-0.4, 0.7),
            s: 0.004,
            sd: -0.02,
            tau: Vector2::zeros(),
        };
        let o = p.observe(&state);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * (1.0 + b.abs());
        assert!(
            close(o.tip.x, p.tip_position(&state).x) && close(o.tip.y, p.tip_position(&state).y)
        );
        assert!(close(o.tip_velocity.x, p.tip_velocity(&state).x));
        assert!(close(o.tip_velocity.y, p.tip_velocity(&state).y));
        assert!(close(o.kinetic_energy, p.kinetic_energy(&state)));
        assert!(close(o.potential_energy, p.potential_energy(&state)));
    }
}

fn params(kind: ToolKind) -> PlantParams {
    let mut p = PlantParams::default();
    p.tool.kind = kind;
    p
}

const ALL_KINDS: [ToolKind; 3] = [ToolKind::Rigid, ToolKind::Spring, ToolKind::SpringDamper];

/// docs/model.md §2.4 pose, moving, with the passive element displaced and moving.
fn moving_state() -> PlantState {
    PlantState {
        q: DEFAULT_INITIAL_Q,
        qd: Vector2::new(0.5, -0.8),
        s: 0.01,
        sd: 0.2,
        tau: Vector2::zeros(),
    }
}

fn total_energy(p: &PlantParams, s: &PlantState) -> f64 {
    p.kinetic_energy(s) + p.potential_energy(s)
}

#[test]
fn enums_round_trip_through_i32() {
    for kind in ALL_KINDS {
        assert_eq!(ToolKind::try_from(kind as i32), Ok(kind));
    }
    assert_eq!(ToolKind::try_from(3), Err(3));
    assert_eq!(ToolKind::try_from(-1), Err(-1));
    for loc in [SensorLocation::Tip, SensorLocation::Wrist] {
        assert_eq!(SensorLocation::try_from(loc as i32), Ok(loc));
    }
    assert_eq!(SensorLocation::try_from(2), Err(2));
}

#[test]
fn defaults_follow_the_model() {
    let p = PlantParams::default();
    assert_eq!(p.arm, ArmParams::default());
    assert_eq!(p.tool.kind, ToolKind::Rigid);
    assert_eq!((p.tool.mass, p.tool.k, p.tool.d), (0.1, 1e3, 75.0));
    assert_eq!(p.torque_limits, Vector2::zeros());
    assert_eq!(p.sensor_location, SensorLocation::Tip);
    assert_eq!(p.friction.v_eps, 1e-3);
    assert!(p.validate().is_ok());
    for kind in ALL_KINDS {
        assert!(params(kind).validate().is_ok());
    }
}

#[test]
fn initial_tip_matches_model() {
    for kind in ALL_KINDS {
        let tip = params(kind).tip_position(&PlantState::at_rest(DEFAULT_INITIAL_Q));
        assert!(
            (tip.x - 0.3649).abs() < 1e-4 && (tip.y - 0.3418).abs() < 1e-4,
            "{tip}"
        );
        assert!((0.5 - tip.x - 0.1351).abs() < 1e-4);
    }
}

#[test]
fn tip_kinematics_follow_the_passive_joint() {
    let state = moving_state();
    let w = ArmParams::default().wrist(state.q);
    let rigid = params(ToolKind::Rigid);
    assert_eq!(rigid.tip_position(&state), w, "rigid ignores s");
    for kind in [ToolKind::Spring, ToolKind::SpringDamper] {
        let p = params(kind);
        assert_eq!(p.tip_position(&state), Vector2::new(w.x - state.s, w.y));
        // Tip velocity is the time derivative of the tip position.
        let eps = 1e-7;
        let ahead = state.displaced(
            &PlantState {
                q: state.qd,
                qd: Vector2::zeros(),
                s: state.sd,
                sd: 0.0,
                tau: Vector2::zeros(),
            },
            eps,
        );
        let behind = state.displaced(
            &PlantState {
                q: state.qd,
                qd: Vector2::zeros(),
                s: state.sd,
                sd: 0.0,
                tau: Vector2::zeros(),
            },
            -eps,
        );
        let fd = (p.tip_position(&ahead) - p.tip_position(&behind)) / (2.0 * eps);
        assert!((p.tip_velocity(&state) - fd).abs().max() < 1e-8);
    }
}

#[test]
fn friction_torque_is_viscous_plus_smoothed_coulomb() {
    let f = FrictionParams {
        viscous: Vector2::new(0.2, 0.1),
        coulomb: Vector2::new(0.5, 0.3),
        v_eps: 1e-3,
    };
    let t = f.torque(Vector2::new(1.0, -2.0));
    assert!((t.x - (0.2 + 0.5)).abs() < 1e-12);
    assert!((t.y - (-0.2 - 0.3)).abs() < 1e-12);
    assert_eq!(f.torque(Vector2::zeros()), Vector2::zeros());
    assert_eq!(
        FrictionParams::default().torque(Vector2::new(3.0, -1.0)),
        Vector2::zeros()
    );
}

/// Integrates 2 s at h = 1e-5 without friction, damper or contact and returns the
/// largest relative deviation of the total energy (sampled every 10 steps).
fn conservative_energy_drift(kind: ToolKind) -> f64 {
    let mut p = params(kind);
    p.tool.d = 0.0; // SpringDamper with no damper: conservative as well.
    let inputs = PlantInputs::default();
    let mut state = moving_state();
    let e0 = total_energy(&p, &state);
    let mut worst: f64 = 0.0;
    let mut s_range: f64 = 0.0;
    for step in 1..=200_000 {
        p.rk4_step(&mut state, &inputs, 1e-5);
        if step % 10 == 0 {
            worst = worst.max((total_energy(&p, &state) - e0).abs());
            s_range = s_range.max(state.s.abs());
        }
    }
    if kind.is_compliant() {
        assert!(s_range > 0.01, "{kind:?}: the passive joint should move");
    } else {
        assert_eq!((state.s, state.sd), (0.0, 0.0));
    }
    worst / e0.abs()
}

#[test]
fn energy_is_conserved_rigid() {
    let drift = conservative_energy_drift(ToolKind::Rigid);
    assert!(drift < 1e-8, "relative drift {drift:e}");
}

#[test]
fn energy_is_conserved_spring() {
    let drift = conservative_energy_drift(ToolKind::Spring);
    assert!(drift < 1e-8, "relative drift {drift:e}");
}

#[test]
fn energy_is_conserved_spring_damper_without_damping() {
    let drift = conservative_energy_drift(ToolKind::SpringDamper);
    assert!(drift < 1e-8, "relative drift {drift:e}");
}

/// Integrates 0.5 s at h = 1e-5 and checks after every step that the total energy
/// has not risen by more than rounding.
fn assert_energy_never_increases(p: &PlantParams) {
    let inputs = PlantInputs::default();
    let mut state = moving_state();
    let mut e = total_energy(p, &state);
    let e0 = e;
    for step in 0..50_000 {
        p.rk4_step(&mut state, &inputs, 1e-5);
        let next = total_energy(p, &state);
        assert!(
            next <= e + 1e-12 * e.abs().max(1.0),
            "energy rose at step {step}: {e} -> {next}"
        );
        e = next;
    }
    assert!(e < e0, "something should have been dissipated");
}

#[test]
fn energy_never_increases_with_the_damper() {
    for d in [75.0, 1e3] {
        let mut p = params(ToolKind::SpringDamper);
        p.tool.d = d;
        assert_energy_never_increases(&p);
    }
}

#[test]
fn energy_never_increases_with_joint_friction() {
    for kind in [ToolKind::Rigid, ToolKind::Spring] {
        let mut p = params(kind);
        p.friction.viscous = Vector2::new(0.05, 0.02);
        p.friction.coulomb = Vector2::new(0.1, 0.05);
        assert_energy_never_increases(&p);
    }
}

#[test]
fn gravity_compensation_holds_the_arm_still() {
    for kind in ALL_KINDS {
        let p = params(kind);
        let state = PlantState::at_rest(Vector2::new(0.4, 1.1));
        let arm = &p.arm;
        let j = arm.jacobian(state.q);
        let tau = arm.gravity(state.q) + p.tool.mass * arm.g * Vector2::new(j[(1, 0)], j[(1, 1)]);
        let inputs = PlantInputs {
            tau,
            ..PlantInputs::default()
        };
        let (qdd, sdd) = p.accelerations(&state, &inputs);
        assert!(
            qdd.abs().max() < 1e-12 && sdd.abs() < 1e-12,
            "{kind:?}: {qdd} {sdd}"
        );
        let mut moved = state;
        let n = p.advance(&mut moved, &inputs, 0.1, 1e-4);
        assert_eq!(n, 1000);
        assert!((moved.q - state.q).abs().max() < 1e-12, "{kind:?}");
        assert!(moved.qd.abs().max() < 1e-12 && moved.s.abs() < 1e-12);
    }
}

/// Equations of motion d/dt ∂L/∂ẋ − ∂L/∂x = Q from the plant's own energy functions
/// by finite differences, x = (q1, q2, s): independent of the closed-form §2.2 terms.
fn lagrangian_accelerations(
    p: &PlantParams,
    state: &PlantState,
    inputs: &PlantInputs,
) -> Vector3<f64> {
    let pack = |x: Vector3<f64>, v: Vector3<f64>| PlantState {
        q: Vector2::new(x.x, x.y),
        qd: Vector2::new(v.x, v.y),
        s: x.z,
        sd: v.z,
        tau: Vector2::zeros(),
    };
    let x0 = Vector3::new(state.q.x, state.q.y, state.s);
    let v0 = Vector3::new(state.qd.x, state.qd.y, state.sd);
    let kinetic = |x: Vector3<f64>, v: Vector3<f64>| p.kinetic_energy(&pack(x, v));
    let potential = |x: Vector3<f64>| p.potential_energy(&pack(x, Vector3::zeros()));
    // The kinetic energy is quadratic in ẋ, so unit-step differences in ẋ are exact.
    let momentum = |x: Vector3<f64>, v: Vector3<f64>| {
        Vector3::from_fn(|i, _| {
            let e = Vector3::ith(i, 1.0);
            (kinetic(x, v + e) - kinetic(x, v - e)) / 2.0
        })
    };
    let mass = Matrix3::from_fn(|i, j| {
        let (ei, ej) = (Vector3::ith(i, 1.0), Vector3::ith(j, 1.0));
        (kinetic(x0, v0 + ei + ej) - kinetic(x0, v0 + ei - ej) - kinetic(x0, v0 - ei + ej)
            + kinetic(x0, v0 - ei - ej))
            / 4.0
    });
    let eps = 1e-6;
    let mut mixed = Vector3::zeros(); // (∂²L/∂ẋ∂x) ẋ
    let mut grad = Vector3::zeros(); // ∂L/∂x
    for k in 0..3 {
        let dx = Vector3::ith(k, eps);
        mixed += (momentum(x0 + dx, v0) - momentum(x0 - dx, v0)) / (2.0 * eps) * v0[k];
        grad[k] = (kinetic(x0 + dx, v0) - potential(x0 + dx) - kinetic(x0 - dx, v0)
            + potential(x0 - dx))
            / (2.0 * eps);
    }
    // Generalized forces of everything outside the Lagrangian: the tip moves by
    // δT = J δq − e_x δs, so F does the work Fᵀ J δq − Fx δs.
    let j = p.arm.jacobian(state.q);
    let q_joint = p.applied_torque(inputs.tau) + j.transpose() * inputs.contact
        - p.friction.torque(state.qd)
        - inputs.tau_dist;
    let q_passive = -inputs.contact.x - p.tool.damping() * state.sd;
    let generalized = Vector3::new(q_joint.x, q_joint.y, q_passive);
    mass.lu().solve(&(generalized + grad - mixed)).unwrap()
}

fn arb_state() -> impl Strategy<Value = PlantState> {
    (
        -3.0..3.0f64,
        0.2..2.9f64,
        -2.0..2.0f64,
        -2.0..2.0f64,
        -0.02..0.02f64,
        -0.5..0.5f64,
    )
        .prop_map(|(q1, q2, qd1, qd2, s, sd)| PlantState {
            q: Vector2::new(q1, q2),
            qd: Vector2::new(qd1, qd2),
            s,
            sd,
            tau: Vector2::zeros(),
        })
}

fn arb_inputs() -> impl Strategy<Value = PlantInputs> {
    (
        -5.0..5.0f64,
        -5.0..5.0f64,
        -30.0..5.0f64,
        -10.0..10.0f64,
        -0.5..0.5f64,
        -0.5..0.5f64,
    )
        .prop_map(|(t1, t2, fx, fy, d1, d2)| PlantInputs {
            tau: Vector2::new(t1, t2),
            contact: Vector2::new(fx, fy),
            tau_dist: Vector2::new(d1, d2),
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn accelerations_match_finite_difference_lagrangian(
        state in arb_state(),
        inputs in arb_inputs(),
        kind in prop::sample::select(vec![ToolKind::Spring, ToolKind::SpringDamper]),
    ) {
        let mut p = params(kind);
        p.tool.k = 1e4;
        p.tool.d = 1e3;
        p.tool.mass = 0.15;
        p.friction.viscous = Vector2::new(0.05, 0.02);
        p.friction.coulomb = Vector2::new(0.1, 0.05);
        let (qdd, sdd) = p.accelerations(&state, &inputs);
        let expected = lagrangian_accelerations(&p, &state, &inputs);
        let got = Vector3::new(qdd.x, qdd.y, sdd);
        let scale = expected.abs().max().max(1.0);
        prop_assert!(
            (got - expected).abs().max() < 1e-6 * scale,
            "{kind:?}: {got} vs {expected}"
        );
    }

    #[test]
    fn rigid_accelerations_match_finite_difference_lagrangian(
        state in arb_state(),
        inputs in arb_inputs(),
    ) {
        // The rigid plant's own energies, with s ≡ 0, give a 2-DOF Lagrangian.
        let p = params(ToolKind::Rigid);
        let state = PlantState { s: 0.0, sd: 0.0, ..state };
        let (qdd, sdd) = p.accelerations(&state, &inputs);
        prop_assert_eq!(sdd, 0.0);
        let expected = rigid_lagrangian_accelerations(&p, &state, &inputs);
        let scale = expected.abs().max().max(1.0);
        prop_assert!((qdd - expected).abs().max() < 1e-6 * scale, "{qdd} vs {expected}");
    }
}

fn rigid_lagrangian_accelerations(
    p: &PlantParams,
    state: &PlantState,
    inputs: &PlantInputs,
) -> Vector2<f64> {
    let pack = |q: Vector2<f64>, qd: Vector2<f64>| PlantState {
        q,
        qd,
        s: 0.0,
        sd: 0.0,
        tau: Vector2::zeros(),
    };
    let kinetic = |q: Vector2<f64>, v: Vector2<f64>| p.kinetic_energy(&pack(q, v));
    let potential = |q: Vector2<f64>| p.potential_energy(&pack(q, Vector2::zeros()));
    let (q0, v0) = (state.q, state.qd);
    let momentum = |q: Vector2<f64>, v: Vector2<f64>| {
        Vector2::from_fn(|i, _| {
            let e = Vector2::ith(i, 1.0);
            (kinetic(q, v + e) - kinetic(q, v - e)) / 2.0
        })
    };
    let mass = Matrix2::from_fn(|i, j| {
        let (ei, ej) = (Vector2::ith(i, 1.0), Vector2::ith(j, 1.0));
        (kinetic(q0, v0 + ei + ej) - kinetic(q0, v0 + ei - ej) - kinetic(q0, v0 - ei + ej)
            + kinetic(q0, v0 - ei - ej))
            / 4.0
    });
    let eps = 1e-6;
    let mut mixed = Vector2::zeros();
    let mut grad = Vector2::zeros();
    for k in 0..2 {
        let dq = Vector2::ith(k, eps);
        mixed += (momentum(q0 + dq, v0) - momentum(q0 - dq, v0)) / (2.0 * eps) * v0[k];
        grad[k] = (kinetic(q0 + dq, v0) - potential(q0 + dq) - kinetic(q0 - dq, v0)
            + potential(q0 - dq))
            / (2.0 * eps);
    }
    let j = p.arm.jacobian(state.q);
    let generalized = p.applied_torque(inputs.tau) + j.transpose() * inputs.contact
        - p.friction.torque(state.qd)
        - inputs.tau_dist;
    mass.lu().solve(&(generalized + grad - mixed)).unwrap()
}

#[test]
fn sensor_at_tip_reads_minus_contact() {
    let contact = Vector2::new(-12.0, 3.0);
    for kind in ALL_KINDS {
        let p = params(kind);
        assert_eq!(p.sensor_force(&moving_state(), contact), -contact);
    }
}

#[test]
fn sensor_at_wrist_reads_the_passive_element() {
    let contact = Vector2::new(-12.0, 3.0);
    let state = moving_state();
    let mut p = params(ToolKind::SpringDamper);
    p.sensor_location = SensorLocation::Wrist;
    let f = p.sensor_force(&state, contact);
    assert_eq!(f, Vector2::new(1e3 * state.s + 75.0 * state.sd, -3.0));

    p.tool.kind = ToolKind::Spring;
    let f = p.sensor_force(&state, contact);
    assert_eq!(
        f,
        Vector2::new(1e3 * state.s, -3.0),
        "spring ignores tool.d"
    );

    p.tool.kind = ToolKind::Rigid;
    assert_eq!(p.sensor_force(&state, contact), -contact);

    // In static balance the element carries exactly the contact force.
    p.tool.kind = ToolKind::Spring;
    let balanced = PlantState {
        s: 12.0 / 1e3,
        sd: 0.0,
        ..state
    };
    assert!((p.sensor_force(&balanced, contact) - -contact).abs().max() < 1e-12);
}

#[test]
fn end_stops_act_only_beyond_the_stroke() {
    let tool = ToolParams {
        kind: ToolKind::Spring,
        s_min: -0.01,
        s_max: 0.02,
        ..ToolParams::default()
    };
    assert_eq!(tool.end_stop_force(0.0, 5.0), 0.0);
    assert_eq!(tool.end_stop_force(0.02, 5.0), 0.0);
    assert!((tool.end_stop_force(0.021, 0.0) - 1e4).abs() < 1e-6);
    assert!((tool.end_stop_force(0.021, 1.0) - 1.1e4).abs() < 1e-6);
    assert_eq!(tool.end_stop_force(0.021, -100.0), 0.0, "never pulls");
    assert!((tool.end_stop_force(-0.011, 0.0) + 1e4).abs() < 1e-6);
    assert_eq!(tool.end_stop_force(-0.011, 100.0), 0.0, "never pulls");
    let e = tool.stored_energy(0.021);
    assert!((e - (0.5 * 1e3 * 0.021 * 0.021 + 0.5 * 1e7 * 1e-6)).abs() < 1e-12);
    // The sensor at the wrist sees the end stop as well.
    let p = PlantParams {
        tool,
        sensor_location: SensorLocation::Wrist,
        ..PlantParams::default()
    };
    let state = PlantState {
        s: 0.021,
        ..PlantState::default()
    };
    assert!((p.sensor_force(&state, Vector2::zeros()).x - (21.0 + 1e4)).abs() < 1e-9);
}

#[test]
fn end_stop_bounds_the_stroke() {
    let mut p = params(ToolKind::Spring);
    p.tool.s_max = 0.005;
    p.tool.s_min = -0.005;
    let mut state = moving_state();
    state.s = 0.0;
    state.sd = 1.0;
    let inputs = PlantInputs::default();
    let mut e = total_energy(&p, &state);
    let mut peak: f64 = 0.0;
    for _ in 0..20_000 {
        p.rk4_step(&mut state, &inputs, 1e-5);
        peak = peak.max(state.s.abs());
        let next = total_energy(&p, &state);
        assert!(next <= e + 1e-9 * e.abs(), "{e} -> {next}");
        e = next;
    }
    // 1 m/s into 1e7 N/m with 0.1 kg overshoots by at most v·sqrt(m/k) = 0.1 mm.
    assert!(peak < 0.005 + 1e-4, "peak {peak}");
    assert!(peak > 0.005, "the stop should have been reached");
}

#[test]
fn advancing_from_the_observed_trig_is_bit_identical() {
    for kind in [ToolKind::Rigid, ToolKind::Spring, ToolKind::SpringDamper] {
        let p = params(kind);
        let inputs = PlantInputs {
            tau: Vector2::new(3.0, -1.0),
            contact: Vector2::new(-2.0, 0.5),
            tau_dist: Vector2::zeros(),
        };
        for (h, max_step) in [(1e-5, 1e-5), (1e-4, 1e-5)] {
            let mut plain = moving_state();
            let mut cached = moving_state();
            let trig = p.observe(&cached).trig;
            p.advance(&mut plain, &inputs, h, max_step);
            p.advance_from(&mut cached, &inputs, h, max_step, Some(trig));
            assert_eq!(plain, cached, "{kind:?}, h = {h}");
        }
    }
}

#[test]
fn the_actuator_lag_follows_its_step_response_to_the_clipped_command() {
    // T τ̇a = sat(τc) − τa from τa = 0 under a held command: τa(t) = sat(τc)(1 − e^(−t/T)),
    // whatever the arm does meanwhile.
    let mut p = params(ToolKind::SpringDamper);
    p.actuator_lag = 5e-3;
    p.torque_limits = Vector2::new(1.5, 0.0);
    let inputs = PlantInputs {
        tau: Vector2::new(4.0, -1.0),
        ..PlantInputs::default()
    };
    let mut state = moving_state();
    state.tau = Vector2::zeros();
    for k in 1..=20 {
        p.advance(&mut state, &inputs, 1e-3, 1e-5);
        let settled = 1.0 - crate::math::exp(-(k as f64) * 1e-3 / p.actuator_lag);
        assert!(
            (state.tau.x - 1.5 * settled).abs() < 1e-12,
            "{k}: {:?}",
            state.tau
        );
        assert!(
            (state.tau.y + settled).abs() < 1e-12,
            "{k}: {:?}",
            state.tau
        );
    }
}

#[test]
fn the_lag_state_is_the_torque_that_acts_on_the_joints() {
    let lagged = PlantParams {
        actuator_lag: 1e-3,
        ..params(ToolKind::Spring)
    };
    let plain = params(ToolKind::Spring);
    let mut state = moving_state();
    state.tau = Vector2::new(0.7, -0.2);
    let commanded = PlantInputs {
        tau: Vector2::new(9.0, 9.0),
        contact: Vector2::new(-1.0, 0.2),
        ..PlantInputs::default()
    };
    let acting = PlantInputs {
        tau: state.tau,
        ..commanded
    };
    assert_eq!(
        lagged.accelerations(&state, &commanded),
        plain.accelerations(&state, &acting)
    );
    // Without a lag the state's torque is ignored and the command acts.
    assert_eq!(
        plain.accelerations(&state, &commanded),
        plain.accelerations(
            &PlantState {
                tau: Vector2::zeros(),
                ..state
            },
            &commanded
        )
    );
}

#[test]
fn torque_limits_clip_the_applied_torque() {
    let mut p = params(ToolKind::SpringDamper);
    p.torque_limits = Vector2::new(2.0, 0.0);
    let tau = Vector2::new(-9.0, 7.0);
    assert_eq!(p.applied_torque(tau), Vector2::new(-2.0, 7.0));
    let state = moving_state();
    let commanded = PlantInputs {
        tau,
        ..PlantInputs::default()
    };
    let equivalent = PlantInputs {
        tau: Vector2::new(-2.0, 7.0),
        ..PlantInputs::default()
    };
    assert_eq!(
        p.accelerations(&state, &commanded),
        p.accelerations(&state, &equivalent)
    );
}

#[test]
fn advance_splits_into_equal_rk4_substeps() {
    assert_eq!(substep_count(1e-3, 1e-5), 100);
    assert_eq!(substep_count(1e-3, 3e-4), 4);
    assert_eq!(substep_count(1e-5, 1e-3), 1);
    assert_eq!(substep_count(0.0, 1e-5), 1);
    assert_eq!(substep_count(1e-3, 0.0), 1);
    assert_eq!(substep_count(1e-3, f64::NAN), 1);
    for k in 1..200 {
        let h = k as f64 * 1e-5;
        assert_eq!(substep_count(h, 1e-5), k, "h = {k}·max_step");
    }
    let p = params(ToolKind::SpringDamper);
    let inputs = PlantInputs {
        tau: Vector2::new(0.3, -0.1),
        contact: Vector2::new(-2.0, 0.5),
        tau_dist: Vector2::zeros(),
    };
    let mut advanced = moving_state();
    let n = p.advance(&mut advanced, &inputs, 1e-3, 3e-4);
    assert_eq!(n, 4);
    let mut stepped = moving_state();
    for _ in 0..4 {
        p.rk4_step(&mut stepped, &inputs, 2.5e-4);
    }
    assert_eq!(advanced, stepped);
}

#[test]
fn validate_names_each_bad_parameter() {
    type Spoil = fn(&mut PlantParams);
    let cases: [(&str, ToolKind, Spoil); 7] = [
        ("lc1", ToolKind::Rigid, |p| p.arm.lc1 = 1.0),
        ("I2", ToolKind::Rigid, |p| {
            p.arm.lc2 = 0.0;
            p.arm.i2 = 0.0;
        }),
        ("tool.mass", ToolKind::Spring, |p| p.tool.mass = 0.0),
        ("tool.mass", ToolKind::SpringDamper, |p| p.tool.mass = 0.0),
        ("tool.sMax", ToolKind::Spring, |p| {
            p.tool.s_min = 0.01;
            p.tool.s_max = 0.01;
        }),
        ("tool.sMax", ToolKind::Rigid, |p| {
            p.tool.s_min = f64::INFINITY;
        }),
        ("tool.sMax", ToolKind::Rigid, |p| p.tool.s_max = f64::NAN),
    ];
    for (name, kind, spoil) in cases {
        let mut p = params(kind);
        spoil(&mut p);
        let err = p.validate().expect_err(name);
        assert_eq!(err.parameter, name, "{err}");
        assert!(err.to_string().contains(&format!("`{name}`")));
    }
    // A massless rigid tool and infinite torque limits are fine.
    let mut p = params(ToolKind::Rigid);
    p.tool.mass = 0.0;
    p.torque_limits = Vector2::new(f64::INFINITY, 5.0);
    assert!(p.validate().is_ok());
    // An unlimited stroke is an infinite one.
    let mut p = params(ToolKind::Spring);
    p.tool.s_min = f64::NEG_INFINITY;
    p.tool.s_max = f64::INFINITY;
    assert!(p.validate().is_ok());
}
