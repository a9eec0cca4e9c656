//! The settling plan of a loaded system: the order of its connections (dependency rounds
//! and, when solved, algebraic loops) compiled into calls at load, and made at each
//! communication point.

use super::compile::{Move, Op, Pair, Stage, compile};
use super::wiring::Wire;
use crate::MasterError;
use crate::call::check;
use crate::fmu::{Fmu, Kind};
use crate::loops::{LoopPlan, LoopSettings, Loops, Torn};
use crate::order::{self, Link};

/// The calls of a communication point and the values they move.
pub(crate) struct Plan {
    /// The settling calls (see [`order::rounds`] and [`compile`]).
    ops: Vec<Op>,
    /// The algebraic loops solved at each communication point (none unless loaded with
    /// [`Loops::Solve`]).
    loops: Vec<LoopPlan>,
    /// The values read by `ops`, per type.
    reals: Vec<f64>,
    ints: Vec<i32>,
}

impl Plan {
    /// The plan of `links` (with their `wires`) between `fmus`; an algebraic loop is
    /// refused or planned to be solved as `loops` says.
    pub(crate) fn new(
        fmus: &[Fmu],
        links: &[Link],
        wires: &[Wire],
        loops: Loops,
    ) -> Result<(Plan, Vec<String>), MasterError> {
        let names: Vec<String> = fmus.iter().map(|f| f.name.clone()).collect();
        let depends = |c: usize, output: &str| fmus[c].dependencies(output);
        let plan = match loops {
            Loops::Refuse => order::rounds(links, &depends, &names)?
                .into_iter()
                .map(order::Stage::Round)
                .collect(),
            Loops::Solve(_) => order::stages(links, &depends),
        };
        let moves_of = |round: &Vec<usize>| {
            // One read per source and type, then one write per destination.
            let mut moves: Vec<Move> = Vec::new();
            let mut pairs: Vec<Pair> = Vec::new();
            for &i in round {
                let Wire {
                    kind,
                    from_ref,
                    to_ref,
                    conversion,
                } = wires[i];
                let (from, to) = (links[i].from.0, links[i].to.0);
                match pairs
                    .iter_mut()
                    .find(|p| p.0 == from && p.1 == to && p.2 == kind)
                {
                    Some(p) => p.3.push((from_ref, to_ref, conversion)),
                    None => pairs.push((from, to, kind, vec![(from_ref, to_ref, conversion)])),
                }
            }
            for (from, to, kind, refs) in pairs {
                let m = match moves
                    .iter_mut()
                    .position(|m| m.from == from && m.kind == kind)
                {
                    Some(j) => &mut moves[j],
                    None => {
                        moves.push(Move {
                            kind,
                            from,
                            from_refs: Vec::new(),
                            targets: Vec::new(),
                        });
                        moves.last_mut().expect("just pushed")
                    }
                };
                let start = m.from_refs.len();
                m.from_refs.extend(refs.iter().map(|r| r.0));
                m.targets.push((
                    to,
                    refs.iter().map(|r| r.1).collect(),
                    start..m.from_refs.len(),
                    refs.iter().map(|r| r.2).collect(),
                ));
            }
            moves
        };
        let mut loop_plans = Vec::new();
        let mut warnings = Vec::new();
        let mut stages = Vec::new();
        for stage in &plan {
            match stage {
                order::Stage::Round(round) => stages.push(Stage::Round(moves_of(round))),
                order::Stage::Loop(members) => {
                    let Loops::Solve(settings) = loops else {
                        unreachable!("loops are refused by order::rounds")
                    };
                    let port = |(c, v): &(usize, String)| format!("{}.{v}", names[*c]);
                    let mut torn = Vec::new();
                    for &i in members {
                        let Wire {
                            kind,
                            from_ref,
                            to_ref,
                            conversion,
                        } = wires[i];
                        let name = format!("{} -> {}", port(&links[i].from), port(&links[i].to));
                        if !conversion.is_identity() {
                            return Err(MasterError(format!(
                                "algebraic loop through {name}: a connection with a unit conversion or linear transformation, which the loop solver does not take"
                            )));
                        }
                        if kind != Kind::Real {
                            return Err(MasterError(format!(
                                "algebraic loop through {name}: a {} connection, and only Real loops are solved",
                                kind.as_str()
                            )));
                        }
                        torn.push(Torn {
                            from: links[i].from.0,
                            from_ref,
                            to: links[i].to.0,
                            to_ref,
                            name,
                        });
                    }
                    warnings.push(solved_loop(fmus, links, members, &torn, &settings));
                    let mut involved: Vec<usize> =
                        torn.iter().flat_map(|t| [t.from, t.to]).collect();
                    involved.sort_unstable();
                    involved.dedup();
                    stages.push(Stage::Loop {
                        index: loop_plans.len(),
                        fmus: involved,
                        len: torn.len(),
                    });
                    loop_plans.push(LoopPlan::new(torn, settings, fmus));
                }
            }
        }
        let (ops, real_len, int_len) = compile(&stages, fmus.len());
        Ok((
            Plan {
                ops,
                loops: loop_plans,
                reals: vec![0.0; real_len],
                ints: vec![0; int_len],
            },
            warnings,
        ))
    }

