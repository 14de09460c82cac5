//! From a patch to a runnable machine: build every component, resolve every wire, order the
//! algebraic blocks with petgraph, refuse loops that no integrator breaks, and lower the
//! blocks to the flat [`Program`].
//!
//! The structure (ids, wires, order, pens) is fixed when the machine is built and shared by
//! every clone. The numbers (run inputs, parameters, pot dials) are live: `Machine::set`
//! changes them and rebuilds only the components whose numbers were read from them, then
//! lowers again; nothing is parsed or sorted again (`settings.rs`).

use crate::build::{Ctx, Input, PotMode};
use crate::components::{self, Component, Integrator, Lowering, Potentiometer, Summer, Term, KINDS};
use crate::program::Program;
use patchboard_patch::{closest, Diagnostic, Diagnostics, Parameters, Patch, Pen, RunInput};
use petgraph::algo::{tarjan_scc, toposort};
use petgraph::graph::{DiGraph, NodeIndex};
use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

/// How to build a machine from a patch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BuildOptions {
    pub pots: PotMode,
    /// Interpret every evaluation instead of running native code (same results, slower; the
    /// environment variable `PATCHBOARD_INTERPRET` does the same for every machine).
    pub interpret: bool,
    /// Compile native code on a thread of its own and start interpreted meanwhile (the same
    /// numbers to the bit): what a short command wants, whose run would otherwise wait for
    /// the compile. Off, the build returns with the code made.
    pub background: bool,
}

impl BuildOptions {
    /// Why the machine is to be interpreted, when it is asked to be: the one place that
    /// decides (a host without a code generator falls back too, and says so in
    /// `Program::interpreted`).
    pub fn interpreted(&self) -> Option<&'static str> {
        if self.interpret {
            Some("the build asked for the interpreter")
        } else if std::env::var_os("PATCHBOARD_INTERPRET").is_some() {
            Some("PATCHBOARD_INTERPRET is set")
        } else {
            None
        }
    }
}

/// What is fixed when a machine is built: shared by every clone of it.
#[derive(Debug)]
pub(crate) struct Plan {
    pub patch: Patch,
    pub options: BuildOptions,
    pub index: HashMap<String, u32>,
    pub pens: Vec<(Pen, u32)>,
    /// Algebraic blocks in evaluation order (component indices).
    pub order: Vec<u32>,
    /// Per component, the run inputs and parameters its numbers were read from.
    pub deps: Vec<Vec<String>>,
    /// The names `time_scale` was computed from.
    pub time_scale_deps: Vec<String>,
    /// Signals a pen records: never folded away.
    pub keep: Vec<bool>,
}

/// A block as its builder made it, and the wires its terms number.
type Built = (Box<dyn Component>, Vec<Input>);

/// A validated, compiled patch, ready to run any number of times, with live settings.
#[derive(Debug, Clone)]
pub struct Machine {
    pub(crate) plan: Arc<Plan>,
    /// The run inputs and parameters as set now.
    pub(crate) inputs: Vec<RunInput>,
    pub(crate) parameters: Parameters,
    /// Pot dials set from outside, by component index.
    pub(crate) dials: BTreeMap<u32, f64>,
    /// Every component as built from the present numbers, wires resolved.
    pub(crate) blocks: Vec<Box<dyn Component>>,
    pub(crate) program: Program,
    pub name: String,
}

impl Machine {
    /// Validates and compiles; every mistake comes back at once.
    pub fn build(patch: &Patch, options: &BuildOptions) -> Result<Machine, Diagnostics> {
        let mut diags = Diagnostics::default();
        let (built, deps) = build_blocks(patch, options, &mut diags);
        let index: HashMap<String, u32> =
            patch.components.iter().enumerate().map(|(i, c)| (c.id.clone(), i as u32)).collect();
        check_wires(patch, &built, &index, &mut diags);
        let pens = find_pens(patch, &index, &mut diags);
        if !diags.is_empty() {
            return Err(diags.into_result(()).unwrap_err());
        }
        let mut blocks: Vec<Box<dyn Component>> = built
            .into_iter()
            .map(|b| {
                let (block, wires) = b.expect("no diagnostics, so every block was built");
                resolve(block, &wires, &index)
            })
            .collect();
        link_feedback_pots(patch, &mut blocks, &index).map_err(|d| d.into_result(()).unwrap_err())?;
        let order = evaluation_order(patch, &blocks).map_err(Diagnostics::from)?;
        let time_scale_deps = match &patch.time_scale_expr {
            Some((e, _)) => patchboard_patch::expr::Expr::parse(e)
                .map(|e| e.names().into_iter().map(str::to_string).collect())
                .unwrap_or_default(),
            None => Vec::new(),
        };
        let mut keep = vec![false; blocks.len()];
        for (_, s) in &pens {
            keep[*s as usize] = true;
        }
        let plan = Plan { patch: patch.clone(), options: *options, index, pens, order, deps, time_scale_deps, keep };
        let program = lower(&blocks, &plan, patch.time_scale);
        Ok(Machine {
            inputs: patch.inputs.clone(),
            parameters: patch.parameters.clone(),
            dials: BTreeMap::new(),
            blocks,
            program,
            name: patch.name.clone(),
            plan: Arc::new(plan),
        })
    }

