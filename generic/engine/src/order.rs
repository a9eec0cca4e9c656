//! The order in which a master settles the signals at a communication point, derived from
//! the FMUs' `ModelStructure` dependencies (an output is read after the inputs it depends
//! on are set), and algebraic-loop detection.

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
    let prerequisites = prerequisites(links, depends);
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
                "algebraic loop: {} (each output depends directly on the input before it; break the loop with a state or a delay, or let the master solve it: leave out --loops refuse)",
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

/// One step of the settling sequence when algebraic loops are solved: links to transfer
/// as they are, or the links of one loop to iterate together (`crate::loops`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Stage {
    Round(Vec<usize>),
    Loop(Vec<usize>),
}

/// Like [`rounds`], but a cycle is not refused: the links of each strongly connected
/// set of the dependency graph (a loop, or several loops sharing links) become one
/// [`Stage::Loop`], placed once every link that feeds it from outside is transferred;
/// the links that depend on a loop follow it.
pub fn stages(links: &[Link], depends: &dyn Fn(usize, &str) -> Vec<String>) -> Vec<Stage> {
    let prerequisites = prerequisites(links, depends);
    let component = strongly_connected(&prerequisites);
    let count = component.iter().copied().max().map_or(0, |c| c + 1);
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (i, &c) in component.iter().enumerate() {
        members[c].push(i);
    }
    let looped: Vec<bool> = (0..count)
        .map(|c| members[c].len() > 1 || members[c].iter().any(|&i| prerequisites[i].contains(&i)))
        .collect();
    let mut done = vec![false; links.len()];
    let mut stages = Vec::new();
    while done.iter().any(|d| !d) {
        // Whether every prerequisite of link i outside its own component is done.
        let ready = |i: usize, done: &[bool]| {
            prerequisites[i]
                .iter()
                .all(|&j| done[j] || component[j] == component[i])
        };
        let singles: Vec<usize> = (0..links.len())
            .filter(|&i| !done[i] && !looped[component[i]] && ready(i, &done))
            .collect();
        let loops: Vec<usize> = (0..count)
            .filter(|&c| looped[c] && members[c].iter().all(|&i| !done[i] && ready(i, &done)))
            .collect();
        assert!(
            !singles.is_empty() || !loops.is_empty(),
            "the components of a graph form no cycle"
        );
        if !singles.is_empty() {
            for &i in &singles {
                done[i] = true;
            }
            stages.push(Stage::Round(singles));
        }
        for c in loops {
            for &i in &members[c] {
                done[i] = true;
            }
            stages.push(Stage::Loop(members[c].clone()));
        }
    }
    stages
}

/// prerequisites[i]: the links whose destination input feeds link i's source output.
fn prerequisites(links: &[Link], depends: &dyn Fn(usize, &str) -> Vec<String>) -> Vec<Vec<usize>> {
    links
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
        .collect()
}

