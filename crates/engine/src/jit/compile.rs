//! The compile driver: two Cranelift modules per program shape, the step's first (a run spends
//! its time there, and may take it natively while the rest is being made), holding five
//! functions.
//!
//! - `pb_eval`: one whole evaluation (every signal stored, the rates);
//! - `pb_rates`: the rates alone (signals stored only where a called-back block reads them);
//! - `pb_live`: the modes the stored signals call for;
//! - `pb_within`: whether every stored amplifier signal is within ±1 and every watched input
//!   within its range;
//! - `pb_step`: a whole RK4 step from (t, x₀) with rates k₁, its three inner evaluations
//!   inline, to x₁, computed as `solver::rk4_step` computes it and put back within its stops;
//!   then, at the step's end, the whole evaluation, the lamps' check, the mode decision and
//!   whether every state is sane at once, on the values in registers (`Program::step_end`);
//!   and, while the steps are plain, the next one from there, to the next grid point, up to
//!   the frame's count (`Program::plain_run`): one call for the steps between two samples.

use super::emitter::Emitter;
use super::frame::Frame;
use super::layout::Layout;
use super::{Code, StepCode};
use crate::program::Program;
use cranelift_codegen::ir::types::{F64, I32};
use cranelift_codegen::ir::{AbiParam, InstBuilder, MemFlagsData, UserFuncName, Value};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, FuncId, Linkage, Module};
use std::mem::offset_of;

/// The five entry points compiled for a program (the module doc says what each computes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Entry {
    Eval,
    Rates,
    Live,
    Within,
    Step,
    Run,
}

/// What every function of a program is compiled from: the program, its layout, the sine and
/// cosine generators computed together, which signals are stored.
struct Source<'a> {
    p: &'a Program,
    layout: &'a Layout,
    fused: Vec<Option<usize>>,
    all: Vec<bool>,
    read_back: Vec<bool>,
}

impl<'a> Source<'a> {
    fn new(p: &'a Program, layout: &'a Layout) -> Result<Source<'a>, String> {
        if cfg!(not(target_pointer_width = "64")) {
            return Err("native code is made only on 64-bit hosts".into());
        }
        // Which signals a called-back block reads: even the rates-only evaluation stores those.
        let mut read_back = vec![false; p.signals];
        for (_, op) in &p.ops {
            if !op.inline() {
                for t in op.inputs() {
                    read_back[t.src as usize] = true;
                }
            }
        }
        let fused = crate::components::sincos::pairs(&p.ops);
        Ok(Source { p, layout, fused, all: vec![true; p.signals], read_back })
    }

    /// Function `name` (computing `what`) defined in `module`.
    fn define(
        &self,
        module: &mut JITModule,
        imports: [FuncId; 4],
        (name, what): (&str, Entry),
    ) -> Result<FuncId, String> {
        let (p, l) = (self.p, self.layout);
        let returns = matches!(what, Entry::Live | Entry::Within | Entry::Step | Entry::Run);
        let source = (p.signals, &l.numbers[..], &self.fused[..]);
        let (id, (used, expected)) = function(module, imports, (name, returns), source, |e, frame| {
            let (mf, ptr) = (MemFlagsData::trusted(), e.ptr);
            let field = |e: &mut Emitter, ty, off: usize| e.b.ins().load(ty, mf, frame, off as i32);
            let x = field(e, ptr, offset_of!(Frame, x));
            let dx = field(e, ptr, offset_of!(Frame, dx));
            let counts = Counts { eval: l.eval_count, ranges: l.range_at, all: l.numbers.len() };
            let stored = [&self.all[..], &self.read_back[..]];
            let expected = body(e, what, (p, &l.stops), frame, [x, dx], &counts, stored);
            (e.next as usize, expected)
        })?;
        if used != expected {
            return Err(format!(
                "the layout and the emitter of `{name}` disagree ({used} numbers emitted, {expected} laid out)"
            ));
        }
        Ok(id)
    }
}