    /// `(id, kind)` in the order the machine evaluates them; integrators last.
    pub fn order(&self) -> impl Iterator<Item = (&str, &str)> {
        let comps = &self.plan.patch.components;
        let states = self.program.states.iter().map(|(s, _)| *s);
        self.plan.order.iter().copied().chain(states).map(|i| {
            let c = &comps[i as usize];
            (c.id.as_str(), c.kind.as_str())
        })
    }

    /// `(id, kind)` of every block native code calls the interpreter back for.
    pub fn called_back(&self) -> Vec<(&str, &str)> {
        self.program.called_back().into_iter().map(|s| (self.id(s), self.kind(s))).collect()
    }

    pub fn pens(&self) -> impl Iterator<Item = &Pen> {
        self.plan.pens.iter().map(|(p, _)| p)
    }

    /// The pot settings this machine uses now, by id.
    pub fn pot_settings(&self) -> Vec<(String, f64)> {
        self.plan
            .patch
            .components
            .iter()
            .zip(&self.blocks)
            .filter_map(|(c, b)| b.as_any().downcast_ref::<Potentiometer>().map(|p| (c.id.clone(), p.setting)))
            .collect()
    }

    pub fn program(&self) -> &Program {
        &self.program
    }

    /// The patch the machine was built from (its numbers as written, not as set since).
    pub fn patch(&self) -> &Patch {
        &self.plan.patch
    }

    pub fn component_count(&self) -> usize {
        self.blocks.len()
    }

    /// Every wire of the patch as the machine reads it: (source id, component id), one per
    /// input of every component's block (a summer's feedback pot, which divides, is none).
    pub fn wires(&self) -> Vec<(&str, &str)> {
        let comps = &self.plan.patch.components;
        self.blocks
            .iter()
            .enumerate()
            .flat_map(|(i, b)| {
                b.inputs().into_iter().map(move |t| (comps[t.src as usize].id.as_str(), comps[i].id.as_str()))
            })
            .collect()
    }

    /// The signal index of a component, for reading a run's raw signals.
    pub fn signal(&self, id: &str) -> Option<usize> {
        self.plan.index.get(id).map(|&i| i as usize)
    }

    pub(crate) fn id(&self, signal: u32) -> &str {
        &self.plan.patch.components[signal as usize].id
    }

    pub(crate) fn kind(&self, signal: u32) -> &str {
        &self.plan.patch.components[signal as usize].kind
    }
}

/// Every component built by its kind (none where it could not be, with the diagnostics), and
/// per component the run inputs and parameters its numbers were read from.
fn build_blocks(
    patch: &Patch,
    options: &BuildOptions,
    diags: &mut Diagnostics,
) -> (Vec<Option<Built>>, Vec<Vec<String>>) {
    let mut built: Vec<Option<Built>> = Vec::with_capacity(patch.components.len());
    let mut deps = Vec::with_capacity(patch.components.len());
    for component in &patch.components {
        let Some(kind) = components::kind(&component.kind) else {
            let names = KINDS.iter().map(|k| k.name);
            let help = match closest(&component.kind, names.clone()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("the kinds are: {}", names.collect::<Vec<_>>().join(", ")),
            };
            diags.push(
                Diagnostic::new(component.location.clone(), format!("unknown component kind `{}`", component.kind))
                    .component(&component.id)
                    .help(help),
            );
            built.push(None);
            deps.push(Vec::new());
            continue;
        };
        let mut ctx = Ctx::new(patch.scope(), component, options.pots, diags);
        let block = (kind.build)(&mut ctx);
        built.push(block.map(|b| (b, std::mem::take(&mut ctx.wires))));
        let mut used = ctx.used;
        used.sort_unstable();
        used.dedup();
        deps.push(used);
    }
    (built, deps)
}

