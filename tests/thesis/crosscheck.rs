//! The Figure 4 patch, run with `--pots computed`, must agree with equations 1–13 written
//! directly (`reference.rs`) within 1e-6 of full scale on θ, θ̇, P_L and z at every sample
//! (beyond what the equations' own answer moves when their changes are located ten times more
//! finely: 1e-13 for most runs, 6.6e-6 for the second-order spool's 10° order at V/V0 = 0.25):
//! 35°, 10° and −20° orders, V/V0 = 1, 0.6, 0.25, with and without each modification, the
//! program as first communicated, eq. 7 as written, and the hypotheses of chapter IV and
//! Karnopp's friction at other values than their mods'. This is what proves the wiring.

use crate::support::{patches, run_patch};
use patchboard_engine::PotMode;
use patchboard_thesis::reference::{Gear, Mods, Spool};

const I: f64 = 9100.0;

struct Case {
    /// The patch file under `patches/`.
    patch: &'static str,
    mods: &'static [&'static str],
    sets: &'static [(&'static str, &'static str)],
    /// How long to run: 10 s for most; longer where the case's point is the hold (the stick
    /// branch); short where the run diverges (beyond a few seconds both sides are hundreds of
    /// full scales, and there rounding, not the equations, decides the difference).
    t_end: f64,
    orders: &'static [f64],
    reference: fn(speed: f64) -> Mods,
}

const FIG4: &str = "fig4-baseline.yaml";
const SENT: &str = "fig4-as-communicated.yaml";
/// 35° and 10° as before; −20° also exercises the retracting throw of eq. 5 (the
/// unequal-area ram's other supply term).
const ORDERS: &[f64] = &[35.0, 10.0, -20.0];

const fn case(mods: &'static [&'static str], reference: fn(f64) -> Mods) -> Case {
    Case { patch: FIG4, mods, sets: &[], t_end: 10.0, orders: ORDERS, reference }
}

const CASES: &[Case] = &[
    case(&[], |_| Mods::default()),
    Case {
        sets: &[("a33", "0.12")],
        ..case(&["mods/fig10-viscous-damping.yaml"], |_| Mods { damping: 100.0 * I * 0.12, ..Mods::default() })
    },
    Case {
        sets: &[("a33", "0.005")],
        ..case(&["mods/fig10-viscous-damping.yaml"], |_| Mods { damping: 100.0 * I * 0.005, ..Mods::default() })
    },
    // Eq. 41 for two flat-plate rudders, C = S = 10 ft, ρ = 64 lbm/ft³, V = speed·35 ft/s, in in-lbf per deg/s.
    case(&["mods/fig10-moving-stream.yaml"], |v| {
        let c = 2.0 * std::f64::consts::PI / 8.0
            * (64.0 / 32.174)
            * 1000.0
            * 10.0
            * 35.0
            * v
            * (std::f64::consts::PI / 180.0)
            * 12.0;
        Mods { damping: c, ..Mods::default() }
    }),
    case(&["mods/fig16-still-water-drag.yaml"], |_| Mods { drag: 88.0, ..Mods::default() }),
    case(&["mods/crosshead.yaml"], |_| Mods { damping: 100.0 * I * 0.00412, ..Mods::default() }),
    case(&["mods/frictionless.yaml"], |_| Mods { frictionless: true, ..Mods::default() }),
    // Figure 12 as captioned: a33 = 0.12 with T_F = 0.
    Case {
        sets: &[("a33", "0.12")],
        ..case(&["mods/frictionless.yaml", "mods/fig10-viscous-damping.yaml"], |_| Mods {
            damping: 100.0 * I * 0.12,
            frictionless: true,
            ..Mods::default()
        })
    },
    // The program as first communicated: pots 10 and 11 with K6 alone (and gain 20).
    Case { patch: SENT, ..case(&[], |_| Mods { pots_as_sent: true, ..Mods::default() }) },
    // Eq. 7 as written, alone and with the communicated pots: both diverge within a second.
    Case { t_end: 0.3, ..case(&["mods/eq7-as-written.yaml"], |_| Mods { eq7_as_written: true, ..Mods::default() }) },
    Case {
        patch: SENT,
        t_end: 0.3,
        ..case(&["mods/eq7-as-written.yaml"], |_| Mods { eq7_as_written: true, pots_as_sent: true, ..Mods::default() })
    },
    // Karnopp's stick, through the hold where the rudder sticks and slips.
    Case { t_end: 30.0, ..case(&["mods/karnopp-friction.yaml"], |_| Mods { karnopp: 100.0, ..Mods::default() }) },
    Case {
        t_end: 30.0,
        sets: &[("kf_rate", "37")],
        ..case(&["hypotheses/karnopp_friction.yaml"], |_| Mods { karnopp: 37.0, ..Mods::default() })
    },
    // Chapter IV: the uncompensated ram and the second-order spool, as mods and as hypotheses.
    case(&["mods/uncompensated-actuator.yaml"], |_| Mods { area_ratio: 2.0, ..Mods::default() }),
    Case {
        sets: &[("ua_phi", "1.6")],
        ..case(&["hypotheses/uncompensated_actuator.yaml"], |_| Mods { area_ratio: 1.6, ..Mods::default() })
    },
    case(&["mods/servovalve-second-order.yaml"], |_| Mods {
        spool: Some(Spool { omega: 100.0, share: 1.0 }),
        ..Mods::default()
    }),
    Case {
        sets: &[("sv_share", "0.4"), ("sv_omega", "30")],
        ..case(&["hypotheses/servovalve_second_order.yaml"], |_| Mods {
            spool: Some(Spool { omega: 30.0, share: 0.4 }),
            ..Mods::default()
        })
    },
];

