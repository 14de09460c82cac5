//! From a patch to a runnable machine: build every component, resolve every wire, order the
//! algebraic blocks with petgraph, refuse loops that no integrator breaks.

use crate::build::{Ctx, Input, PotMode};
use crate::components::{Block, Term, KINDS};
use crate::program::{Hold, Program};
use patchboard_patch::{closest, Diagnostic, Diagnostics, Patch, Pen};
use petgraph::algo::{tarjan_scc, toposort};
use petgraph::graph::{DiGraph, NodeIndex};
use std::collections::HashMap;

/// How to build a machine from a patch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BuildOptions {
    pub pots: PotMode,
}

/// A validated, compiled patch, ready to run any number of times.
#[derive(Debug, Clone)]
pub struct Machine {
    pub(crate) program: Program,
    pub(crate) ids: Vec<String>,
    pub(crate) kinds: Vec<String>,
    pub(crate) pens: Vec<(Pen, u32)>,
    /// Component indices in evaluation order (algebraic blocks), then the integrators.
    pub(crate) order: Vec<u32>,
    pub(crate) settings: Vec<(String, f64)>,
    pub name: String,
}

impl Machine {
    /// Validates and compiles; every mistake comes back at once.
    pub fn build(patch: &Patch, options: &BuildOptions) -> Result<Machine, Diagnostics> {
        let mut diags = Diagnostics::default();
        let mut blocks: Vec<Option<Block<Input>>> = Vec::with_capacity(patch.components.len());
        for component in &patch.components {
            let Some(kind) = KINDS.iter().find(|k| k.name == component.kind) else {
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
                blocks.push(None);
                continue;
            };
            let mut ctx = Ctx { patch, component, pots: options.pots, diags: &mut diags };
            blocks.push((kind.build)(&mut ctx));
        }

        let index: HashMap<&str, u32> =
            patch.components.iter().enumerate().map(|(i, c)| (c.id.as_str(), i as u32)).collect();
        link_feedback_pots(patch, &mut blocks, &index, &mut diags);
        let ids = || patch.components.iter().map(|c| c.id.as_str());
        let unknown = |input: &Input, owner: &str, diags: &mut Diagnostics| {
            let mut d = Diagnostic::new(
                input.location.clone(),
                format!("input `{}` names no component of the patch", input.source),
            )
            .component(owner);
            if let Some(s) = closest(&input.source, ids()) {
                d = d.help(format!("did you mean `{s}`?"));
            }
            diags.push(d);
        };
        for (c, block) in patch.components.iter().zip(&blocks) {
            for input in block.iter().flat_map(|b| b.inputs()) {
                if !index.contains_key(input.source.as_str()) {
                    unknown(input, &c.id, &mut diags);
                }
            }
        }
        let mut pens = Vec::new();
        for pen in &patch.pens {
            match index.get(pen.signal.as_str()) {
                Some(&i) => pens.push((pen.clone(), i)),
                None => {
                    let mut d = Diagnostic::new(
                        pen.location.clone(),
                        format!("pen `{}` records `{}`, which is no component of the patch", pen.id, pen.signal),
                    );
                    if let Some(s) = closest(&pen.signal, ids()) {
                        d = d.help(format!("did you mean `{s}`?"));
                    }
                    diags.push(d);
                }
            }
        }
        if !diags.is_empty() {
            return Err(diags.into_result(()).unwrap_err());
        }
        let blocks: Vec<Block<Input>> =
            blocks.into_iter().map(|b| b.expect("no diagnostics, so every block was built")).collect();
        let order = evaluation_order(patch, &blocks, &index).map_err(Diagnostics::from)?;

        let settings = patch
            .components
            .iter()
            .zip(&blocks)
            .filter_map(|(c, b)| match b {
                Block::Potentiometer(p) => Some((c.id.clone(), p.setting)),
                _ => None,
            })
            .collect();
        let keep: Vec<u32> = pens.iter().map(|(_, s)| *s).collect();
        let program = lower(patch, blocks, &order, &index, &keep);
        let mut full_order = order;
        full_order.extend(program.states.iter().map(|(dst, _)| *dst));
        Ok(Machine {
            program,
            ids: patch.components.iter().map(|c| c.id.clone()).collect(),
            kinds: patch.components.iter().map(|c| c.kind.clone()).collect(),
            pens,
            order: full_order,
            settings,
            name: patch.name.clone(),
        })
    }

