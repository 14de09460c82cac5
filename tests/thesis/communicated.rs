//! The first duplication: which of the two communicated errors overloads the machine. The
//! thesis blames pots 10 and 11 ("the primary reason for the initial failure") and says the
//! Figure 4 program already implemented the corrected eq. 7a. In the emulation the pots alone
//! overload nothing; the sign error of the written eq. 7 overloads within 0.3 s, alone or with
//! them.

use crate::support::{load, patches, run_patch};
use patchboard_engine::{BuildOptions, Machine, PotMode, RunConfig};

fn sets(order: f64, speed: f64) -> [(String, String); 2] {
    [("theta0".into(), format!("{order}")), ("speed_ratio".into(), format!("{speed}"))]
}

#[test]
fn pots_10_and_11_as_sent_overload_nothing_in_20_s() {
    let patch = patches().join("fig4-as-communicated.yaml");
    for order in [35.0, -35.0, 20.0, -10.0, 5.0] {
        for speed in [1.0, 0.6, 0.25, 0.0] {
            let run = run_patch(&patch, &[], &sets(order, speed), PotMode::Settings, 20.0, 5e-4);
            assert!(run.overloads.is_empty(), "{order}° at V/V0 = {speed}: {:?}", run.overloads);
        }
    }
    // How close it comes, for docs/figures.md: the amplifiers nearest full scale on a 35° order,
    // leaving out those that sit at ±1 by design (the order, cos θ at 0, the limited flapper and spool).
    for file in ["fig4-baseline.yaml", "fig4-as-communicated.yaml"] {
        let p = load(&patches().join(file), &[], &sets(35.0, 1.0));
        let m = Machine::build(&p, &BuildOptions::default()).unwrap();
        let run = m.run(&RunConfig { t_end: 20.0, dt: 5e-4, peaks: true, ..RunConfig::default() }).unwrap();
        let mut peaks: Vec<_> = run
            .peaks
            .iter()
            .filter(|p| !["cmd", "inv_cmd", "cos_th", "amp_x", "int_z", "inv_z"].contains(&p.component.as_str()))
            .collect();
        peaks.sort_by(|a, b| b.peak.total_cmp(&a.peak));
        let top: Vec<String> =
            peaks.iter().take(4).map(|p| format!("{} {:.3} at {:.2} s", p.component, p.peak, p.at)).collect();
        println!("{file}: {}", top.join(", "));
    }
}

#[test]
fn the_sign_error_of_eq_7_overloads_within_0_3_s() {
    let eq7 = [patches().join("mods/eq7-as-written.yaml")];
    for (patch, first_at) in [("fig4-baseline.yaml", 0.2860), ("fig4-as-communicated.yaml", 0.2405)] {
        let run = run_patch(&patches().join(patch), &eq7, &sets(35.0, 1.0), PotMode::Settings, 1.0, 5e-4);
        let first = run.overloads.iter().min_by(|a, b| a.first.total_cmp(&b.first)).expect("it overloads");
        println!(
            "{patch} + eq. 7 as written: {} first at {} s, {} amplifiers",
            first.component,
            first.first,
            run.overloads.len()
        );
        assert_eq!(first.component, "sum_acc");
        assert!((first.first - first_at).abs() < 2e-3, "{patch}: first overload at {}", first.first);
        assert!(run.overloads.len() > 20, "{patch}: {} amplifiers", run.overloads.len());
    }
}