    /// Transfers every connected value, round after round.
    pub(crate) fn settle(&mut self, fmus: &[Fmu], time: f64) -> Result<(), MasterError> {
        let Plan {
            ops,
            loops,
            reals,
            ints,
        } = self;
        for op in ops.iter_mut() {
            match op {
                Op::Loop { index, at, len } => {
                    loops[*index].settle(fmus, time, &mut reals[*at..*at + *len])?;
                }
                Op::Get {
                    fmu,
                    kind,
                    refs,
                    at,
                } => {
                    let src = &fmus[*fmu];
                    let n = refs.len();
                    match kind {
                        Kind::Real => check(
                            src,
                            "fmi2GetReal",
                            time,
                            src.instance.getReal(refs, &mut reals[*at..*at + n]),
                        )?,
                        Kind::Integer => check(
                            src,
                            "fmi2GetInteger",
                            time,
                            src.instance.getInteger(refs, &mut ints[*at..*at + n]),
                        )?,
                        Kind::Boolean => check(
                            src,
                            "fmi2GetBoolean",
                            time,
                            src.instance.getBoolean(refs, &mut ints[*at..*at + n]),
                        )?,
                    }
                }
                Op::Set {
                    fmu,
                    kind,
                    refs,
                    from,
                    contiguous,
                    gathered,
                    gathered_ints,
                    conversions,
                } => {
                    let dst = &fmus[*fmu];
                    match kind {
                        Kind::Real => {
                            let values: &[f64] = match contiguous {
                                Some(r) => &reals[r.clone()],
                                None if conversions.is_empty() => {
                                    for (g, &i) in gathered.iter_mut().zip(from.iter()) {
                                        *g = reals[i];
                                    }
                                    gathered
                                }
                                None => {
                                    for ((g, &i), c) in
                                        gathered.iter_mut().zip(from.iter()).zip(conversions.iter())
                                    {
                                        *g = c.apply(reals[i]);
                                    }
                                    gathered
                                }
                            };
                            check(dst, "fmi2SetReal", time, dst.instance.setReal(refs, values))?
                        }
                        Kind::Integer | Kind::Boolean => {
                            let values: &[i32] = match contiguous {
                                Some(r) => &ints[r.clone()],
                                None => {
                                    for (g, &i) in gathered_ints.iter_mut().zip(from.iter()) {
                                        *g = ints[i];
                                    }
                                    gathered_ints
                                }
                            };
                            if *kind == Kind::Integer {
                                check(
                                    dst,
                                    "fmi2SetInteger",
                                    time,
                                    dst.instance.setInteger(refs, values),
                                )?
                            } else {
                                check(
                                    dst,
                                    "fmi2SetBoolean",
                                    time,
                                    dst.instance.setBoolean(refs, values),
                                )?
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// The connected Real values the settling reads, in the order of [`Self::connected`]:
    /// the signals step control estimates its error on.
    pub(crate) fn connected(&self) -> &[f64] {
        &self.reals
    }

    /// "<component>.<output>" of each value of [`Self::connected`], for messages.
    pub(crate) fn connected_names(&self, fmus: &[Fmu]) -> Vec<String> {
        let mut names = vec![String::new(); self.reals.len()];
        for op in &self.ops {
            if let Op::Get {
                fmu,
                kind: Kind::Real,
                refs,
                at,
            } = op
            {
                let f = &fmus[*fmu];
                for (i, vr) in refs.iter().enumerate() {
                    let name = f
                        .model_description
                        .modelVariables
                        .iter()
                        .find(|v| v.valueReference == *vr && kind_of_real(v))
                        .map_or_else(|| format!("#{vr}"), |v| v.name.clone());
                    names[at + i] = format!("{}.{name}", f.name);
                }
            }
            if let Op::Loop { index, at, .. } = op {
                for (i, name) in self.loops[*index].names().enumerate() {
                    let source = name.split(" -> ").next().unwrap_or(name);
                    names[at + i] = source.to_owned();
                }
            }
        }
        names
    }
}

/// Whether `v` is a Real (value references are unique per base type only).
fn kind_of_real(v: &fmi_rs::model_description::fmi2::ScalarVariable) -> bool {
    matches!(
        v.variableType,
        fmi_rs::model_description::fmi2::VariableType::Real { .. }
    )
}

/// The warning of a loop the master solves: its connections, and whether its
/// feedthrough is declared or comes from outputs that declare no `dependencies` (which
/// FMI 2.0 §2.2.8 reads as "depends on every input", so the loop may exist only on
/// paper).
fn solved_loop(
    fmus: &[Fmu],
    links: &[Link],
    members: &[usize],
    torn: &[Torn],
    settings: &LoopSettings,
) -> String {
    let names: Vec<&str> = torn.iter().map(|t| t.name.as_str()).collect();
    let undeclared: Vec<String> = members
        .iter()
        .map(|&i| &links[i].from)
        .filter(|(c, output)| !fmus[*c].declares_dependencies(output))
        .map(|(c, output)| format!("{}.{output}", fmus[*c].name))
        .collect();
    let cause = if undeclared.is_empty() {
        "each output depends directly on the input before it, as the FMUs declare \
         (ModelStructure dependencies)"
            .to_owned()
    } else {
        format!(
            "it comes from undeclared dependencies: {} declare{} no `dependencies`, which \
             FMI 2.0 reads as depending on every input, so the loop may exist only on paper",
            undeclared.join(", "),
            if undeclared.len() == 1 { "s" } else { "" }
        )
    };
    format!(
        "algebraic loop {} solved at every communication point (to {} · (1 + |input|), at \
         most {} iterations): {cause}; --loops refuse refuses it instead",
        names.join(", "),
        settings.tolerance,
        settings.max_iterations
    )
}
