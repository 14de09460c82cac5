//! Live settings: run inputs, parameters and pot dials changed on a built machine.
//!
//! A setting rebuilds only the components whose numbers were read from the names it changes
//! (a parameter also changes every parameter derived from it), resolves their wires through
//! the machine's fixed index and lowers the blocks again. No text is parsed, nothing is
//! sorted, the shape of the program stays as it was: set, run, set, run.
//!
//! ```
//! use patchboard_engine::{BuildOptions, Machine, RunConfig};
//! use patchboard_patch::{InputValue, Patch};
//! let patch = Patch::parse(
//!     "inputs: {k: 0.5}\ncomponents:\n  p: {kind: pot, input: x, expression: k}\n  x: {kind: integrator, inputs: [p*4], ic: -1}\npens: [{id: x, signal: x}]\n",
//!     std::path::Path::new("decay.yaml"),
//! ).unwrap();
//! let mut m = Machine::build(&patch, &BuildOptions::default()).unwrap(); // ẋ = −4k·x
//! let cfg = RunConfig { t_end: 1.0, ..RunConfig::default() };
//! m.set("k", InputValue::Number(0.25)).unwrap();            // ẋ = −x
//! let x = m.run(&cfg).unwrap().recording.column("x").unwrap();
//! assert!((x.last().unwrap() - (-1.0f64).exp()).abs() < 1e-9);
//! assert!(m.set("k", InputValue::Number(3.0)).is_err());     // a pot cannot exceed 1
//! ```

use crate::build::Ctx;
use crate::machine::{link_feedback_pots, lower, Machine};
use patchboard_patch::hint::unknown_name_help;
use patchboard_patch::{Diagnostic, Diagnostics, InputValue, Location, RunInput, Scope};
use std::collections::BTreeSet;

/// What a settable name is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KnobKind {
    /// A run input: a number (used in expressions) or a command signal.
    Input,
    /// A parameter of the parameter file (or one a mod added).
    Parameter,
    /// A potentiometer's dial.
    Pot,
}

impl Machine {
    /// Sets one run input, parameter or pot dial.
    pub fn set(&mut self, name: &str, value: InputValue) -> Result<(), Diagnostics> {
        self.set_many([(name, value)])
    }

    /// Sets several names at once, rebuilding what they change once. Nothing changes when any
    /// of them is refused; every refusal is reported.
    pub fn set_many<'s>(
        &mut self,
        settings: impl IntoIterator<Item = (&'s str, InputValue)>,
    ) -> Result<(), Diagnostics> {
        let plan = &self.plan;
        let mut inputs = self.inputs.clone();
        let mut parameters = self.parameters.clone();
        let mut dials = self.dials.clone();
        let mut changed: BTreeSet<String> = BTreeSet::new();
        let mut redialled: BTreeSet<u32> = BTreeSet::new();
        let mut diags = Diagnostics::default();
        let here = || Location::file_start(&plan.patch.file);
        for (name, value) in settings {
            match self.knob(name) {
                Some(KnobKind::Input) => {
                    let input = inputs.iter_mut().find(|i| i.name == name).expect("a knob");
                    input.value = value;
                    changed.insert(name.to_string());
                }
                Some(KnobKind::Parameter) => match value {
                    InputValue::Number(v) => changed.extend(parameters.set(name, v)),
                    InputValue::Signal(_) => diags.push(Diagnostic::new(
                        here(),
                        format!("parameter `{name}` takes a number, not a command signal"),
                    )),
                },
                Some(KnobKind::Pot) => match value {
                    InputValue::Number(v) => {
                        let c = plan.index[name];
                        dials.insert(c, v);
                        redialled.insert(c);
                    }
                    InputValue::Signal(_) => {
                        diags.push(Diagnostic::new(here(), format!("pot `{name}` takes a number in [0, 1]")))
                    }
                },
                None => {
                    let names = self.knob_names();
                    let mut d = Diagnostic::new(
                        here(),
                        format!("`{name}` is no run input, parameter or pot of patch `{}`", plan.patch.name),
                    );
                    d = match unknown_name_help(&plan.patch.file, name, names.iter().map(String::as_str)) {
                        Some(s) => d.help(s),
                        None => {
                            d.help("`patchboard check PATCH` lists the components; the patch file lists its inputs")
                        }
                    };
                    diags.push(d);
                }
            }
        }
        // Every refusal at once: the names that are known are still tried.
        let scope = Scope { inputs: &inputs, parameters: &parameters };
        let mut blocks = self.blocks.clone();
        for (i, component) in plan.patch.components.iter().enumerate() {
            let affected = redialled.contains(&(i as u32)) || plan.deps[i].iter().any(|d| changed.contains(d));
            if !affected {
                continue;
            }
            let kind = crate::components::kind(&component.kind).expect("built once already");
            let mut ctx = Ctx::new(scope, component, plan.options.pots, &mut diags);
            ctx.dial = dials.get(&(i as u32)).copied();
            if let Some(b) = (kind.build)(&mut ctx) {
                let wires = std::mem::take(&mut ctx.wires);
                blocks[i] = crate::machine::resolve(b, &wires, &plan.index);
            }
        }
        if !diags.is_empty() {
            return Err(diags.into_result(()).unwrap_err());
        }
        link_feedback_pots(&plan.patch, &mut blocks, &plan.index)?;
        let mut time_scale = self.program.time_scale;
        if let Some((e, at)) = &plan.patch.time_scale_expr {
            if plan.time_scale_deps.iter().any(|d| changed.contains(d)) {
                time_scale = patchboard_patch::expr::Expr::parse(e)
                    .ok()
                    .and_then(|e| e.eval(&|n| scope.lookup(n)).ok())
                    .filter(|v| *v > 0.0 && v.is_finite())
                    .ok_or_else(|| {
                        Diagnostics::from(Diagnostic::new(
                            at.clone(),
                            format!("`time_scale` = {e} is no positive number with these settings"),
                        ))
                    })?;
            }
        }
        self.program = lower(&blocks, plan, time_scale);
        self.blocks = blocks;
        self.inputs = inputs;
        self.parameters = parameters;
        self.dials = dials;
        Ok(())
    }

    /// What `name` would set: a run input first, then a parameter, then a pot.
    pub fn knob(&self, name: &str) -> Option<KnobKind> {
        if self.inputs.iter().any(|i| i.name == name) {
            Some(KnobKind::Input)
        } else if self.parameters.get(name).is_some() {
            Some(KnobKind::Parameter)
        } else if self.plan.index.get(name).is_some_and(|&i| self.plan.patch.components[i as usize].kind == "pot") {
            Some(KnobKind::Pot)
        } else {
            None
        }
    }

    /// Every name `set` takes.
    pub fn knob_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.inputs.iter().map(|i| i.name.clone()).collect();
        v.extend(self.parameters.names().map(str::to_string));
        v.extend(self.plan.patch.components.iter().filter(|c| c.kind == "pot").map(|c| c.id.clone()));
        v
    }

    /// A run input as set now.
    pub fn input(&self, name: &str) -> Option<&RunInput> {
        self.inputs.iter().find(|i| i.name == name)
    }

    /// Every run input as set now.
    pub fn inputs(&self) -> &[RunInput] {
        &self.inputs
    }

    /// A parameter's value as set now.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters.get(name)
    }
}
