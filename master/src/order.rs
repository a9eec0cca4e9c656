//! The order in which a master settles the signals at a communication point, derived from
//! the FMUs' `ModelStructure` dependencies (MODEL.md §6), and algebraic-loop detection.

use crate::MasterError;

/// A connection between named ports: (component index, variable name).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Link {
    pub from: (usize, String),
    pub to: (usize, String),
}

/// Groups the links into rounds: every link of a round can be transferred once all links
/// of earlier rounds are, because its source output depends (directly) only on inputs set
/// by earlier rounds or not connected at all. A cycle is an algebraic loop, refused with
/// the variables on it named.
///
/// `depends(component, output)` gives the inputs that output depends on directly;
/// `names[component]` is the component's instance name, for the error message.
pub fn rounds(
    links: &[Link],
    depends: &dyn Fn(usize, &str) -> Vec<String>,
    names: &[String],
) -> Result<Vec<Vec<usize>>, MasterError> {
    // prerequisites[i]: links whose destination input feeds link i's source output.
    let prerequisites: Vec<Vec<usize>> = links
        .iter()
        .map(|link| {
            let inputs = depends(link.from.0, &link.from.1);
            links
                .iter()
                .enumerate()
                .filter(|(_, other)| other.to.0 == link.from.0 && inputs.contains(&other.to.1))
                .map(|(j, _)| j)
                .collect()
        })
        .collect();
    let mut done = vec![false; links.len()];
    let mut rounds = Vec::new();
    while done.iter().any(|d| !d) {
        let ready: Vec<usize> = (0..links.len())
            .filter(|&i| !done[i] && prerequisites[i].iter().all(|&j| done[j]))
            .collect();
        if ready.is_empty() {
            let cycle = find_cycle(&prerequisites, &done);
            let port = |(c, v): &(usize, String)| format!("{}.{v}", names[*c]);
            let described: Vec<String> = cycle
                .iter()
                .map(|&i| format!("{} -> {}", port(&links[i].from), port(&links[i].to)))
                .collect();
            return Err(MasterError(format!(
                "algebraic loop: {} (each output depends directly on the input before it; break the loop with a state or a delay)",
                described.join(", ")
            )));
        }
        for &i in &ready {
            done[i] = true;
        }
        rounds.push(ready);
    }
    Ok(rounds)
}

/// One cycle among the links not yet done, as link indices in order.
fn find_cycle(prerequisites: &[Vec<usize>], done: &[bool]) -> Vec<usize> {
    let start = (0..done.len()).find(|&i| !done[i]).unwrap_or(0);
    // Walk back along unfinished prerequisites; every such link has one, so the walk must
    // revisit a link, and the stretch between the two visits is a cycle.
    let mut path = vec![start];
    loop {
        let last = *path.last().expect("path starts non-empty");
        let Some(&next) = prerequisites[last].iter().find(|&&j| !done[j]) else {
            return path;
        };
        if let Some(pos) = path.iter().position(|&p| p == next) {
            let mut cycle = path[pos..].to_vec();
            cycle.reverse();
            return cycle;
        }
        path.push(next);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(from: usize, output: &str, to: usize, input: &str) -> Link {
        Link {
            from: (from, output.to_owned()),
            to: (to, input.to_owned()),
        }
    }

    fn names() -> Vec<String> {
        ["robot", "environment", "controller"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// The dependencies of MODEL.md §6.
    fn paper_depends(component: usize, output: &str) -> Vec<String> {
        let v = |list: &[&str]| list.iter().map(|s| s.to_string()).collect();
        match (component, output) {
            (0, "sensor.fx") => v(&["contact.fx"]),
            (0, "sensor.fy") => v(&["contact.fy"]),
            (0, _) => vec![],
            (1, _) => v(&["tip.x", "tip.y", "tip.vx", "tip.vy"]),
            (2, _) => v(&["q1", "q2", "qd1", "qd2", "force.fx", "force.fy"]),
            _ => unreachable!(),
        }
    }

    fn paper_links() -> Vec<Link> {
        vec![
            link(2, "tau1", 0, "tau1"),
            link(0, "sensor.fx", 2, "force.fx"),
            link(1, "force.fx", 0, "contact.fx"),
            link(0, "tip.x", 1, "tip.x"),
            link(0, "q1", 2, "q1"),
        ]
    }

    #[test]
    fn paper_system_settles_robot_environment_sensor_controller() {
        let links = paper_links();
        let r = rounds(&links, &paper_depends, &names()).unwrap();
        // tip and q first, then the force, then the sensor, then the torque.
        assert_eq!(r, vec![vec![3, 4], vec![2], vec![1], vec![0]]);
    }

    #[test]
    fn order_does_not_depend_on_the_listing_order() {
        let mut links = paper_links();
        links.reverse();
        let r = rounds(&links, &paper_depends, &names()).unwrap();
        let flat: Vec<&Link> = r.iter().flatten().map(|&i| &links[i]).collect();
        assert_eq!(flat.last().unwrap().from.1, "tau1");
        assert_eq!(flat[flat.len() - 2].from.1, "sensor.fx");
    }

    #[test]
    fn a_feedthrough_cycle_is_refused_with_its_variables() {
        // A sensor at the wrist that saw the acceleration would depend on tau: a loop.
        let depends = |component: usize, output: &str| -> Vec<String> {
            if component == 0 && output == "sensor.fx" {
                vec!["tau1".to_owned()]
            } else {
                paper_depends(component, output)
            }
        };
        let links = vec![
            link(0, "sensor.fx", 2, "force.fx"),
            link(2, "tau1", 0, "tau1"),
            link(0, "tip.x", 1, "tip.x"),
        ];
        let err = rounds(&links, &depends, &names()).unwrap_err().0;
        assert!(err.contains("algebraic loop"), "{err}");
        assert!(
            err.contains("robot.sensor.fx -> controller.force.fx"),
            "{err}"
        );
        assert!(err.contains("controller.tau1 -> robot.tau1"), "{err}");
        assert!(!err.contains("tip.x"), "only the loop is named: {err}");
    }

    #[test]
    fn no_links_no_rounds() {
        assert!(rounds(&[], &paper_depends, &names()).unwrap().is_empty());
    }
}