    /// `(id, kind)` in the order the machine evaluates them; integrators last.
    pub fn order(&self) -> impl Iterator<Item = (&str, &str)> {
        self.order.iter().map(|&i| (self.ids[i as usize].as_str(), self.kinds[i as usize].as_str()))
    }

    pub fn pens(&self) -> impl Iterator<Item = &Pen> {
        self.pens.iter().map(|(p, _)| p)
    }

    /// The pot settings this machine uses, by id.
    pub fn pot_settings(&self) -> &[(String, f64)] {
        &self.settings
    }

    pub fn program(&self) -> &Program {
        &self.program
    }

    pub fn component_count(&self) -> usize {
        self.ids.len()
    }

    /// The signal index of a component, for reading a run's raw signals.
    pub fn signal(&self, id: &str) -> Option<usize> {
        self.ids.iter().position(|i| i == id)
    }

    pub(crate) fn id(&self, signal: u32) -> &str {
        &self.ids[signal as usize]
    }
}

/// A summer with `feedback: POT` divides by that pot's setting; the pot must take the
/// summer's output as its input, as it does on the board.
fn link_feedback_pots(
    patch: &Patch,
    blocks: &mut [Option<Block<Input>>],
    index: &HashMap<&str, u32>,
    diags: &mut Diagnostics,
) {
    for i in 0..blocks.len() {
        let Some(Block::Summer(s)) = &blocks[i] else { continue };
        let Some((pot, at)) = s.feedback.clone() else { continue };
        let me = &patch.components[i].id;
        let setting = match index.get(pot.as_str()).and_then(|&j| blocks[j as usize].as_ref()) {
            Some(Block::Potentiometer(p)) if p.input.source == *me && p.setting > 0.0 => Ok(p.setting),
            Some(Block::Potentiometer(p)) if p.input.source != *me => {
                Err(format!("feedback pot `{pot}` takes its input from `{}`, not from this summer", p.input.source))
            }
            Some(Block::Potentiometer(_)) => {
                Err(format!("feedback pot `{pot}` is set to 0: the amplifier would have no feedback"))
            }
            Some(_) => Err(format!("feedback `{pot}` is not a pot")),
            None if index.contains_key(pot.as_str()) => continue,
            None => Err(format!("feedback pot `{pot}` names no component of the patch")),
        };
        match setting {
            Ok(a) => {
                if let Some(Block::Summer(s)) = &mut blocks[i] {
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
}

/// Topological order of the blocks whose outputs follow their inputs at once; a cycle among
/// them is an algebraic loop, reported with every component on it.
fn evaluation_order(
    patch: &Patch,
    blocks: &[Block<Input>],
    index: &HashMap<&str, u32>,
) -> Result<Vec<u32>, Diagnostic> {
    let mut g: DiGraph<u32, ()> = DiGraph::with_capacity(blocks.len(), blocks.len() * 2);
    let nodes: Vec<NodeIndex> = (0..blocks.len() as u32).map(|i| g.add_node(i)).collect();
    for (i, b) in blocks.iter().enumerate() {
        if b.feeds_through() {
            for input in b.inputs() {
                g.add_edge(nodes[index[input.source.as_str()] as usize], nodes[i], ());
            }
        }
    }
    match toposort(&g, None) {
        Ok(sorted) => Ok(sorted
            .into_iter()
            .map(|n| g[n])
            .filter(|&i| !matches!(blocks[i as usize], Block::Integrator(_)))
            .collect()),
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
            .help("every feedback loop on the patch board must pass through an integrator (or a sample-hold)"))
        }
    }
}

/// A pot or a unit inverter is linear, so each input it feeds can read its source directly
/// with the gain multiplied: `Term { src: pot, gain: g }` becomes `Term { src: u, gain: g·a }`.
/// What a pen records stays computed; nothing else observes these signals (a pot cannot
/// overload, and a unit inverter overloads exactly when its input does).
fn folding(blocks: &[Block<Term>], keep: &[u32]) -> Vec<Option<Term>> {
    let mut alias: Vec<Option<Term>> = blocks
        .iter()
        .enumerate()
        .map(|(i, b)| match b {
            _ if keep.contains(&(i as u32)) => None,
            Block::Potentiometer(p) => Some(Term { src: p.input.src, gain: p.input.gain * p.setting }),
            Block::Summer(s)
                if s.inputs.len() == 1 && s.scale == 1.0 && s.limits.is_none() && s.inputs[0].gain.abs() == 1.0 =>
            {
                Some(Term { src: s.inputs[0].src, gain: -s.inputs[0].gain })
            }
            _ => None,
        })
        .collect();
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

/// Replaces ids by signal indices, folds pots and inverters into gains, and lays the
/// blocks out flat.
fn lower(patch: &Patch, blocks: Vec<Block<Input>>, order: &[u32], index: &HashMap<&str, u32>, keep: &[u32]) -> Program {
    let mut resolve = |i: Input| Term { src: index[i.source.as_str()], gain: i.gain };
    let compiled: Vec<Block<Term>> = blocks.into_iter().map(|b| b.map(&mut resolve)).collect();
    let alias = folding(&compiled, keep);
    let mut fold = |t: Term| match alias[t.src as usize] {
        Some(a) => Term { src: a.src, gain: t.gain * a.gain },
        None => t,
    };
    let mut compiled: Vec<Option<Block<Term>>> = compiled
        .into_iter()
        .enumerate()
        .map(|(i, b)| if alias[i].is_some() { None } else { Some(b.map(&mut fold)) })
        .collect();
    let mut program = Program {
        ops: Vec::with_capacity(order.len()),
        states: Vec::new(),
        comparators: 0,
        comparator_signals: Vec::new(),
        holds: Vec::new(),
        signals: compiled.len(),
        amplifiers: Vec::new(),
        breaks: Vec::new(),
        time_scale: patch.time_scale,
    };
    for (i, b) in compiled.iter_mut().enumerate() {
        if let Some(Block::Integrator(integ)) = b {
            program.states.push((i as u32, integ.clone()));
        }
        if b.as_ref().is_some_and(|b| b.can_overload()) {
            program.amplifiers.push(i as u32);
        }
    }
    for &i in order {
        let Some(mut b) = compiled[i as usize].take() else { continue }; // folded away
        match &mut b {
            Block::Comparator(c) => {
                c.slot = program.comparators as u32;
                program.comparators += 1;
                program.comparator_signals.push(i);
            }
            Block::TrackHold(h) => {
                h.slot = program.holds.len() as u32;
                program.holds.push(Hold::Track { input: h.input, control: h.control });
            }
            Block::Relay(r) => {
                r.slot = program.holds.len() as u32;
                program.holds.push(Hold::Relay { inputs: r.inputs.clone(), on: r.on, off: r.off });
            }
            Block::SampleHold(h) => {
                h.slot = program.holds.len() as u32;
                program.holds.push(Hold::Sample { input: h.input, period: h.period });
            }
            Block::Command(c) => program.breaks.extend(c.function.breaks()),
            _ => {}
        }
        program.ops.push((i, b));
    }
    program.breaks.sort_by(f64::total_cmp);
    program.breaks.dedup();
    program
}
