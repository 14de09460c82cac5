//! Bad patches and their messages, as golden files: `tests/data/err/NAME.yaml` beside
//! `NAME.txt`. Refresh with `PATCHBOARD_BLESS=1 cargo test` and read the diff.

use crate::support::root;
use patchboard_engine::{BuildOptions, Machine};
use patchboard_patch::Patch;
use std::path::Path;

/// Everything a user would be told about the patch (and its mod, `NAME.mod.yaml` applied to
/// `base.yaml`), with paths relative to the repository.
fn messages(name: &str) -> String {
    let dir = root().join("tests/data/err");
    let top = root().canonicalize().unwrap();
    let result = if name.ends_with(".mod") {
        Patch::load(&dir.join("base.yaml")).and_then(|mut p| p.apply_mod(&dir.join(format!("{name}.yaml"))).map(|_| p))
    } else {
        Patch::load(&dir.join(format!("{name}.yaml")))
    };
    let text = match result.and_then(|p| Machine::build(&p, &BuildOptions::default()).map(|_| ())) {
        Ok(()) => "ok\n".to_string(),
        Err(d) => format!("{d}\n"),
    };
    text.replace(&format!("{}/", dir.canonicalize().unwrap().display()), "tests/data/err/")
        .replace(&format!("{}/", dir.display()), "tests/data/err/")
        .replace(&format!("{}/", top.display()), "")
}

fn golden(name: &str) {
    let actual = messages(name);
    let path = root().join("tests/data/err").join(format!("{name}.txt"));
    if std::env::var_os("PATCHBOARD_BLESS").is_some() {
        std::fs::write(&path, &actual).unwrap();
    }
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|_| panic!("no golden file {}: run with PATCHBOARD_BLESS=1", path.display()));
    assert_eq!(actual, expected, "\n--- expected ({})\n{expected}\n--- actual\n{actual}", path.display());
    assert!(!actual.contains("panicked"));
}

#[test]
fn yaml_syntax_error_is_located() {
    golden("syntax");
}
#[test]
fn unknown_kind_suggests_the_closest() {
    golden("unknown_kind");
}
#[test]
fn unknown_input_suggests_the_closest_id() {
    golden("unknown_input");
}
#[test]
fn a_typo_is_taken_for_another_component_not_the_one_it_is_in() {
    golden("typo_of_another");
}
#[test]
fn a_list_where_one_input_goes_says_where_a_list_goes() {
    golden("input_list");
}
#[test]
fn duplicate_id() {
    golden("duplicate");
}
#[test]
fn required_inputs_unconnected() {
    golden("unconnected");
}
#[test]
fn algebraic_loop_names_its_components() {
    golden("algebraic_loop");
}
#[test]
fn pot_settings_outside_the_unit_interval() {
    golden("pot_range");
}
#[test]
fn expressions_with_unknown_names_or_bad_syntax() {
    golden("expression");
}
#[test]
fn unknown_keys_and_bad_settings() {
    golden("keys");
}
#[test]
fn mod_referencing_missing_components() {
    golden("mod_missing.mod");
}

#[test]
fn a_key_given_twice_is_an_error_wherever_it_stands() {
    golden("duplicate_key");
}
#[test]
fn a_second_yaml_document_is_an_error() {
    golden("second_document");
}
#[test]
fn a_patch_without_components_is_an_error() {
    golden("no_components");
}
#[test]
fn nesting_beyond_the_limit_is_located() {
    golden("deep");
}
#[test]
fn expressions_too_deep_or_too_long_are_located() {
    golden("expression_limits");
}
#[test]
fn a_pen_listed_twice() {
    golden("pen_twice");
}
#[test]
fn a_mod_adding_a_pen_the_patch_has() {
    golden("pen_exists.mod");
}
#[test]
fn ten_bases_deep_is_a_chain() {
    golden("base_chain");
}
#[test]
fn bases_in_a_circle_name_the_circle() {
    golden("base_circle");
}
#[test]
fn unreadable_base_and_parameter_files_are_reported_where_named() {
    golden("base_unreadable");
}
#[test]
fn an_unreadable_mod_is_reported_where_named() {
    golden("mod_unreadable");
}
#[test]
fn sample_periods_the_run_cannot_land_on() {
    golden("sample_period");
}
#[test]
fn many_errors_are_counted_beyond_fifty() {
    golden("many_errors");
}
#[test]
fn long_text_is_clipped_in_messages() {
    golden("long_text");
}
#[test]
fn a_byte_order_mark_is_read_past() {
    golden("bom");
}

#[test]
fn every_golden_input_has_its_expected_output() {
    for e in std::fs::read_dir(root().join("tests/data/err")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "yaml") && p.file_stem().is_some_and(|s| s != "base") {
            let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
            assert!(Path::new(&p.with_file_name(format!("{stem}.txt"))).exists(), "{stem} has no .txt");
        }
    }
}
#[test]
fn values_for_named_runs_are_numbers_of_numeric_run_inputs() {
    golden("runs");
}
