//! The catalogue: physically meaningful effects a steering-gear engineer would suspect, each
//! a patch modification (`patches/hypotheses/ID.yaml`) whose free parameters are run inputs,
//! with bounds, units and the physics in one sentence.

/// A free parameter of a hypothesis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Param {
    /// The name in the report, e.g. `c`.
    pub name: &'static str,
    /// The run input of the mod that carries it.
    pub input: &'static str,
    pub unit: &'static str,
    pub lo: f64,
    pub hi: f64,
    /// The value at which the hypothesis leaves the patch as it is.
    pub neutral: f64,
}

/// One suspected effect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hypothesis {
    pub id: &'static str,
    pub label: &'static str,
    pub physics: &'static str,
    /// The modification file in the catalogue directory; `None` for effects outside the
    /// patch (the recorder).
    pub file: Option<&'static str>,
    pub params: &'static [Param],
}

const fn p(name: &'static str, input: &'static str, unit: &'static str, lo: f64, hi: f64, neutral: f64) -> Param {
    Param { name, input, unit, lo, hi, neutral }
}

pub const CATALOGUE: &[Hypothesis] = &[
    Hypothesis {
        id: "rate_damping",
        label: "rate damping −c·θ̇ (Figure 10, pot 33)",
        physics: "a viscous torque opposes the rudder's rate, whatever the ship's speed",
        file: Some("rate_damping.yaml"),
        params: &[p("c", "rd_c", "in-lbf per deg/s", 0.0, 2.0e5, 0.0)],
    },
    Hypothesis {
        id: "rate_damping_speed",
        label: "moving-stream damping −c0·(V/V0)·θ̇ (eqs. 39–42)",
        physics: "the stream damps a turning rudder in proportion to ship speed, and not at all at rest",
        file: Some("rate_damping_speed.yaml"),
        params: &[p("c0", "rds_c0", "in-lbf per deg/s at V0", 0.0, 2.0e5, 0.0)],
    },
    Hypothesis {
        id: "rate_damping_quadratic",
        label: "quadratic damping −k·θ̇·|θ̇| (Figure 16)",
        physics: "drag on the rudders turning in still water grows with the square of the rate",
        file: Some("rate_damping_quadratic.yaml"),
        params: &[p("k", "rdq_k", "in-lbf per (deg/s)²", 0.0, 2.0e4, 0.0)],
    },
    Hypothesis {
        id: "piston_leakage",
        label: "piston leakage cl·P_L",
        physics: "oil leaking past the ram piston bleeds the load pressure and so damps the ram",
        file: Some("piston_leakage.yaml"),
        params: &[p("cl", "pl_cl", "in³/s per psi", 0.0, 0.02, 0.0)],
    },
    Hypothesis {
        id: "friction_level",
        label: "friction level (T_s, T_c scaled)",
        physics: "the bearing and packing friction is larger or smaller than Table I's coefficients give",
        file: Some("friction_level.yaml"),
        params: &[p("scale", "fr_scale", "1", 0.1, 2.0, 1.0)],
    },
    Hypothesis {
        id: "hydraulic_compliance",
        label: "hydraulic compliance (K6 scaled)",
        physics: "entrained air or hose expansion makes the trapped oil softer or stiffer than K6",
        file: Some("hydraulic_compliance.yaml"),
        params: &[p("scale", "hc_scale", "1", 0.4, 3.0, 1.0)],
    },
    Hypothesis {
        id: "recorder_lag",
        label: "recorder lag τ on every channel",
        physics: "the recording equipment smooths and delays what it records (the NSRDC's first suspect)",
        file: None,
        params: &[p("tau", "", "s", 0.0, 0.5, 0.0)],
    },
    Hypothesis {
        id: "valve_dead_band",
        label: "valve dead band (spool overlap)",
        physics: "the spool laps its ports by more or less than Table I's dead band, so small errors move no oil",
        file: Some("valve_dead_band.yaml"),
        params: &[p("db", "vdb_db", "fraction of z_max", 0.0, 0.3, 0.05)],
    },
    Hypothesis {
        id: "supply_pressure",
        label: "supply pressure Ps",
        physics:
            "the pump delivers another pressure than 3,000 psi, which scales the valve's flow and the slewing rate",
        file: Some("supply_pressure.yaml"),
        params: &[p("Ps", "sp_ps", "psi", 1500.0, 5500.0, 3000.0)],
    },
];

pub fn find(id: &str) -> Option<&'static Hypothesis> {
    CATALOGUE.iter().find(|h| h.id == id)
}

/// The experiment that would tell two hypotheses apart.
pub fn separating_experiment(a: &str, b: &str) -> String {
    let pair = |x: &str, y: &str| (a == x && b == y) || (a == y && b == x);
    if pair("rate_damping", "rate_damping_speed") {
        "record at a second ship speed (or at rest): moving-stream damping scales with V, constant damping does not"
            .into()
    } else if pair("rate_damping", "rate_damping_quadratic") || pair("rate_damping_speed", "rate_damping_quadratic") {
        "record small orders as well as large: linear damping acts at low rates, quadratic damping only at high ones"
            .into()
    } else if pair("rate_damping", "piston_leakage") || pair("rate_damping_speed", "piston_leakage") {
        "record the rudder held against a steady load: leakage lets it drift, rate damping does not".into()
    } else if a == "recorder_lag" || b == "recorder_lag" {
        "record one channel with a second, faster instrument: a recorder lag shows as the difference".into()
    } else {
        "record at another ship speed and with orders of another size, and add the channels not yet recorded".into()
    }
}
