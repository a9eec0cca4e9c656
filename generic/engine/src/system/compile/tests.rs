//! The compiled settling calls of the paper's system, checked call by call.

use super::*;

fn get(from: usize, refs: &[u32], targets: &[(usize, &[u32], std::ops::Range<usize>)]) -> Move {
    Move {
        kind: Kind::Real,
        from,
        from_refs: refs.to_vec(),
        targets: targets
            .iter()
            .map(|(to, r, range)| {
                (
                    *to,
                    r.to_vec(),
                    range.clone(),
                    vec![Affine::IDENTITY; r.len()],
                )
            })
            .collect(),
    }
}

/// What a plan does, as (get or set, FMU, references, buffer positions).
fn describe(plan: &[Op]) -> Vec<(&'static str, usize, Vec<u32>, Vec<usize>)> {
    plan.iter()
        .map(|op| match op {
            Op::Get { fmu, refs, at, .. } => {
                ("get", *fmu, refs.clone(), (*at..*at + refs.len()).collect())
            }
            Op::Loop { .. } => unreachable!("no loops in these plans"),
            Op::Set {
                fmu,
                refs,
                from,
                contiguous,
                ..
            } => {
                if let Some(r) = contiguous {
                    assert_eq!(r.clone().collect::<Vec<_>>(), *from);
                }
                ("set", *fmu, refs.clone(), from.clone())
            }
        })
        .collect()
}

#[test]
fn writes_wait_until_the_destination_is_read_or_stepped() {
    // The paper's rounds (robot 0, controller 1, environment 2): robot outputs to the
    // environment and the controller, the wall force to the robot, the sensor to the
    // controller, the torque to the robot.
    let rounds = vec![
        vec![get(
            0,
            &[10, 11, 12, 13, 20, 21, 22, 23],
            &[(2, &[0, 1, 2, 3], 0..4), (1, &[0, 1, 2, 3], 4..8)],
        )],
        vec![get(2, &[5, 6], &[(0, &[30, 31], 0..2)])],
        vec![get(0, &[40, 41], &[(1, &[4, 5], 0..2)])],
        vec![get(1, &[7, 8], &[(0, &[32, 33], 0..2)])],
    ];
    let stages: Vec<Stage> = rounds.into_iter().map(Stage::Round).collect();
    let (plan, reals, ints) = compile(&stages, 3);
    assert_eq!((reals, ints), (14, 0));
    assert_eq!(
        describe(&plan),
        vec![
            (
                "get",
                0,
                vec![10, 11, 12, 13, 20, 21, 22, 23],
                (0..8).collect()
            ),
            ("set", 2, vec![0, 1, 2, 3], vec![0, 1, 2, 3]),
            ("get", 2, vec![5, 6], vec![8, 9]),
            ("set", 0, vec![30, 31], vec![8, 9]),
            ("get", 0, vec![40, 41], vec![10, 11]),
            // Joint values (round 1) and force (round 3) in one call, gathered.
            ("set", 1, vec![0, 1, 2, 3, 4, 5], vec![4, 5, 6, 7, 10, 11]),
            ("get", 1, vec![7, 8], vec![12, 13]),
            ("set", 0, vec![32, 33], vec![12, 13]),
        ]
    );
    let gathered = plan.iter().any(|op| {
        matches!(op, Op::Set { fmu: 1, contiguous: None, gathered, .. } if gathered.len() == 6)
    });
    assert!(
        gathered,
        "the controller's write is not contiguous and must be gathered"
    );
}