/// A diagnostic for every wire that names no component. A suggestion searches every id: only
/// for the diagnostics that are printed, so that thousands of bad inputs cost no quadratic
/// search.
fn check_wires(patch: &Patch, built: &[Option<Built>], index: &HashMap<String, u32>, diags: &mut Diagnostics) {
    let ids = || patch.components.iter().map(|c| c.id.as_str());
    for (c, block) in patch.components.iter().zip(built) {
        for input in block.iter().flat_map(|(_, wires)| wires) {
            if !index.contains_key(input.source.as_str()) {
                let mut d = Diagnostic::new(
                    input.location.clone(),
                    format!("input `{}` names no component of the patch", input.source),
                )
                .component(&c.id);
                if diags.len() < patchboard_patch::diag::PRINT_LIMIT {
                    // Another component: a typo of its own id is rarely meant as a loop.
                    if let Some(s) = closest(&input.source, ids().filter(|&id| id != c.id)) {
                        d = d.help(format!("did you mean `{s}`?"));
                    }
                }
                diags.push(d);
            }
        }
    }
}

/// Each pen with the signal it records; a diagnostic for a pen on no component.
fn find_pens(patch: &Patch, index: &HashMap<String, u32>, diags: &mut Diagnostics) -> Vec<(Pen, u32)> {
    let mut pens = Vec::new();
    for pen in &patch.pens {
        match index.get(pen.signal.as_str()) {
            Some(&i) => pens.push((pen.clone(), i)),
            None => {
                let mut d = Diagnostic::new(
                    pen.location.clone(),
                    format!("pen `{}` records `{}`, which is no component of the patch", pen.id, pen.signal),
                );
                if diags.len() < patchboard_patch::diag::PRINT_LIMIT {
                    if let Some(s) = closest(&pen.signal, patch.components.iter().map(|c| c.id.as_str())) {
                        d = d.help(format!("did you mean `{s}`?"));
                    }
                }
                diags.push(d);
            }
        }
    }
    pens
}

/// The block with each of its wires (numbered as its builder read them) resolved to the
/// signal of the component it names (every name known: checked before).
pub(crate) fn resolve(
    mut block: Box<dyn Component>,
    wires: &[Input],
    index: &HashMap<String, u32>,
) -> Box<dyn Component> {
    for t in block.inputs_mut() {
        t.src = index[wires[t.src as usize].source.as_str()];
    }
    block
}

/// A summer with `feedback: POT` divides by that pot's setting; the pot must take the
/// summer's output as its input, as it does on the board.
pub(crate) fn link_feedback_pots(
    patch: &Patch,
    blocks: &mut [Box<dyn Component>],
    index: &HashMap<String, u32>,
) -> Result<(), Diagnostics> {
    let mut diags = Diagnostics::default();
    for i in 0..blocks.len() {
        let Some(s) = blocks[i].as_any().downcast_ref::<Summer>() else { continue };
        let Some((pot, at)) = s.feedback.clone() else { continue };
        let me = &patch.components[i].id;
        let pot_block = index.get(pot.as_str()).map(|&j| blocks[j as usize].as_any().downcast_ref::<Potentiometer>());
        let setting = match pot_block {
            Some(Some(p)) if p.input.src == i as u32 && p.setting > 0.0 => Ok(p.setting),
            Some(Some(p)) if p.input.src != i as u32 => Err(format!(
                "feedback pot `{pot}` takes its input from `{}`, not from this summer",
                patch.components[p.input.src as usize].id
            )),
            Some(Some(_)) => Err(format!("feedback pot `{pot}` is set to 0: the amplifier would have no feedback")),
            Some(None) => Err(format!("feedback `{pot}` is not a pot")),
            None => Err(format!("feedback pot `{pot}` names no component of the patch")),
        };
        match setting {
            Ok(a) => {
                if let Some(s) = blocks[i].as_any_mut().downcast_mut::<Summer>() {
                    s.scale = 1.0 / a;
                }
            }
            Err(m) => diags.push(
                Diagnostic::new(at, m)
                    .component(me)
                    .help(format!("patch the pot as `{pot}: {{kind: pot, input: {me}, setting: …}}`")),
            ),
        }
    }
    diags.into_result(())
}

