//! Case 2's claim (docs/SPEC.md §6, the paper's §5.2 text): NFTSMC from three initial states
//! converges in about the paper's times, slowest joint, within [`CASE2_TOLERANCE`]. Pure.

use spacearm_sim::PaperReading;
use spacearm_sim::scenario::CheckedScenario;

use crate::build::slashed;
use crate::compare::{Claim, Margin, Outcomes, Verdict, margin_in};
use crate::metric::{Metric, known};
use crate::paper;

/// How far (s) our Case 2 time may be from the paper's and still confirm it.
pub const CASE2_TOLERANCE: f64 = 0.5;

/// The slowest coordinate's convergence time (s); `None` if any coordinate did not converge
/// (a NaN time included, [`known`]).
fn slowest(mut times: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    times.try_fold(0.0f64, |a, b| known(b).map(|b| a.max(b)))
}

/// The verdict on Case 2's times: `runs` (label, our slowest time) against
/// [`paper::CASE2_TIMES`] in order, each within [`CASE2_TOLERANCE`] s of the paper's.
fn case2_verdict(runs: &[(String, Option<f64>)]) -> (Verdict, String) {
    if runs.iter().any(|r| known(r.1).is_none()) {
        return (
            Verdict::NotComparable,
            "a run did not converge within δ".to_string(),
        );
    }
    let off: Vec<&str> = paper::CASE2_TIMES
        .iter()
        .zip(runs)
        .filter(|(p, (_, o))| (o.unwrap_or(f64::INFINITY) - p.time).abs() > CASE2_TOLERANCE)
        .map(|(_, (label, _))| label.as_str())
        .collect();
    if off.is_empty() {
        (
            Verdict::Confirmed,
            format!("every run within {CASE2_TOLERANCE} s of the paper's time"),
        )
    } else {
        (
            Verdict::Contradicted,
            format!(
                "more than {CASE2_TOLERANCE} s from the paper's time for {}",
                off.join(", ")
            ),
        )
    }
}

/// Case 2's text claim ([`paper::CASE2_TIMES`]): each run, found by its initial state, against
/// the paper's time (slowest joint), for the runs under `reading`.
pub fn case2_claim(
    outcomes: &Outcomes, scenario: Option<&CheckedScenario>, reading: PaperReading,
) -> Claim {
    let column = paper::CASE2_COLUMN;
    let label_for = |q0: f64| -> Option<&str> {
        scenario?
            .controllers()
            .iter()
            .find(|c| !c.q0.is_empty() && c.q0.iter().all(|&q| q == q0))
            .map(|c| c.label.as_str())
    };
    let runs: Vec<(String, Option<f64>)> = paper::CASE2_TIMES
        .iter()
        .map(|p| {
            let label = label_for(p.q0);
            let tc = label.and_then(|label| {
                slowest(
                    outcomes
                        .get(column.preset)?
                        .run(label)?
                        .metrics
                        .coordinates
                        .iter()
                        .map(|c| c.convergence_time),
                )
            });
            (label.map_or(format!("q0={}", p.q0), str::to_string), tc)
        })
        .collect();
    let text = runs
        .iter()
        .map(|(_, x)| x.map_or("—".into(), |x| format!("{x:.2} s")))
        .collect::<Vec<_>>()
        .join(" / ");
    let (verdict, reason) = case2_verdict(&runs);
    let margin = case2_margin(&runs);
    let q0: Vec<f64> = paper::CASE2_TIMES.iter().map(|p| p.q0).collect();
    let times: Vec<f64> = paper::CASE2_TIMES.iter().map(|p| p.time).collect();
    Claim {
        source: paper::CASE2_SOURCE.into(),
        statement: format!(
            "{} converges from q(0) = {} rad in about {} s (slowest joint)",
            column.paper,
            slashed(&q0),
            slashed(&times)
        ),
        paper: format!("{} s", slashed(&times)),
        ours: text,
        verdict,
        reason,
        reading,
        rests_on: runs
            .iter()
            .map(|(label, _)| (column.preset, label.clone(), Metric::ConvergenceTime))
            .collect(),
        margin,
    }
}

/// The margin of Case 2's verdict: the run whose distance from the paper's time is nearest the
/// tolerance [`CASE2_TOLERANCE`].
fn case2_margin(runs: &[(String, Option<f64>)]) -> Option<Margin> {
    paper::CASE2_TIMES
        .iter()
        .zip(runs)
        .filter_map(|(p, (_, o))| known(*o).map(|o| (o - p.time).abs()))
        .map(|d| margin_in(d, &[CASE2_TOLERANCE], "|ours − paper| (s)"))
        .fold(None, Margin::nearer)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Case 2 against the paper's 2.0 / 1.8 / 1.83 s: within 0.5 s confirms. 2.5 − 2.0 and
    /// 2.0 − 1.5 are exactly 0.5 in binary, so both edges of the first run's band are tested
    /// exactly (inside: the tolerance is "not more than").
    #[test]
    fn case2_times_within_half_a_second_confirm() {
        let runs = |t: [Option<f64>; 3]| -> Vec<(String, Option<f64>)> {
            ["a", "b", "c"]
                .iter()
                .zip(t)
                .map(|(l, t)| (l.to_string(), t))
                .collect()
        };
        let within = "every run within 0.5 s of the paper's time";
        for first in [2.0, 2.5, 1.5] {
            assert_eq!(
                case2_verdict(&runs([Some(first), Some(1.8), Some(2.2)])),
                (Verdict::Confirmed, within.to_string()),
                "{first}"
            );
        }
        assert_eq!(
            case2_verdict(&runs([Some(2.5001), Some(1.8), Some(1.83)])),
            (
                Verdict::Contradicted,
                "more than 0.5 s from the paper's time for a".to_string()
            )
        );
        assert_eq!(
            case2_verdict(&runs([Some(1.4999), Some(2.4), Some(1.0)])).1,
            "more than 0.5 s from the paper's time for a, b, c"
        );
        assert_eq!(
            case2_verdict(&runs([Some(2.0), None, Some(1.83)])),
            (
                Verdict::NotComparable,
                "a run did not converge within δ".to_string()
            )
        );
        // A NaN time is "did not converge", never within the band (`|NaN − t| > 0.5` is false).
        assert_eq!(
            case2_verdict(&runs([Some(2.0), Some(f64::NAN), Some(1.83)])),
            (
                Verdict::NotComparable,
                "a run did not converge within δ".to_string()
            )
        );
    }

    #[test]
    fn the_slowest_coordinate_sets_the_time() {
        let s = |v: &[Option<f64>]| slowest(v.iter().copied());
        assert_eq!(s(&[Some(1.0), Some(3.0), Some(2.0)]), Some(3.0));
        assert_eq!(s(&[Some(3.0), Some(1.0)]), Some(3.0));
        assert_eq!(s(&[Some(1.0), None, Some(2.0)]), None);
        assert_eq!(s(&[]), Some(0.0));
        // A NaN coordinate did not converge: no slowest time (not the others' maximum).
        assert_eq!(s(&[Some(f64::NAN), Some(1.0)]), None);
        assert_eq!(s(&[Some(1.0), Some(f64::NAN)]), None);
    }
}
