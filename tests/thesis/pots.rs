//! The pot check against Table II, and the scale of the corrected baseline.

use crate::support::{load, patches, root, run_patch};
use patchboard_engine::PotMode;
use patchboard_patch::potcheck::{check, PotTable};

fn rows(patch: &str) -> Vec<patchboard_patch::potcheck::PotRow> {
    let table = PotTable::load(&patches().join("table2.yaml")).unwrap();
    check(&load(&patches().join(patch), &[], &[]), Some(&table), table.tolerance)
}

#[test]
fn baseline_pots_agree_with_table_ii_except_where_the_thesis_itself_differs() {
    let rows = rows("fig4-baseline.yaml");
    let bad: Vec<&str> = rows.iter().filter(|r| !r.ok()).map(|r| r.pot.as_str()).collect();
    // Pot 10: .4060 printed against 0.4041 computed; pot 11: .6060 (the text's) against 0.6071.
    // Both are the thesis's own recomputations; nothing else is flagged.
    assert_eq!(bad, ["pot10", "pot11"]);
    let find = |id: &str| rows.iter().find(|r| r.pot == id).unwrap();
    let p10 = find("pot10");
    assert!((p10.computed.unwrap() - 0.4041).abs() < 5e-5);
    assert_eq!(p10.setting, Some(0.406));
    assert!(p10.reason.as_deref().unwrap().contains("fresh computation"));
    // Where each published number comes from: pot 11's corrected .6060 is the text's, not the
    // table's (Table II prints the .4654 first communicated).
    assert_eq!(p10.source.as_deref(), Some("Table II"));
    let p11 = find("pot11");
    assert_eq!((p11.published, p11.source.as_deref()), (Some(0.606), Some("the text")));
    assert!(p11.reason.as_deref().unwrap().contains("the published one (the text)"), "{p11:?}");
    // Pot 24 at the printed .0010: ε = 0.01 °/s.
    let p24 = find("pot24");
    assert!(p24.ok() && (p24.computed.unwrap() - 0.001).abs() < 1e-12 && p24.setting == Some(0.001), "{p24:?}");
    let numbered: Vec<_> =
        rows.iter().filter(|r| r.pot.starts_with("pot") && r.pot[3..].parse::<u32>().is_ok()).collect();
    assert_eq!(numbered.len(), 32);
    assert!(numbered.iter().all(|r| r.source.is_some()), "every published number has a source");
}

#[test]
fn communicated_pots_10_and_11_are_caught() {
    let rows = rows("fig4-as-communicated.yaml");
    for id in ["pot10", "pot11"] {
        let r = rows.iter().find(|r| r.pot == id).unwrap();
        assert!(!r.ok(), "{r:?}");
        assert!(r.reason.as_deref().unwrap().contains("as first communicated"), "{r:?}");
    }
    // Pot 11's .4654 is what Table II prints; the corrected .6060 is the text's.
    let p11 = rows.iter().find(|r| r.pot == "pot11").unwrap().reason.clone().unwrap();
    assert!(
        p11.contains("0.4654, the value first communicated (Table II); the text gives the corrected 0.6060"),
        "{p11}"
    );
    // Nothing but pots 10 and 11 differs from the baseline.
    let bad: Vec<&str> = rows.iter().filter(|r| !r.ok()).map(|r| r.pot.as_str()).collect();
    assert_eq!(bad, ["pot10", "pot11"]);
}

#[test]
fn pots_command_prints_json_and_fails_when_out_of_tolerance() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_patchboard"))
        .args(["pots", "patches/fig4-baseline.yaml", "--json"])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.trim_start().starts_with('['));
    for key in ["\"pot\"", "\"expression\"", "\"computed\"", "\"setting\"", "\"published\"", "\"source\"", "\"status\""]
    {
        assert!(text.contains(key), "{key}");
    }
}

/// No amplifier of the corrected baseline leaves ±1 for orders up to ±35° at V/V0 ≤ 1, over
/// the thesis's 20 s. (Not for ever: the stuck rudder creeps, and at 35° the y pen overloads
/// after a minute; `the_stuck_rudder_creeps_until_y_overloads` holds that.)
#[test]
fn corrected_baseline_never_overloads() {
    for order in [35.0, -35.0, 20.0, -10.0, 5.0, 1.0] {
        for speed in [1.0, 0.6, 0.25, 0.0] {
            let sets = [("theta0".to_string(), format!("{order}")), ("speed_ratio".to_string(), format!("{speed}"))];
            let run = run_patch(&patches().join("fig4-baseline.yaml"), &[], &sets, PotMode::Settings, 20.0, 5e-4);
            assert!(run.overloads.is_empty(), "{order}° at V/V0 = {speed}: {:?}", run.overloads);
            let theta = run.recording.column("theta").unwrap();
            let end = *theta.last().unwrap();
            // Short of the order by the ram mounting's give (A·P_L/K12 in y), the valve dead band
            // and stiction: about 1.3° at 35° against full hydrodynamic load.
            assert!((end - order).abs() < 1.5 && end * order >= 0.0, "{order}° at V/V0 = {speed}: ends at {end}");
        }
    }
}

/// Eq. 9's stick branch freezes θ̇ where it entered the band (just under ε = 0.01 °/s), so a
/// "stuck" rudder creeps: after a 35° order it is stuck from about 19 s, θ grows by ε every
/// second, and y, which the feedback holds short of y_max by the valve's dead band and the
/// linkage give, reaches it: sum_y overloads at about 61 s. With Karnopp's stick (the rate held
/// at zero in the band) the rudder stops and nothing overloads.
#[test]
fn the_stuck_rudder_creeps_until_y_overloads() {
    let sets = [("theta0".to_string(), "35".to_string())];
    let run = run_patch(&patches().join("fig4-baseline.yaml"), &[], &sets, PotMode::Settings, 70.0, 5e-4);
    let (t, w, theta) =
        (&run.recording.t, run.recording.column("theta_dot").unwrap(), run.recording.column("theta").unwrap());
    let at = |s: f64| t.iter().position(|&x| (x - s).abs() < 1e-9).unwrap();
    for k in at(20.0)..=at(60.0) {
        assert!(w[k] > 0.99 * 0.01 && w[k] <= 0.01, "θ̇ = {} at {} s: not held just under ε", w[k], t[k]);
    }
    let crept = theta[at(60.0)] - theta[at(20.0)];
    assert!((crept - 0.01 * 40.0).abs() < 1e-3, "θ creeps by {crept}° in 40 s");
    let first: Vec<(&str, f64)> = run.overloads.iter().map(|o| (o.component.as_str(), o.first)).collect();
    assert_eq!(first.len(), 1, "{first:?}");
    assert!(first[0].0 == "sum_y" && first[0].1 > 60.0 && first[0].1 < 62.0, "{first:?}");

    let karnopp = [patches().join("mods/karnopp-friction.yaml")];
    let run = run_patch(&patches().join("fig4-baseline.yaml"), &karnopp, &sets, PotMode::Settings, 100.0, 5e-4);
    assert!(run.overloads.is_empty(), "{:?}", run.overloads);
    let (w, theta) = (run.recording.column("theta_dot").unwrap(), run.recording.column("theta").unwrap());
    assert!(w.last().unwrap().abs() < 1e-6, "θ̇ = {}", w.last().unwrap());
    assert!((theta[at(60.0)] - theta.last().unwrap()).abs() < 1e-4, "θ moves after 60 s");
}
