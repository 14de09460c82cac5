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
    // Pot 10: .4060 printed against 0.4041 computed; pot 11: .6060 against 0.6071; pot 24: the
    // project's ε reading against the unexplained printed .0010.
    assert_eq!(bad, ["pot10", "pot11", "pot24"]);
    let p10 = rows.iter().find(|r| r.pot == "pot10").unwrap();
    assert!((p10.computed.unwrap() - 0.4041).abs() < 5e-5);
    assert_eq!(p10.setting, Some(0.406));
    assert!(p10.reason.as_deref().unwrap().contains("fresh computation"));
    assert!(rows.iter().filter(|r| r.pot.starts_with("pot") && r.pot[3..].parse::<u32>().is_ok()).count() == 32);
}

#[test]
fn communicated_pots_10_and_11_are_caught() {
    let rows = rows("fig4-as-communicated.yaml");
    for id in ["pot10", "pot11"] {
        let r = rows.iter().find(|r| r.pot == id).unwrap();
        assert!(!r.ok(), "{r:?}");
        assert!(r.reason.as_deref().unwrap().contains("as first communicated"), "{r:?}");
    }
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
    for key in ["\"pot\"", "\"expression\"", "\"computed\"", "\"setting\"", "\"published\"", "\"status\""] {
        assert!(text.contains(key), "{key}");
    }
}

/// No amplifier of the corrected baseline leaves ±1 for orders up to ±35° at V/V0 ≤ 1.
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