/// Function `name` of one argument, the frame (returning an `i32` where `returns`), defined in
/// `module`: `body` writes it, returns included, with an emitter on `numbers` for a program of
/// `signals` signals (`fused`: its paired sine and cosine generators), and what it gives back
/// comes back with the function. `PATCHBOARD_JIT_DUMP=name` prints its machine code.
pub(super) fn function<R>(
    module: &mut JITModule,
    imports: [FuncId; 4],
    (name, returns): (&str, bool),
    (signals, numbers, fused): (usize, &[f64], &[Option<usize>]),
    body: impl FnOnce(&mut Emitter, Value) -> R,
) -> Result<(FuncId, R), String> {
    let ptr = module.target_config().pointer_type();
    let mut ctx = module.make_context();
    ctx.func.signature.params.push(AbiParam::new(ptr));
    if returns {
        ctx.func.signature.returns.push(AbiParam::new(I32));
    }
    let mut fbc = FunctionBuilderContext::new();
    let out = {
        let mut b = FunctionBuilder::new(&mut ctx.func, &mut fbc);
        let entry = b.create_block();
        b.append_block_params_for_function_params(entry);
        b.switch_to_block(entry);
        b.seal_block(entry);
        let frame = b.block_params(entry)[0];
        let refs = imports.map(|id| module.declare_func_in_func(id, b.func));
        let mut e = Emitter::new(&mut b, frame, ptr, signals, refs, numbers, fused.to_vec());
        let out = body(&mut e, frame);
        b.finalize(module.target_config());
        out
    };
    let id = module.declare_function(name, Linkage::Local, &ctx.func.signature).map_err(failed)?;
    ctx.func.name = UserFuncName::user(0, id.as_u32());
    let dump = std::env::var("PATCHBOARD_JIT_DUMP").ok().filter(|d| d == name);
    ctx.set_disasm(dump.is_some());
    module.define_function(id, &mut ctx).map_err(failed)?;
    if dump.is_some() {
        if let Some(c) = ctx.compiled_code() {
            eprintln!("{}", c.vcode.as_deref().unwrap_or(""));
        }
    }
    module.clear_context(&mut ctx);
    Ok((id, out))
}

/// Compiles `p`'s whole step (`pb_step`), laid out as `layout`; why not when the host has no
/// code generator or the code cannot be made.
pub(crate) fn step_code(p: &Program, layout: &Layout) -> Result<StepCode, String> {
    let source = Source::new(p, layout)?;
    let (mut module, imports) = module()?;
    let id = source.define(&mut module, imports, ("pb_step", Entry::Step))?;
    module.finalize_definitions().map_err(failed)?;
    // SAFETY: the function was defined above with the signature transmuted to, under the
    // host's default calling convention, which is `extern "C"`'s.
    let step = unsafe { std::mem::transmute::<*const u8, super::LiveFn>(module.get_finalized_function(id)) };
    Ok(StepCode { step, _memory: super::Memory(Some(module)) })
}

/// Compiles the rest of `p`'s code (`pb_eval`, `pb_rates`, `pb_live`, `pb_within`, `pb_run`),
/// as `step_code`.
pub(crate) fn rest_code(p: &Program, layout: &Layout) -> Result<Code, String> {
    let source = Source::new(p, layout)?;
    let (mut module, imports) = module()?;
    let functions = [
        ("pb_eval", Entry::Eval),
        ("pb_rates", Entry::Rates),
        ("pb_live", Entry::Live),
        ("pb_within", Entry::Within),
        ("pb_run", Entry::Run),
    ];
    let ids = functions.map(|f| source.define(&mut module, imports, f));
    let ids: Vec<FuncId> = ids.into_iter().collect::<Result<_, _>>()?;
    module.finalize_definitions().map_err(failed)?;
    let code = |k: usize| module.get_finalized_function(ids[k]);
    // SAFETY: each function was defined above with the signature transmuted to, under the
    // host's default calling convention, which is `extern "C"`'s.
    let code = unsafe {
        Code {
            eval: std::mem::transmute::<*const u8, super::EvalFn>(code(0)),
            rates: std::mem::transmute::<*const u8, super::EvalFn>(code(1)),
            live: std::mem::transmute::<*const u8, super::LiveFn>(code(2)),
            within: std::mem::transmute::<*const u8, super::LiveFn>(code(3)),
            run: std::mem::transmute::<*const u8, super::LiveFn>(code(4)),
            shape: layout.shape,
            consts: layout.numbers.len(),
            _memory: super::Memory(None),
        }
    };
    Ok(Code { _memory: super::Memory(Some(module)), ..code })
}