/// Topological order of the blocks whose outputs follow their inputs at once; a cycle among
/// them is an algebraic loop, reported with every component on it.
fn evaluation_order(patch: &Patch, blocks: &[Box<dyn Component>]) -> Result<Vec<u32>, Diagnostic> {
    let mut g: DiGraph<u32, ()> = DiGraph::with_capacity(blocks.len(), blocks.len() * 2);
    let nodes: Vec<NodeIndex> = (0..blocks.len() as u32).map(|i| g.add_node(i)).collect();
    for (i, b) in blocks.iter().enumerate() {
        if b.feeds_through() {
            for input in b.inputs() {
                g.add_edge(nodes[input.src as usize], nodes[i], ());
            }
        }
    }
    match toposort(&g, None) {
        Ok(sorted) => {
            Ok(sorted.into_iter().map(|n| g[n]).filter(|&i| !blocks[i as usize].as_any().is::<Integrator>()).collect())
        }
        Err(cycle) => {
            let at = g[cycle.node_id()];
            let scc = tarjan_scc(&g).into_iter().find(|s| s.iter().any(|n| g[*n] == at)).unwrap_or_default();
            let mut names: Vec<&str> = scc.iter().map(|n| patch.components[g[*n] as usize].id.as_str()).collect();
            names.sort_unstable();
            let first = &patch.components[at as usize];
            Err(Diagnostic::new(
                first.location.clone(),
                format!("algebraic loop with no integrator in it: {}", names.join(" → ")),
            )
            .component(&first.id)
            .help("every feedback loop on the patch board must pass through a component whose output does not follow its input at the same instant: an integrator, a sample-hold, a relay, a flip-flop or a delay"))
        }
    }
}

/// A pot or a unit inverter is linear, so each input it feeds can read its source directly
/// with the gain multiplied: `Term { src: pot, gain: g }` becomes `Term { src: u, gain: g·a }`.
/// What a pen records stays computed; nothing else observes these signals (a pot cannot
/// overload, and a unit inverter overloads exactly when its input does). Which blocks fold is
/// decided by the structure alone, never by a number, so a setting never changes the
/// program's shape.
fn folding(blocks: &[Box<dyn Component>], keep: &[bool]) -> Vec<Option<Term>> {
    let mut alias: Vec<Option<Term>> =
        blocks.iter().enumerate().map(|(i, b)| if keep[i] { None } else { b.alias() }).collect();
    // Resolve chains (pot → pot → inverter …); the graph is acyclic among these.
    for i in 0..alias.len() {
        let mut guard = 0;
        while let Some(t) = alias[i] {
            match alias[t.src as usize] {
                Some(next) if guard < alias.len() => {
                    alias[i] = Some(Term { src: next.src, gain: t.gain * next.gain });
                    guard += 1;
                }
                _ => break,
            }
        }
    }
    alias
}

/// Folds pots and inverters into gains, lays the blocks out flat and gives the program its
/// native code (compiled once per shape the machine's program takes).
pub(crate) fn lower(blocks: &[Box<dyn Component>], plan: &Plan, time_scale: f64) -> Program {
    let alias = folding(blocks, &plan.keep);
    let fold = |b: &mut dyn Component| {
        for t in b.inputs_mut() {
            if let Some(a) = alias[t.src as usize] {
                *t = Term { src: a.src, gain: t.gain * a.gain };
            }
        }
    };
    let mut states = Vec::new();
    let mut amplifiers = Vec::new();
    for (i, b) in blocks.iter().enumerate() {
        if alias[i].is_some() {
            continue;
        }
        if let Some(integ) = b.as_any().downcast_ref::<Integrator>() {
            let mut integ = integ.clone();
            fold(&mut integ);
            states.push((i as u32, integ));
        }
        if b.can_overload() {
            amplifiers.push(i as u32);
        }
    }
    let mut l = Lowering::default();
    let mut ops = Vec::with_capacity(plan.order.len());
    for &i in &plan.order {
        if alias[i as usize].is_none() {
            let mut b = blocks[i as usize].clone();
            fold(&mut *b);
            b.lower(i, &mut l);
            ops.push((i, b));
        }
    }
    // The integrators' mode controls, after the blocks' switches.
    for (i, integ) in &mut states {
        integ.lower_modes(*i, &mut l);
    }
    let Lowering { guards, holds, holders, held_len, ranges, mut breaks } = l;
    // A delayed jump arrives τ after the jump; the delayed start arrives at τ.
    let jumps = breaks.clone();
    for h in &holds {
        if let components::Hold::Delay { delay: tau, .. } = h {
            breaks.push(*tau);
            breaks.extend(jumps.iter().map(|b| b + tau));
        }
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let instant_work = !holds.is_empty() || states.iter().any(|(_, integ)| integ.ic_control.is_some());
    let mut program = Program {
        ops,
        states,
        guards,
        holds,
        holders,
        held_len,
        ranges,
        instant_work,
        signals: blocks.len(),
        amplifiers,
        breaks,
        time_scale,
        native: Err("not lowered yet".into()),
        native_ready: Arc::default(),
        native_step_ready: Arc::default(),
    };
    program.native = match plan.options.interpreted() {
        Some(why) => Err(why.into()),
        None => crate::jit::Native::for_program(&program, plan.options.background)
            .map(|n| Arc::new(n) as Arc<dyn crate::program::NativeCode>),
    };
    if let Ok(n) = &program.native {
        [program.native_step_ready, program.native_ready] = n.ready_flags();
    }
    program
}
