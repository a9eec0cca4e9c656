//! The loops of a loaded system: their torn connections between FMUs, each settled at a
//! communication point by the solver from the previous point's solution.

use super::settings::LoopSettings;
use super::solver::{Loop, Solved, solve};
use crate::MasterError;
use crate::call::check;
use crate::fmu::Fmu;

/// One torn connection of a loop of the system (Real to Real).
#[derive(Clone, Debug)]
pub(crate) struct Torn {
    pub from: usize,
    pub from_ref: u32,
    pub to: usize,
    pub to_ref: u32,
    /// "source.output -> destination.input".
    pub name: String,
}

/// A loop of a loaded system: its torn connections and the last solution (the next
/// point's start).
pub(crate) struct LoopPlan {
    torn: Vec<Torn>,
    settings: LoopSettings,
    u: Vec<f64>,
    started: bool,
    /// Whether every FMU whose output is torn provides directional derivatives.
    directional: bool,
}

impl LoopPlan {
    pub(crate) fn new(torn: Vec<Torn>, settings: LoopSettings, fmus: &[Fmu]) -> LoopPlan {
        let directional = torn.iter().all(|t| {
            fmus[t.from]
                .model_description
                .coSimulation
                .as_ref()
                .is_some_and(|cs| cs.providesDirectionalDerivative)
        });
        LoopPlan {
            u: vec![0.0; torn.len()],
            torn,
            settings,
            started: false,
            directional,
        }
    }

    pub(crate) fn names(&self) -> impl Iterator<Item = &str> {
        self.torn.iter().map(|t| t.name.as_str())
    }

    /// Settles the loop at `time`, leaving the solution in its inputs and its outputs in
    /// `values` (the loop's slice of the connected values).
    pub(crate) fn settle(
        &mut self,
        fmus: &[Fmu],
        time: f64,
        values: &mut [f64],
    ) -> Result<Solved, MasterError> {
        if !self.started {
            // The first guess: the inputs' own start values.
            for (t, u) in self.torn.iter().zip(self.u.iter_mut()) {
                let fmu = &fmus[t.to];
                let mut x = [0.0];
                check(
                    fmu,
                    "fmi2GetReal",
                    time,
                    fmu.instance.getReal(&[t.to_ref], &mut x),
                )?;
                *u = if x[0].is_finite() { x[0] } else { 0.0 };
            }
            self.started = true;
        }
        let mut l = FmuLoop {
            fmus,
            torn: &self.torn,
            time,
            directional: self.directional,
            unknowns: Vec::new(),
            derivatives: Vec::new(),
        };
        let solved = solve(&mut l, &mut self.u, &self.settings, time)?;
        // The outputs at the solution (the last evaluation was at it).
        for (t, v) in self.torn.iter().zip(values.iter_mut()) {
            let fmu = &fmus[t.from];
            let mut x = [0.0];
            check(
                fmu,
                "fmi2GetReal",
                time,
                fmu.instance.getReal(&[t.from_ref], &mut x),
            )?;
            *v = x[0];
        }
        Ok(solved)
    }
}

/// A loop of loaded FMUs.
struct FmuLoop<'a> {
    fmus: &'a [Fmu],
    torn: &'a [Torn],
    time: f64,
    directional: bool,
    unknowns: Vec<u32>,
    derivatives: Vec<f64>,
}

impl Loop for FmuLoop<'_> {
    fn connections(&self) -> usize {
        self.torn.len()
    }

    fn evaluate(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), MasterError> {
        for (t, &x) in self.torn.iter().zip(u) {
            let fmu = &self.fmus[t.to];
            check(
                fmu,
                "fmi2SetReal",
                self.time,
                fmu.instance.setReal(&[t.to_ref], &[x]),
            )?;
        }
        for (t, y) in self.torn.iter().zip(y.iter_mut()) {
            let fmu = &self.fmus[t.from];
            let mut x = [0.0];
            check(
                fmu,
                "fmi2GetReal",
                self.time,
                fmu.instance.getReal(&[t.from_ref], &mut x),
            )?;
            *y = x[0];
        }
        Ok(())
    }

    /// Column j from the FMU that input u_j enters: ∂(its torn outputs)/∂u_j; outputs of
    /// other FMUs do not depend on u_j directly.
    fn jacobian(&mut self, jacobian: &mut [f64]) -> Result<bool, MasterError> {
        if !self.directional {
            return Ok(false);
        }
        let n = self.torn.len();
        jacobian.fill(0.0);
        for (j, input) in self.torn.iter().enumerate() {
            let fmu = &self.fmus[input.to];
            self.unknowns.clear();
            self.unknowns.extend(
                self.torn
                    .iter()
                    .filter(|t| t.from == input.to)
                    .map(|t| t.from_ref),
            );
            if self.unknowns.is_empty() {
                continue;
            }
            self.derivatives.resize(self.unknowns.len(), 0.0);
            check(
                fmu,
                "fmi2GetDirectionalDerivative",
                self.time,
                fmu.instance.getDirectionalDerivative(
                    &self.unknowns,
                    &[input.to_ref],
                    &[1.0],
                    &mut self.derivatives,
                ),
            )?;
            let mut d = self.derivatives.iter();
            for (i, t) in self.torn.iter().enumerate() {
                if t.from == input.to {
                    jacobian[i * n + j] = *d.next().expect("one derivative per unknown");
                }
            }
        }
        Ok(true)
    }

    fn name(&self, i: usize) -> String {
        self.torn[i].name.clone()
    }
}
