//! The frame native code is handed: its layout is the code's contract.

/// What native code is handed: the instant, the buffers, the numbers and the program (for
/// the blocks it calls back for). Its layout is the code's contract.
#[repr(C)]
pub struct Frame {
    pub tp: f64,
    pub pp: f64,
    pub x: *const f64,
    pub v: *mut f64,
    pub dx: *mut f64,
    pub switches: *const f64,
    pub stops: *const i8,
    pub held: *const f64,
    pub consts: *const f64,
    /// The program (a `*const Program`), for the blocks native code calls back for.
    pub program: *const (),
    /// Where the mode decision writes the modes the signals call for.
    pub out_switches: *mut f64,
    pub out_stops: *mut i8,
    /// A whole step: its start (machine time), size, β, where the new state goes and where
    /// the rates at its end go (the step's end is at the frame's `tp`).
    pub t: f64,
    pub h: f64,
    pub beta: f64,
    pub x1: *mut f64,
    pub f1: *mut f64,
    /// A run's chained sensitivities (`chain.rs`): the blocks' partials, and for one block of
    /// four outputs which of them are on, their adjoints (four a signal), and how the changed
    /// gains of every direction move them (four a direction).
    pub coef: *mut f64,
    pub on: *const f64,
    pub adj: *mut f64,
    pub dp: *mut f64,
    /// A run of plain steps (`pb_run` takes up to `n` of them in one call): after the first,
    /// step j ends at grid point `grid + j` of `h0` (machine time); a step is plain when its
    /// bits under `mask` (7 where the modes count, else 6) are 6: within, sane and, where they
    /// count, the modes unchanged. Back from the call: the smallest and largest of the plain
    /// steps taken.
    pub grid: u64,
    pub h0: f64,
    pub n: u64,
    pub mask: u64,
    pub h_min: f64,
    pub h_max: f64,
    /// The step's code (`pb_step`), which `pb_run` calls.
    pub step: *const u8,
}
