//! What a patch declares uncertain: the run inputs marked `calibrate` (one value for every run,
//! or one per run: an initial state), with their ranges and priors, as the parameters a
//! calibration fits (`calibration.rs`). Calibration parameters stand after a model's hypothesis
//! parameters in its parameter vector.

use crate::catalogue::Param;
use patchboard_patch::{InputValue, Patch};

/// One calibration parameter: the input it sets, for which run (per-run), and its prior.
#[derive(Debug, Clone, PartialEq)]
pub struct CalParam {
    pub param: Param,
    /// `Some(run)` for a per-run parameter: it sets the input for that run alone.
    pub run: Option<String>,
    /// (nominal, sd) when the patch declares the constant's uncertainty.
    pub prior: Option<(f64, f64)>,
}

/// Every calibration parameter of a patch, for the runs of a set.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Calibration {
    pub params: Vec<CalParam>,
}

impl Calibration {
    /// The patch's calibrated inputs: the shared ones, then each per-run one for each run.
    pub fn of(patch: &Patch, runs: &[String]) -> Calibration {
        let mut params = Vec::new();
        let declared = patch.inputs.iter().filter_map(|i| Some((i, i.calibrate?, i.range?)));
        for per_run in [false, true] {
            for (i, c, (lo, hi)) in declared.clone().filter(|(_, c, _)| c.per_run == per_run) {
                let InputValue::Number(nominal) = i.value else { continue };
                let base = Param {
                    symbol: i.symbol.clone().unwrap_or_else(|| i.name.clone()),
                    input: i.name.clone(),
                    unit: i.unit.clone().unwrap_or_default(),
                    lo,
                    hi,
                    neutral: nominal,
                };
                let prior = c.sd.map(|sd| (nominal, sd));
                if per_run {
                    for r in runs {
                        let param = Param { symbol: format!("{}[{r}]", base.symbol), ..base.clone() };
                        params.push(CalParam { param, run: Some(r.clone()), prior });
                    }
                } else {
                    params.push(CalParam { param: base, run: None, prior });
                }
            }
        }
        Calibration { params }
    }

    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// The nominal values: the patch's defaults.
    pub fn nominal(&self) -> Vec<f64> {
        self.params.iter().map(|c| c.param.neutral).collect()
    }
}
