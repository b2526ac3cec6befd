//! The report as a pure function: [`build`] turns the cases' outcomes and the sensitivity
//! results into a [`Report`] (rebuilt tables, claims and verdicts, findings, figures as SVG text
//! and the prose about our settings). Nothing here reads or writes files, reads the clock or
//! logs; [`super::write`] puts the value on disk.

use std::collections::BTreeMap;

use anyhow::Result;
use spacearm_sim::run::ScenarioOutcome;
use spacearm_sim::scenario::CheckedScenario;

use spacearm_sim::PaperReading;

use crate::CaseDef;
use crate::central;
use crate::compare::{self, Claim, Outcomes};
use crate::conditioning::{self, Conditioning};
use crate::document::{FigureEntry, Report, Section, VerdictCounts};
use crate::figures::figure_svg;
use crate::metric::{Metric, known};
use crate::paper::{self, Column};
use crate::readings;
use crate::robustness;
use crate::sensitivity::{self, FactorResult};
use crate::settings;

/// The preset the sensitivity grid varies.
pub const SENSITIVITY_PRESET: &str = "case3";

/// One case as it ran: its definition, the checked scenario, the outcome and its wall time.
#[derive(Clone, Debug)]
pub struct Case {
    /// Its name, preset and reading of the paper's reference.
    pub def: CaseDef,
    /// The scenario that ran (with any `--duration` override).
    pub scenario: CheckedScenario,
    /// What came out.
    pub outcome: ScenarioOutcome,
    /// Wall time of the case (s).
    pub wall_time: f64,
}

/// Everything the report is built from.
#[derive(Clone, Copy, Debug)]
pub struct Inputs<'a> {
    /// The cases, in the report's order.
    pub cases: &'a [Case],
    /// The sensitivity grid's results, `None` if skipped.
    pub sensitivity: Option<&'a [FactorResult]>,
    /// The robustness study, `None` if skipped.
    pub robustness: Option<&'a robustness::Study>,
    /// The tuning study, `None` if skipped.
    pub tuning: Option<&'a crate::tuning::Study>,
    /// The `--duration` override, if any (for the commands the captions print).
    pub duration: Option<f64>,
    /// The case folders' recording interval in control samples ([`super::Options::record_every`]).
    pub record_every: u64,
    /// Wall time of all simulations (s).
    pub wall_time: f64,
    /// The ensemble of tiny changes to the cases ([`conditioning`]); empty if none ran.
    pub ensemble: &'a [conditioning::Member],
}

impl Inputs<'_> {
    /// The outcomes by case name.
    pub fn outcomes(&self) -> Outcomes<'_> {
        self.cases
            .iter()
            .map(|c| (c.def.name, &c.outcome))
            .collect::<BTreeMap<_, _>>()
    }

    /// The outcomes by preset name as if every preset ran under `reading`: a case run under
    /// `reading` stands in for its preset's default case; presets not run under it are absent.
    pub fn outcomes_for(&self, reading: PaperReading) -> Outcomes<'_> {
        self.cases
            .iter()
            .filter(|c| c.def.reading == reading)
            .map(|c| (c.def.preset, &c.outcome))
            .collect::<BTreeMap<_, _>>()
    }

    /// The case run from `preset` under `reading`.
    pub fn case(&self, preset: &str, reading: PaperReading) -> Option<&Case> {
        self.cases
            .iter()
            .find(|c| c.def.preset == preset && c.def.reading == reading)
    }

    /// The readings the cases ran under, the default first, once each.
    pub fn readings(&self) -> Vec<PaperReading> {
        PaperReading::ALL
            .into_iter()
            .filter(|r| self.cases.iter().any(|c| c.def.reading == *r))
            .collect()
    }
}

/// Per coordinate: our convergence time of a column's run (empty if the run is missing).
pub fn convergence(outcomes: &Outcomes, preset: &str, label: &str) -> Vec<Option<f64>> {
    outcomes
        .get(preset)
        .and_then(|o| o.run(label))
        .map(|r| {
            r.metrics
                .coordinates
                .iter()
                .map(|c| known(c.convergence_time))
                .collect()
        })
        .unwrap_or_default()
}