/// Largest error on each channel, in fractions of its full scale.
fn worst(order: f64, speed: f64, case: &Case) -> [f64; 4] {
    worst_of(case.patch, order, speed, case, PotMode::Computed)
}

fn worst_of(patch: &str, order: f64, speed: f64, case: &Case, pots: PotMode) -> [f64; 4] {
    let mut sets: Vec<(String, String)> = case.sets.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
    sets.push(("theta0".into(), format!("{order}")));
    sets.push(("speed_ratio".into(), format!("{speed}")));
    let mods: Vec<_> = case.mods.iter().map(|m| patches().join(m)).collect();
    let run = run_patch(&patches().join(patch), &mods, &sets, pots, case.t_end, 5e-4);
    let rec = &run.recording;
    let cols = ["theta", "theta_dot", "p_l", "z"].map(|c| rec.column(c).expect("pen"));
    let scale = [35.0, 10.0, 3000.0, 0.5];
    let gear = Gear { theta0: order, speed_ratio: speed, mods: (case.reference)(speed) };
    let reference = gear.run(case.t_end, 5e-4, 0.01);
    assert_eq!(reference.len(), rec.t.len(), "sample counts");
    let mut w = [0.0f64; 4];
    for (k, r) in reference.iter().enumerate() {
        assert!((r[0] - rec.t[k]).abs() < 1e-9, "sample times differ at {k}");
        for c in 0..4 {
            w[c] = w[c].max((cols[c][k] - r[c + 1]).abs() / scale[c]);
        }
    }
    w
}

/// How far the equations' own answer moves when every change is located ten times more
/// finely (fractions of full scale, the largest over the channels): a run that passes a
/// switch nearly grazing it is no better determined than that, and two implementations of the
/// same method can agree no closer.
fn conditioning(order: f64, speed: f64, case: &Case) -> f64 {
    let gear = Gear { theta0: order, speed_ratio: speed, mods: (case.reference)(speed) };
    let tol = 1e-12 * case.t_end.max(1.0);
    let (a, b) = (gear.run_located(case.t_end, 5e-4, 0.01, tol), gear.run_located(case.t_end, 5e-4, 0.01, tol / 10.0));
    differences(&a, &b).into_iter().fold(0.0, f64::max)
}