/// The strongly connected component of each node of the graph `edges` (Tarjan's
/// algorithm, iterative so that no graph is too deep for the stack), numbered from 0.
fn strongly_connected(edges: &[Vec<usize>]) -> Vec<usize> {
    const NONE: usize = usize::MAX;
    let n = edges.len();
    let (mut index, mut low, mut component) = (vec![NONE; n], vec![0; n], vec![NONE; n]);
    let (mut on_stack, mut stack) = (vec![false; n], Vec::new());
    let (mut next_index, mut next_component) = (0, 0);
    for root in 0..n {
        if index[root] != NONE {
            continue;
        }
        // (node, position in its edge list)
        let mut calls = vec![(root, 0)];
        while let Some(&mut (v, ref mut k)) = calls.last_mut() {
            if *k == 0 {
                index[v] = next_index;
                low[v] = next_index;
                next_index += 1;
                stack.push(v);
                on_stack[v] = true;
            }
            if let Some(&w) = edges[v].get(*k) {
                *k += 1;
                if index[w] == NONE {
                    calls.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            calls.pop();
            if let Some(&(parent, _)) = calls.last() {
                low[parent] = low[parent].min(low[v]);
            }
            if low[v] == index[v] {
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    component[w] = next_component;
                    if w == v {
                        break;
                    }
                }
                next_component += 1;
            }
        }
    }
    component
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

    /// The dependencies of docs/model.md §6.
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

    /// The wrist sensor of docs/model.md §2.3 if it saw the acceleration: sensor.fx depends on
    /// tau1, closing sensor -> controller -> torque -> robot.
    fn looped_depends(component: usize, output: &str) -> Vec<String> {
        if component == 0 && output == "sensor.fx" {
            vec!["tau1".to_owned()]
        } else {
            paper_depends(component, output)
        }
    }

    #[test]
    fn a_loop_becomes_one_stage_between_what_feeds_it_and_what_it_feeds() {
        let links = vec![
            link(0, "sensor.fx", 2, "force.fx"),
            link(2, "tau1", 0, "tau1"),
            link(0, "tip.x", 1, "tip.x"),
            link(1, "force.fx", 0, "contact.fx"),
            link(0, "q1", 2, "q1"),
        ];
        let s = stages(&links, &looped_depends);
        // tip and q first (states), then the force (from the tip), then the loop; nothing
        // depends on the loop here.
        assert_eq!(
            s,
            vec![
                Stage::Round(vec![2, 4]),
                Stage::Round(vec![3]),
                Stage::Loop(vec![0, 1]),
            ]
        );
        // Without loops the stages are the rounds.
        let plain = stages(&paper_links(), &paper_depends);
        let r = rounds(&paper_links(), &paper_depends, &names()).unwrap();
        assert_eq!(plain, r.into_iter().map(Stage::Round).collect::<Vec<_>>());
    }

    #[test]
    fn links_fed_by_a_loop_follow_it_and_two_loops_stay_apart() {
        // Loop A: 0.y <-> 1.u (links 0, 1); loop B: 2.y <-> 3.u (links 3, 4), fed by loop
        // A through link 2 (1.z -> 2.w, z depending on 1.u, 2.y on 2.w).
        let depends = |c: usize, output: &str| -> Vec<String> {
            let v = |s: &[&str]| s.iter().map(|x| x.to_string()).collect();
            match (c, output) {
                (0, "y") | (1, "y") | (1, "z") | (3, "y") => v(&["u"]),
                (2, "y") => v(&["u", "w"]),
                _ => vec![],
            }
        };
        let links = vec![
            link(0, "y", 1, "u"),
            link(1, "y", 0, "u"),
            link(1, "z", 2, "w"),
            link(2, "y", 3, "u"),
            link(3, "y", 2, "u"),
        ];
        assert_eq!(
            stages(&links, &depends),
            vec![
                Stage::Loop(vec![0, 1]),
                Stage::Round(vec![2]),
                Stage::Loop(vec![3, 4]),
            ]
        );
    }

    #[test]
    fn an_output_fed_by_its_own_input_is_a_loop_of_one() {
        let depends = |_: usize, _: &str| vec!["u".to_owned()];
        let links = vec![link(0, "y", 0, "u")];
        assert_eq!(stages(&links, &depends), vec![Stage::Loop(vec![0])]);
        assert!(rounds(&links, &depends, &names()).is_err());
    }

    #[test]
    fn strongly_connected_components_of_a_small_graph() {
        // 0 -> 1 -> 2 -> 0, 3 -> 2, 4 alone.
        let c = strongly_connected(&[vec![1], vec![2], vec![0], vec![2], vec![]]);
        assert_eq!(c[0], c[1]);
        assert_eq!(c[1], c[2]);
        assert_ne!(c[3], c[0]);
        assert_ne!(c[4], c[0]);
        assert_ne!(c[3], c[4]);
    }

    #[test]
    fn no_links_no_rounds() {
        assert!(rounds(&[], &paper_depends, &names()).unwrap().is_empty());
    }
}