/// A module for the host, with the four functions native code calls imported: `sin`, `cos`,
/// the call back for an op, `sincos`.
pub(super) fn module() -> Result<(JITModule, [FuncId; 4]), String> {
    let mut flags = settings::builder();
    flags.set("opt_level", "speed").map_err(|e| format!("the code generator refused a setting: {e}"))?;
    // The verifier checks Cranelift's own invariants on every function it makes: worth it in
    // its development, a quarter of the compile time in ours (the tests compare native code
    // with the interpreter bit for bit instead).
    flags.set("enable_verifier", "false").map_err(|e| format!("the code generator refused a setting: {e}"))?;
    let isa = cranelift_native::builder()
        .map_err(|e| format!("this host has no code generator: {e}"))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| format!("the code generator could not be set up: {e}"))?;
    let mut jb = JITBuilder::with_isa(isa, default_libcall_names());
    jb.symbol("pb_call_op", super::call_op as *const u8);
    jb.symbol("pb_sin", super::sin as *const u8);
    jb.symbol("pb_cos", super::cos as *const u8);
    jb.symbol("pb_sincos", super::sincos as *const u8);
    let mut module = JITModule::new(jb);
    let ptr = module.target_config().pointer_type();

    let mut unary = module.make_signature();
    unary.params.push(AbiParam::new(F64));
    unary.returns.push(AbiParam::new(F64));
    let mut callback = module.make_signature();
    callback.params.extend([AbiParam::new(ptr), AbiParam::new(I32)]);
    callback.returns.push(AbiParam::new(F64));
    let mut both = module.make_signature();
    both.params.extend([AbiParam::new(F64), AbiParam::new(ptr), AbiParam::new(ptr)]);
    let imports = [
        module.declare_function("pb_sin", Linkage::Import, &unary).map_err(failed)?,
        module.declare_function("pb_cos", Linkage::Import, &unary).map_err(failed)?,
        module.declare_function("pb_call_op", Linkage::Import, &callback).map_err(failed)?,
        module.declare_function("pb_sincos", Linkage::Import, &both).map_err(failed)?,
    ];
    Ok((module, imports))
}

/// Where each part of the laid-out numbers ends: the evaluation's, the mode decision's (where
/// the ranges' start), all.
struct Counts {
    eval: usize,
    ranges: usize,
    all: usize,
}

/// The body of function `what`, from the frame's `x` and `dx` (`all`: every signal stored;
/// `read_back`: those a called-back block reads); how many numbers it must have read. `stops`:
/// each limited integrator's state and the place of its lower stop among the numbers.
fn body(
    e: &mut Emitter,
    what: Entry,
    (p, stops): (&Program, &[(usize, usize)]),
    frame: Value,
    [x, dx]: [Value; 2],
    c: &Counts,
    [all, read_back]: [&[bool]; 2],
) -> usize {
    match what {
        Entry::Eval | Entry::Rates => {
            let xs = e.states(p, x);
            let free = e.free(p);
            e.signals(p, &xs, if what == Entry::Eval { all } else { read_back }, None);
            let rates = e.rates(p, &free);
            e.store_pairs(&rates, dx);
            e.b.ins().return_(&[]);
            c.eval
        }
        Entry::Live => {
            e.next = c.eval as i32;
            let xs = e.states(p, x);
            let differs = e.live(p, &xs);
            e.b.ins().return_(&[differs]);
            c.ranges
        }
        Entry::Within => {
            e.next = c.ranges as i32;
            let ok = e.within(p);
            e.b.ins().return_(&[ok]);
            c.all
        }
        Entry::Step => {
            super::step::one_step(e, (p, stops), frame, [x, dx], [all, read_back]);
            c.all
        }
        // Calls the step; reads no number itself.
        Entry::Run => {
            super::step::plain_run(e, p, frame, [x, dx]);
            0
        }
    }
}

pub(super) fn failed(e: cranelift_module::ModuleError) -> String {
    format!("the code generator failed: {e}")
}