#[test]
fn figure4_patch_reproduces_equations_1_to_13() {
    let mut report = String::new();
    let mut failed = false;
    for case in CASES {
        for &order in case.orders {
            for speed in [1.0, 0.6, 0.25] {
                let w = worst(order, speed, case);
                // Never beyond 1e-5 of full scale, however ill-conditioned the run.
                let spread = conditioning(order, speed, case).min(1e-5);
                let bad = w.iter().any(|&e| e > 1e-6 + spread);
                failed |= bad;
                report.push_str(&format!(
                    "{}{:<60} {:>3} s {order:>4}° V/V0={speed:<4}  θ {:.1e}  θ̇ {:.1e}  P_L {:.1e}  z {:.1e}  (conditioning {spread:.1e})\n",
                    if bad { "FAIL " } else { "     " },
                    format!("{} {} {:?}", case.patch, case.mods.join("+"), case.sets),
                    case.t_end,
                    w[0],
                    w[1],
                    w[2],
                    w[3]
                ));
            }
        }
    }
    println!("{report}");
    assert!(!failed, "largest errors (fraction of full scale; limit 1e-6 beyond the run's conditioning):\n{report}");
}

/// The check has teeth: the dial settings as printed (pot 10 at .406 against .4041 computed)
/// already move P_L measurably; pots 10 and 11 as first communicated move θ̇ and P_L by
/// percents of full scale; the sign error of eq. 7 as written is nowhere near.
#[test]
fn crosscheck_detects_wrong_pots_and_the_communicated_errors() {
    let baseline = &CASES[0];
    let printed = worst_of(FIG4, 35.0, 1.0, baseline, PotMode::Settings);
    println!("printed settings: {printed:?}");
    assert!(printed.iter().cloned().fold(0.0, f64::max) > 1e-4, "{printed:?}");
    let communicated = worst_of(SENT, 35.0, 1.0, baseline, PotMode::Computed);
    println!("pots 10, 11 as communicated: {communicated:?}");
    assert!(communicated[1] > 0.01 && communicated[2] > 0.01, "{communicated:?}");
    let written = Case { t_end: 1.0, ..case(&["mods/eq7-as-written.yaml"], |_| Mods::default()) };
    let written = worst_of(FIG4, 35.0, 1.0, &written, PotMode::Computed);
    println!("eq. 7 as written: {written:?}");
    assert!(written.iter().all(|&e| e > 0.05), "{written:?}");
}

fn differences(a: &[[f64; 5]], b: &[[f64; 5]]) -> [f64; 4] {
    let scale = [35.0, 10.0, 3000.0, 0.5];
    let mut w = [0.0f64; 4];
    for (x, y) in a.iter().zip(b) {
        for c in 0..4 {
            w[c] = w[c].max((x[c + 1] - y[c + 1]).abs() / scale[c]);
        }
    }
    w
}

/// Eq. 9's creep through a 60 s hold (y reaches y_max at about 61 s). The hold sticks and
/// slips, and a break-away comes when T_d touches T_s almost tangentially, so where within its
/// 10⁻¹¹ s tolerance a change is placed moves the following slip's θ̇ by parts in 10⁶: the
/// equations disagree with themselves that much when only their location tolerance changes.
/// The patch must agree with them as closely as that (θ, which integrates the slips, to 1e-6).
#[test]
fn the_long_creep_agrees_as_closely_as_the_equations_agree_with_themselves() {
    let case = Case { t_end: 60.0, ..case(&[], |_| Mods::default()) };
    for speed in [1.0, 0.6, 0.25] {
        let gear = Gear { theta0: 35.0, speed_ratio: speed, mods: Mods::default() };
        let located = gear.run(60.0, 5e-4, 0.01);
        let coarser = gear.run_located(60.0, 5e-4, 0.01, 1e-10);
        let spread = differences(&located, &coarser);
        let patch = worst_of(FIG4, 35.0, speed, &case, PotMode::Computed);
        println!("V/V0 = {speed}: patch {patch:?}, the equations located to 1e-10 s {spread:?}");
        assert!(patch[0] < 1e-6, "θ: {patch:?}");
        for c in 0..4 {
            assert!(patch[c] <= 1e-6f64.max(3.0 * spread[c]), "channel {c}: patch {patch:?}, spread {spread:?}");
        }
    }
}