/// `2.452 / 1.690 / 1.841` (— where missing).
pub fn seconds(v: &[Option<f64>]) -> String {
    v.iter()
        .map(|x| x.map_or("—".into(), |x| format!("{x:.3}")))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// `2.7 / 1.8 / 2.1`.
pub fn slashed(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x}"))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// Is `a` strictly faster than `b` on every coordinate both have (a missing time is not)?
fn faster_everywhere(a: &[Option<f64>], b: &[Option<f64>]) -> bool {
    a.iter()
        .zip(b)
        .all(|(a, b)| matches!((a, b), (Some(a), Some(b)) if a < b))
}

/// Findings stated in words from our runs.
fn findings(outcomes: &Outcomes, claims: &[Claim]) -> Vec<String> {
    let default = PaperReading::default();
    let n = VerdictCounts::of(claims.iter().filter(|c| c.reading == default));
    let mut f = vec![format!(
        "Of {} claims checked under the default (`{}`) reading of the reference, our runs confirm {}, contradict {}, find {} fragile (the signed mean error and the mean of |e| disagree) and cannot compare {}.",
        n.total(),
        default.name(),
        n.confirmed,
        n.contradicted,
        n.fragile,
        n.not_comparable
    )];
    let ours = |c: &Column| convergence(outcomes, c.preset, c.label);
    if let Some(t4) = paper::table(4) {
        let (a, b) = (&t4.columns[0], &t4.columns[1]);
        let (w, n) = (ours(a), ours(b));
        let paper_of = |i| t4.values_of(Metric::ConvergenceTime, i).unwrap_or_default();
        if !w.is_empty() && !n.is_empty() {
            let faster = faster_everywhere(&w, &n);
            f.push(format!(
                "Case 3 (Table 4): {} converges in {} s, {} in {} s (paper: {} s vs {} s). {}",
                a.label,
                seconds(&w),
                b.label,
                seconds(&n),
                slashed(&paper_of(0)),
                slashed(&paper_of(1)),
                if faster {
                    "The WNN is faster on every coordinate, as the paper says."
                } else {
                    "Under the readings of docs/SPEC.md the WNN does not converge faster than NFTSMC: the paper's central convergence claim is not reproduced."
                }
            ));
        }
    }
    let patterns: Vec<String> = claims
        .iter()
        .filter(|c| c.source == readings::PATTERN_SOURCE)
        .map(|c| {
            format!(
                "under the `{}` reading {} ({}: {})",
                c.reading.name(),
                c.ours,
                c.verdict.word(),
                c.reason
            )
        })
        .collect();
    if let Some(first) = claims.iter().find(|c| c.source == readings::PATTERN_SOURCE) {
        f.push(format!(
            "Case 1 (Table 2), the order of NFTSMC's convergence times across coordinates (paper: {}): {}. See “Two readings of the paper's reference”.",
            first.paper,
            patterns.join("; ")
        ));
    }
    f
}

/// What the case folders' time series hold: every K-th control sample, and what the metrics
/// and figures use.
fn record_interval_sentence(input: &Inputs) -> String {
    let Some(c) = input.cases.first() else {
        return String::new();
    };
    let ms = |every: u64| {
        spacearm_sim::numbers::format_number(every as f64 * c.scenario.sim().control_period * 1e3)
    };
    format!(
        "Their time series hold one in every {} control samples, a row per {} ms (`--record-every K` for more); the runs, their metrics and the figures above use the presets' {} ms records and every sample.",
        input.record_every,
        ms(input.record_every),
        ms(c.scenario.record_every())
    )
}

/// What the sensitivity grid says, in words.
fn sensitivity_findings(results: &[FactorResult]) -> Vec<String> {
    let mut tc_better = Vec::new();
    let mut rmse_better = Vec::new();
    for r in results {
        for (l, (label, _)) in r.factor.levels.iter().enumerate() {
            let name = format!("{} = {label}", r.factor.name);
            if r.convergence[l].is_some_and(|v| v >= compare::TIE_PERCENT) {
                tc_better.push(name.clone());
            }
            if r.rmse[l].is_some_and(|v| v > 0.0) {
                rmse_better.push(name);
            }
        }
    }
    let list = |v: &[String]| {
        if v.is_empty() {
            "none of the settings tried".to_string()
        } else {
            v.join(", ")
        }
    };
    vec![format!(
        "Sensitivity (Case 3, one factor at a time): NFTSMC-WNN converges faster than NFTSMC by at least {} % for {}; its steady-state RMSE is lower for {}.",
        compare::TIE_PERCENT,
        list(&tc_better),
        list(&rmse_better)
    )]
}

/// `Tables 2, 3, 4 and 6`: the tables whose printed overall figures use `how`.
fn tables_using(how: paper::Overall) -> String {
    let numbers: Vec<String> = paper::TABLES
        .iter()
        .filter(|t| {
            t.printed
                .iter()
                .any(|p| p.overall.is_some_and(|o| o.1 == how))
        })
        .map(|t| t.number.to_string())
        .collect();
    match numbers.as_slice() {
        [one] => format!("Table {one}"),
        [init @ .., last] => format!("Tables {} and {last}", init.join(", ")),
        [] => "no table".into(),
    }
}

/// `34.65 %, 20.74 % and 1.92 %`.
fn cited(list: &[paper::Cited], last: &str) -> String {
    let v: Vec<String> = list
        .iter()
        .filter_map(|c| c.printed())
        .map(|(p, _)| format!("{p:.2} %"))
        .collect();
    match v.as_slice() {
        [init @ .., end] if !init.is_empty() => format!("{}{last}{end}", init.join(", ")),
        _ => v.join(""),
    }
}

fn tables_heading() -> Section {
    use paper::Overall::{MeanOfCoordinates, OfTotals};
    Section::Heading {
        id: "tables",
        title: "The paper's tables, rebuilt".into(),
        text: vec![format!(
            "Each table lists the paper's value beside ours for every joint and controller, then the improvement percentages computed the paper's way: per joint `(B − A)/B · 100 %` (docs/SPEC.md §5). Both of the paper's conventions for an \"overall\" figure are used, each where the paper used it, and every table names its own: {} take the mean of the per-joint percentages (this reproduces the paper's {} from its own values), {} the improvement of the sum over joints (this reproduces {} and the others from its own values). The mean error compares magnitudes; beside the signed mean error stands our mean of |e|, and a claim about the mean error is judged on both (fragile where they disagree: the signed mean of a chattering steady state changes sign with round-off). Every table uses the default (literal) reading of the paper's reference; Table 2 is shown again under the zero-velocity reading below. Signs of Table 7's mean errors are as extracted and may have lost a minus sign; two of its ITAE entries are negative, which cannot be.",
            tables_using(MeanOfCoordinates),
            cited(&paper::CITED_MEAN, " and "),
            tables_using(OfTotals),
            cited(&paper::CITED_TOTALS, ", ")
        )],
    }
}

fn figures(input: &Inputs, outcomes: &Outcomes, sections: &mut Vec<Section>) -> Result<()> {
    let [hi, lo] = paper::STEADY_STATE_EXPONENTS;
    sections.push(Section::Heading {
        id: "figures",
        title: "Figures matching the paper's Figs. 3–16".into(),
        text: vec![format!("Each figure is one of the standard plots of a case's result folder (`cases/<preset>/plots/`), drawn from the recorded time series; the caption names the scenario and the command that reproduces it alone. Error figures of Cases 1 (HOSMC), 3 and 4 use a log scale so the steady-state accuracy the paper discusses (10^{hi} vs 10^{lo} rad) is visible.")],
    });
    for f in &paper::FIGURES {
        let Some(outcome) = outcomes.get(f.preset) else {
            continue;
        };
        let Some(svg) = figure_svg(outcome, f.stem)? else {
            continue;
        };
        sections.push(Section::Figure(FigureEntry {
            id: format!("fig{}", f.number),
            title: format!("Fig. {} (paper: {}).", f.number, f.caption),
            caption: format!(
                "Scenario `{}`: {} Plot `{}` of `cases/{}/plots/`.",
                f.preset, outcome.description, f.stem, f.preset
            ),
            command: format!(
                "Reproduce alone: `{}`",
                crate::run_command(f.preset, input.duration)
            ),
            file: format!("figures/fig{:02}-{}.svg", f.number, f.stem),
            svg,
            small: false,
        }));
    }
    Ok(())
}

/// The central claim over the sensitivity grid and the robustness draws ([`central`]): a
/// sentence (also a finding) and its figure; nothing if both were skipped.
fn central_sections(
    input: &Inputs, findings: &mut Vec<String>, sections: &mut Vec<Section>,
) -> Result<()> {
    let s = input
        .sensitivity
        .map(central::sensitivity_points)
        .unwrap_or_default();
    let r = input
        .robustness
        .map(central::robustness_points)
        .unwrap_or_default();
    if s.is_empty() && r.is_empty() {
        return Ok(());
    }
    let text = central::sentence(&s, &r);
    sections.push(Section::Heading {
        id: "central",
        title: "The central claim beyond its setting".into(),
        text: vec![text.clone()],
    });
    findings.push(text);
    // No figure when no setting has an improvement to draw (nothing converged).
    if !s.iter().chain(&r).any(|p| known(p.improvement).is_some()) {
        return Ok(());
    }
    sections.push(Section::Figure(FigureEntry {
        id: "central-claim".into(),
        title: "Where NFTSMC-WNN converges faster than NFTSMC.".into(),
        caption: format!(
            "NFTSMC-WNN's convergence-time improvement over NFTSMC (mean of the per-joint percentages) at every setting of the sensitivity grid (left) and in every draw of the robustness study (right); dashed: ±{} %, the tie. A gap: a coordinate of either did not converge.",
            compare::TIE_PERCENT
        ),
        command: "Tables: `sensitivity/<factor>/runs.csv`, `robustness/runs.csv`.".into(),
        file: "figures/central-claim.svg".into(),
        svg: central::chart(&s, &r)?,
        small: false,
    }));
    Ok(())
}

fn robustness_sections(input: &Inputs, findings: &mut Vec<String>, sections: &mut Vec<Section>) {
    let Some(study) = input.robustness else {
        sections.push(Section::Heading {
            id: "robustness",
            title: "Robustness: the four controllers on realistic hardware".into(),
            text: vec!["Skipped (`--no-robustness`).".into()],
        });
        return;
    };
    let outcomes = input.outcomes();
    let rows = robustness::rows(study, &outcomes);
    let found = robustness::findings(study, &rows);
    let command = format!(
        "`spacearm sweep {} --out out/robust` runs the full study; this one: `robustness/runs.csv`.",
        robustness::SWEEP_PATH
    );
    sections.push(Section::Heading {
        id: "robustness",
        title: "Robustness: the four controllers on realistic hardware".into(),
        text: vec![
            format!(
                "The `case3-robust` preset is Case 3 (kappa = 0.8, the paper's disturbance) with torque ratings, 17-bit encoders with noise, noisy rate sensors, a delay of 2 control periods, a 2 ms actuator lag and a loss of half the shoulder's effectiveness from 10 s (docs/SPEC.md §4.1). The study (`{}`; here its first {} of {} runs, with the same draws) draws the nominal model's mass and inertia errors, the noise levels, the delay (0 to 5 periods) and the fault (coordinate, time, remaining effectiveness from 20 %) per run; the controllers see the measured signals and the metrics use the true state.",
                robustness::SWEEP_PATH,
                study.sweep.rows.len(),
                study.planned
            ),
            found.join(" "),
        ],
    });
    findings.extend(found);
    for stem in robustness::SHOWN {
        let Some(f) = study.figures.iter().find(|f| f.stem == stem) else {
            continue;
        };
        sections.push(Section::Figure(FigureEntry {
            id: format!("robustness-{stem}"),
            title: format!("Robustness: {}.", f.title),
            caption: f.caption.clone(),
            command: command.clone(),
            file: format!("figures/robustness-{stem}.svg"),
            svg: f.svg.clone(),
            small: false,
        }));
    }
    sections.push(Section::Table(robustness::table(study, &rows)));
}

fn tuning_sections(
    input: &Inputs, findings: &mut Vec<String>, sections: &mut Vec<Section>,
) -> Result<()> {
    use crate::tuning;
    let title = "Tuning: the paper's gains against tuned ones";
    let Some(study) = input.tuning else {
        sections.push(Section::Heading {
            id: "tuning",
            title: title.into(),
            text: vec!["Skipped (`--no-tuning`).".into()],
        });
        return Ok(());
    };
    let found = tuning::finding(study);
    let command = format!(
        "`spacearm tune {} --out out/tune-case3` runs the full tune; this one: `tuning/evaluations.csv`, `tuning/validation.csv`, `tuning/best.toml`.",
        tuning::TUNE_PATH
    );
    sections.push(Section::Heading {
        id: "tuning",
        title: title.into(),
        text: vec![
            format!(
                "The paper gives NFTSMC-WNN's Case 3 gains without saying how they were found. The tuning study (`{}`, docs/SPEC.md §8; here {} of its {} evaluations, in {:.1} s) tunes the surface gains `b1`, `b2`, the network's learning rate and the adaptive switching gain's initial value and learning rate, each on a log scale within bounds, with CMA-ES from the paper's values, for the mean over {} draws of `examples/sweep-kappa.toml`'s distributions (the nominal model's kappa and the switching gain eps) of the summed RMSE plus 1e-3 times the summed energy, {} s runs with the metric window of the file. The paper's and the tuned gains then run on fresh draws that the tuning never saw.",
                tuning::TUNE_PATH,
                study.result.evaluations.len(),
                study.planned,
                study.wall_time,
                study.result.draws,
                study.duration
            ),
            found.clone(),
        ],
    });
    findings.push(found);
    sections.push(Section::Figure(FigureEntry {
        id: "tuning-convergence".into(),
        title: "Tuning: the objective of each evaluation and the best so far.".into(),
        caption: "Evaluation 0 is the paper's gains; dots are the evaluations that succeeded, the line the best so far (on the tuning draws).".into(),
        command,
        file: "figures/tuning-convergence.svg".into(),
        svg: tuning::convergence_svg(study)?,
        small: false,
    }));
    sections.push(Section::Table(tuning::table(study)));
    Ok(())
}

fn sensitivity_sections(input: &Inputs, sections: &mut Vec<Section>) -> Result<()> {
    let duration = input
        .cases
        .iter()
        .find(|c| c.def.name == SENSITIVITY_PRESET)
        .map_or(settings::UNSET.into(), |c| {
            format!("{} s", c.scenario.sim().duration)
        });
    sections.push(Section::Heading {
        id: "sensitivity",
        title: "Sensitivity: does the WNN's advantage depend on the settings?".into(),
        text: vec![match input.sensitivity {
            None => "Skipped (`--no-sensitivity`).".to_string(),
            Some(_) => format!(
                "Case 3, both controllers, one factor changed at a time from the preset ({}), run through the sweep machinery (`sensitivity/<factor>/runs.csv`); duration {duration}. Positive values mean NFTSMC-WNN is better than NFTSMC. The `rho_min` factor changes NFTSMC-WNN alone: `rho_min` is an optional floor on the uncertainty bound its network estimates, the control law using `max(rho_hat_i, rho_min)` in place of `rho_hat_i` while the network and its adaptation stay unchanged (docs/SPEC.md §3.4). With the paper's initial weights `rho_hat` starts negative on some coordinates, so `rho_hat + eps` can push away from the surface at first; a floor of 0 removes that. The paper's law has no floor (the preset's level, run as a floor of {:e}, which no finite estimate is below).",
                settings::sensitivity_baseline(input.cases, SENSITIVITY_PRESET),
                sensitivity::RHO_MIN_OFF
            ),
        }],
    });
    let Some(results) = input.sensitivity else {
        return Ok(());
    };
    for r in results {
        sections.push(Section::Figure(FigureEntry {
            id: format!("sensitivity-{}", r.factor.name),
            title: format!("Sensitivity to {}.", r.factor.axis),
            caption: format!(
                "Keys: {}.",
                r.factor
                    .keys
                    .iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            command: format!("Tables: `sensitivity/{}/runs.csv`.", r.factor.name),
            file: format!("figures/sensitivity-{}.svg", r.factor.name),
            svg: sensitivity::chart(r)?,
            small: true,
        }));
    }
    sections.push(Section::Table(sensitivity::table(results)));
    Ok(())
}

/// Every claim judged on `input`'s runs, in the report's order; the rebuilt tables (with the
/// spreads of `spreads`, if any) and the readings' section go to `sections`.
fn judged(
    input: &Inputs, spreads: Option<&Conditioning>, sections: &mut Vec<Section>,
) -> Vec<Claim> {
    let outcomes = input.outcomes();
    let mut claims = Vec::new();
    for t in &paper::TABLES {
        let r = compare::compare_table(t, &outcomes, spreads.map(|c| (c, PaperReading::default())));
        claims.extend(r.claims);
        if t.number == readings::TABLE {
            claims.push(readings::pattern_claim(
                t,
                &outcomes,
                PaperReading::default(),
            ));
        }
        sections.push(Section::Table(r.values));
        sections.push(Section::Table(r.improvements));
    }
    let case2 = input.case(paper::CASE2_COLUMN.preset, PaperReading::default());
    claims.push(crate::case2::case2_claim(
        &outcomes,
        case2.map(|c| &c.scenario),
        PaperReading::default(),
    ));
    readings::sections(input, spreads, &mut claims, sections);
    claims
}

/// The claims judged on one member's runs: each ensembled case's outcome replaced by the
/// member's (its scenario stays the nominal one, which names the runs the same way).
fn member_claims(input: &Inputs, member: &conditioning::Member) -> Vec<Claim> {
    let cases: Vec<Case> = input
        .cases
        .iter()
        .filter_map(|c| {
            member.outcomes.get(c.def.name).map(|o| Case {
                def: c.def,
                scenario: c.scenario.clone(),
                outcome: o.clone(),
                wall_time: 0.0,
            })
        })
        .collect();
    let inputs = Inputs {
        cases: &cases,
        ensemble: &[],
        ..*input
    };
    judged(&inputs, None, &mut Vec::new())
}

/// Builds the whole report from what ran. Fails only if a figure cannot be drawn.
pub fn build(input: &Inputs) -> Result<Report> {
    let outcomes = input.outcomes();
    let cond = Conditioning::of(&outcomes, input.ensemble);
    let spreads = (!cond.is_empty()).then_some(&cond);
    let mut sections = vec![tables_heading()];
    let mut claims = judged(input, spreads, &mut sections);
    let members: Vec<Vec<Claim>> = input
        .ensemble
        .iter()
        .map(|m| member_claims(input, m))
        .collect();
    conditioning::judge(&mut claims, &members, &cond);
    let stopped: Vec<String> = input
        .cases
        .iter()
        .flat_map(|c| {
            c.outcome
                .runs
                .iter()
                .filter(|r| r.stop.is_some())
                .map(move |r| format!("{}/{}", c.def.name, r.label))
        })
        .collect();
    let mut findings = findings(&outcomes, &claims);
    findings.extend(conditioning::finding(&cond));
    if let Some(results) = input.sensitivity {
        findings.extend(sensitivity_findings(results));
    }
    if !stopped.is_empty() {
        findings.push(format!(
            "Runs that stopped early (partial records used): {}.",
            stopped.join(", ")
        ));
    }
    if spreads.is_some() {
        sections.push(Section::Heading {
            id: "conditioning",
            title: "Conditioning: how far round-off moves our numbers".into(),
            text: vec![format!(
                "The controllers of Tables 3, 7 and 8, whose claims rest on steady-state and effort metrics, ran again {} times each, each run with one tiny change ({}; {} runs in all, beside the cases). Convergence times alone are not ensembled: over an ensemble of every case they spread by at most 4e-9 of their value (docs/SPEC.md §5). Each rebuilt table shows beside every value of ours its spread, max − min over the nominal run and the ensemble. A metric whose spread exceeds {:e} of its value is ill-conditioned, and a claim that rests on one, or whose verdict changes inside the ensemble, is fragile (ill-conditioned), with the spread in its reason (docs/SPEC.md §5). A chattering controller whose switching amplifies round-off shows it here: its steady-state numbers are not reproducible across builds or targets beyond their spread.",
                2 * conditioning::ENSEMBLE,
                conditioning::ensemble_words(),
                input
                    .ensemble
                    .iter()
                    .flat_map(|m| m.outcomes.values())
                    .map(|o| o.runs.len())
                    .sum::<usize>(),
                conditioning::FRACTION
            )],
        });
        sections.push(Section::Table(conditioning::table(&cond)));
    }
    figures(input, &outcomes, &mut sections)?;
    sensitivity_sections(input, &mut sections)?;
    robustness_sections(input, &mut findings, &mut sections);
    tuning_sections(input, &mut findings, &mut sections)?;
    central_sections(input, &mut findings, &mut sections)?;
    sections.push(Section::Heading {
        id: "differences",
        title: "Where this differs from the paper".into(),
        text: vec!["Every choice marked **[choice]** in the repository's `docs/SPEC.md`, and the settings the paper does not state:".into()],
    });
    sections.push(Section::List(settings::differences(input.cases)));
    sections.push(Section::Heading {
        id: "cases",
        title: "Cases and files".into(),
        text: vec![format!(
            "Each case's complete result folder (scenario.toml, summary.csv, per-controller time series and metrics, plots), as `spacearm run` writes it. {} The command beside each case writes it with the preset's own recording interval.",
            record_interval_sentence(input)
        )],
    });
    sections.push(Section::Links(
        input
            .cases
            .iter()
            .map(|c| {
                let reading = if c.def.reading == PaperReading::default() {
                    String::new()
                } else {
                    format!(" Reference in the `{}` reading.", c.def.reading.name())
                };
                (
                    format!("cases/{}/", c.def.name),
                    format!("cases/{}/summary.csv", c.def.name),
                    format!(
                        "{}{reading} ({:.2} s wall; `{}`)",
                        c.outcome.description,
                        c.wall_time,
                        crate::run_command(c.def.name, input.duration)
                    ),
                )
            })
            .collect(),
    ));
    if input.cases.iter().any(|c| c.def.name == crate::REPLAY_CASE) {
        sections.push(Section::Links(vec![(
            format!("3D replay of {}", crate::REPLAY_CASE),
            format!("cases/{}/{}", crate::REPLAY_CASE, crate::REPLAY_PAGE),
            "both controllers in one scene, with a time slider; opens from disk (three.js, \
             WebGL)"
                .into(),
        )]));
    }
    Ok(Report {
        findings,
        claims,
        settings: settings::settings_line(input.cases, input.duration),
        wall_time: input.wall_time,
        stopped,
        sections,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// "Faster on every coordinate" is strict and needs both times.
    #[test]
    fn faster_means_strictly_faster_everywhere() {
        let s = |v: [f64; 3]| v.map(Some);
        assert!(faster_everywhere(&s([1.0, 2.0, 3.0]), &s([1.5, 2.5, 3.5])));
        assert!(!faster_everywhere(&s([1.0, 2.5, 3.0]), &s([1.5, 2.5, 3.5])));
        assert!(!faster_everywhere(&s([1.0, 2.6, 3.0]), &s([1.5, 2.5, 3.5])));
        assert!(!faster_everywhere(
            &[Some(1.0), None, Some(3.0)],
            &s([1.5, 2.5, 3.5])
        ));
        assert!(!faster_everywhere(
            &s([1.0, 2.0, 3.0]),
            &[Some(1.5), None, Some(3.5)]
        ));
    }

    /// The sensitivity sentence lists the levels where the WNN converges faster by at least
    /// 0.5 % (0.5 counts, 0.49 does not) and where its RMSE is lower at all (0 is not).
    #[test]
    fn sensitivity_findings_use_the_tie_for_convergence_only() {
        let factor = sensitivity::default_factors()
            .into_iter()
            .find(|f| f.name == "eps")
            .unwrap();
        let sweep = spacearm_sim::sweep::SweepResult {
            keys: vec![],
            metric_columns: vec![],
            rows: vec![],
            summary: vec![],
        };
        let result = |convergence: Vec<Option<f64>>, rmse: Vec<Option<f64>>| FactorResult {
            factor: factor.clone(),
            sweep: sweep.clone(),
            convergence,
            rmse,
            tc: vec![(None, None); 3],
        };
        let r = result(
            vec![Some(0.5), Some(0.49), None],
            vec![Some(0.0), Some(1e-9), None],
        );
        assert_eq!(
            sensitivity_findings(&[r]),
            vec![
                "Sensitivity (Case 3, one factor at a time): NFTSMC-WNN converges faster than \
                 NFTSMC by at least 0.5 % for eps = 0.1; its steady-state RMSE is lower for \
                 eps = 0.5."
                    .to_string()
            ]
        );
        let r = result(
            vec![Some(-3.0), Some(0.1), Some(12.0)],
            vec![Some(-1.0), Some(5.0), Some(2.0)],
        );
        assert!(sensitivity_findings(&[r])[0].ends_with(
            "by at least 0.5 % for eps = 2; its steady-state RMSE is lower for eps = 0.5, \
                 eps = 2."
        ));
        let r = result(vec![None; 3], vec![Some(-1.0); 3]);
        assert!(
            sensitivity_findings(&[r])[0]
                .ends_with("for none of the settings tried; its steady-state RMSE is lower for none of the settings tried.")
        );
    }
}
