//! Text about our settings, generated from the scenarios that ran (the built-in presets, with
//! any `--duration` override applied): every number these sentences state is read from a
//! checked scenario or from its controllers' typed configurations ([`ControllerConfig`] and the
//! parts it holds), so changing a preset changes the report's words. Paper numbers come from
//! [`crate::paper`]. Pure functions of their inputs.

use spacearm_control::{
    BoundaryKind, BoundaryLayer, ControllerConfig, NetworkParams, ObserverParams, PerCoordinate,
    RateLaw,
};
use spacearm_sim::scenario::CheckedScenario;
use spacearm_sim::trajectory::Trajectory;
use spacearm_sim::{Integrator, PaperReading};
use toml::{Table, Value};

use crate::build::Case;
use crate::paper;

/// What a sentence prints where a preset lacks a value it expects.
pub const UNSET: &str = "(unset)";

/// A number as Rust prints it: `2`, `0.5`, `1.6666666666666667`.
fn num(x: f64) -> String {
    format!("{x}")
}

/// A number in short scientific form: `1e-4`.
fn sci(x: f64) -> String {
    format!("{x:e}")
}

/// A number as a fraction with a denominator up to 100 when it is one exactly (`5/4`, `7/20`),
/// else as [`num`].
fn frac(x: f64) -> String {
    for d in 1..=100u32 {
        let n = (x * f64::from(d)).round();
        if n / f64::from(d) == x && n.abs() < 1e6 {
            return if d == 1 {
                num(n)
            } else {
                format!("{}/{d}", num(n))
            };
        }
    }
    num(x)
}

/// `[2, 2, 2]`.
fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ")
    )
}

/// `a`, `a and b`, `a, b and c`.
fn words(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// The values in order of first appearance, once each.
fn distinct(values: impl IntoIterator<Item = String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for v in values {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

/// A number, or [`UNSET`].
fn opt(v: Option<f64>) -> String {
    v.map_or(UNSET.into(), num)
}

/// A per-coordinate value as the scenario file writes it: one number, or `[a, b, c]`.
fn per(v: &PerCoordinate) -> String {
    match v.as_slice() {
        [one] => num(*one),
        all => list(all),
    }
}

/// A value of a configuration rendered as a TOML value, for the keys listed by name (numbers as
/// [`num`], lists as `[a, b]`).
fn text(v: &Value) -> String {
    match v {
        Value::Float(x) => num(*x),
        Value::Integer(i) => i.to_string(),
        Value::String(s) => s.clone(),
        Value::Array(a) => format!("[{}]", a.iter().map(text).collect::<Vec<_>>().join(", ")),
        other => other.to_string(),
    }
}

/// The feedback controllers of a scenario (every entry but open loop).
fn feedback(s: &CheckedScenario) -> impl Iterator<Item = &ControllerConfig> {
    s.controllers()
        .iter()
        .map(|c| &c.controller)
        .filter(|c| !matches!(c, ControllerConfig::OpenLoop(_)))
}

/// What `pick` takes from the first feedback controller of case `name` it accepts.
fn first_config<'a, T>(
    cases: &'a [Case], name: &str, pick: impl Fn(&'a ControllerConfig) -> Option<T>,
) -> Option<T> {
    feedback(scenario(cases, name)?).find_map(pick)
}

fn scenario<'a>(cases: &'a [Case], name: &str) -> Option<&'a CheckedScenario> {
    cases
        .iter()
        .find(|c| c.def.name == name)
        .map(|c| &c.scenario)
}

/// A rate law's switching gain `eps`, where it has one, and its switching function.
fn rate(law: &RateLaw) -> (Option<f64>, BoundaryLayer) {
    match law {
        RateLaw::Constant(l) => (Some(l.eps), l.boundary),
        RateLaw::Exponential(l) => (Some(l.eps), l.boundary),
        RateLaw::Power(l) => (None, l.boundary),
    }
}

/// A controller's switching gain `eps` and its switching function, where its reaching law has
/// them (super-twisting has no `eps`; a kind without a reaching law has neither).
fn reaching(c: &ControllerConfig) -> (Option<f64>, Option<BoundaryLayer>) {
    use ControllerConfig as C;
    let (eps, boundary) = match c {
        C::Nftsmc(c) => (Some(c.reaching.eps), c.reaching.boundary),
        C::NftsmcDo(c) => (Some(c.reaching.eps), c.reaching.boundary),
        C::NftsmcWnn(c) => (Some(c.reaching.eps), c.reaching.boundary),
        C::NftsmcRbf(c) => (Some(c.reaching.eps), c.reaching.boundary),
        C::Hosmc(c) => (None, c.reaching.boundary),
        C::Tsmc(c) => rate(&c.reaching),
        C::FastTsmc(c) => rate(&c.reaching),
        C::NonsingularTsmc(c) => rate(&c.reaching),
        _ => return (None, None),
    };
    (eps, Some(boundary))
}

/// The name of a switching function, as scenario files write it.
fn boundary_name(kind: BoundaryKind) -> &'static str {
    match kind {
        BoundaryKind::Sign => "sign",
        BoundaryKind::Sat => "sat",
        BoundaryKind::Tanh => "tanh",
    }
}

/// The integrator's name in prose.
fn integrator_name(i: &Integrator) -> &'static str {
    match i {
        Integrator::Rk4 => "RK4",
        Integrator::Dopri5(_) => "Dormand–Prince 5(4)",
    }
}

/// The settings line under the report's title: duration, steps and integrator of every case.
pub fn settings_line(cases: &[Case], duration: Option<f64>) -> String {
    let sims: Vec<_> = cases.iter().map(|c| c.scenario.sim()).collect();
    let d = match (duration, cases.first()) {
        (Some(t), Some(c)) => {
            let m = c.scenario.metrics();
            format!(
                "{t} s (reduced with --duration; metric window [{}, {}] s)",
                m.window_start, m.window_end
            )
        }
        _ => words(&distinct(sims.iter().map(|s| {
            if s.duration == paper::DURATION {
                format!("{} s (the paper's T)", s.duration)
            } else {
                format!("{} s", s.duration)
            }
        }))),
    };
    let steps = words(&distinct(sims.iter().map(|s| {
        let step = if s.dt == s.control_period {
            format!("dt = control period = {} s", sci(s.dt))
        } else {
            format!(
                "dt = {} s, control period = {} s",
                sci(s.dt),
                sci(s.control_period)
            )
        };
        format!("{step}, {}", integrator_name(&s.integrator))
    })));
    let again: Vec<String> = cases
        .iter()
        .filter(|c| c.def.reading != PaperReading::default())
        .map(|c| format!("`{}`", c.def.preset))
        .collect();
    let readings = distinct(
        cases
            .iter()
            .filter(|c| c.def.reading != PaperReading::default())
            .map(|c| format!("`{}`", c.def.reading.name())),
    );
    let again = if again.is_empty() {
        String::new()
    } else {
        format!(
            " ({} again under the {} reading of the reference)",
            words(&again),
            words(&readings)
        )
    };
    format!("Every case of docs/SPEC.md §6{again}, duration {d}, {steps}.")
}

/// The switching gain `eps` of every controller of `scenarios` that has one, once each.
fn eps_values<'a>(scenarios: impl IntoIterator<Item = &'a CheckedScenario>) -> String {
    let all = scenarios
        .into_iter()
        .flat_map(|s| feedback(s).filter_map(|c| reaching(c).0.map(num)));
    let v = distinct(all);
    if v.is_empty() {
        UNSET.into()
    } else {
        v.join(" / ")
    }
}

/// The preset the sensitivity grid starts from, in words: `dt = 1e-4 s, eps = 0.5, sign,
/// kappa = 0.8`.
pub fn sensitivity_baseline(cases: &[Case], preset: &str) -> String {
    let Some(s) = scenario(cases, preset) else {
        return UNSET.into();
    };
    let boundary = distinct(feedback(s).filter_map(|c| {
        let b = reaching(c).1?;
        let kind = boundary_name(b.kind);
        Some(if b.kind != BoundaryKind::Sign && b.phi > 0.0 {
            format!("{kind}, phi = {}", num(b.phi))
        } else {
            kind.to_string()
        })
    }));
    format!(
        "dt = {} s, eps = {}, {}, kappa = {}",
        sci(s.sim().dt),
        eps_values([s]),
        boundary.join(" / "),
        num(s.nominal().kappa)
    )
}

/// `q_d0 = 5/4 − 7/5 e^−t + 7/20 e^−4t`, or `None` for a trajectory of another form.
fn trajectory(i: usize, t: &Trajectory) -> Option<String> {
    let Trajectory::Exponentials { constant, terms } = t else {
        return None;
    };
    let minus = |x: f64| if x < 0.0 { "−" } else { "" };
    let mut s = format!("q_d{i} = {}{}", minus(*constant), frac(constant.abs()));
    for term in terms {
        let sign = if term.c < 0.0 { " − " } else { " + " };
        let c = term.c.abs();
        let coef = if c == 1.0 {
            String::new()
        } else {
            format!("{} ", frac(c))
        };
        let l = term.lambda;
        let rate = if l == 1.0 {
            "−".to_string()
        } else if l == -1.0 {
            String::new()
        } else if l < 0.0 {
            frac(-l)
        } else {
            format!("−{}", frac(l))
        };
        s.push_str(&format!("{sign}{coef}e^{rate}t"));
    }
    Some(s)
}

/// `` `q_d0 = …`, `q_d1 = …` (`qdot_d(0) = [0, -2, 0]`) ``, or `None` for a reference not of the
/// paper's form.
fn formulas(s: &CheckedScenario) -> (Option<String>, String) {
    let coordinates = s.reference().coordinates();
    let formulas: Option<Vec<String>> = coordinates
        .iter()
        .enumerate()
        .map(|(i, t)| trajectory(i, t).map(|f| format!("`{f}`")))
        .collect();
    let rest = if coordinates.iter().all(|t| t.jet(0.0).1.abs() < 1e-12) {
        " (every `qdot_d(0) = 0`)".to_string()
    } else {
        format!(
            " (`qdot_d(0) = {}`)",
            list(&coordinates.iter().map(|t| t.jet(0.0).1).collect::<Vec<_>>())
        )
    };
    (formulas.map(|f| f.join(", ")), rest)
}

fn reference_sentence(cases: &[Case]) -> String {
    let default = PaperReading::default();
    let Some(first) = cases.iter().find(|c| c.def.reading == default) else {
        return format!("Desired trajectory: {UNSET}.");
    };
    let (f, rest) = formulas(&first.scenario);
    let Some(f) = f else {
        return format!(
            "Desired trajectory: the scenario's own `[reference]` (not the paper's form){rest}."
        );
    };
    let mut s = format!(
        "Desired trajectory **[choice]**: the extraction lost its signs; docs/SPEC.md §2.3 restores them in its `{}` reading (the default, used by every table) as {f}{rest}",
        default.name()
    );
    for reading in PaperReading::ALL.into_iter().filter(|r| *r != default) {
        let runs: Vec<&Case> = cases.iter().filter(|c| c.def.reading == reading).collect();
        let Some(c) = runs.first() else {
            continue;
        };
        let (f, rest) = formulas(&c.scenario);
        let names: Vec<String> = runs.iter().map(|c| format!("`{}`", c.def.name)).collect();
        s.push_str(&format!(
            "; its `{}` reading (`reference.reading = \"{}\"`, cases {}) as {}{rest}",
            reading.name(),
            reading.name(),
            words(&names),
            f.unwrap_or_else(|| UNSET.into())
        ));
    }
    s.push('.');
    s
}

fn initial_sentence(first: &CheckedScenario, case2: Option<&CheckedScenario>) -> String {
    let mut s = match first.controllers().first() {
        Some(c) => {
            let qdot = if c.qdot0.iter().all(|&v| v == 0.0) {
                "0".to_string()
            } else {
                list(&c.qdot0)
            };
            format!(
                "Initial state **[choice]**: `q(0) = {} rad`, `qdot(0) = {qdot}`",
                list(&c.q0)
            )
        }
        None => format!("Initial state **[choice]**: {UNSET}"),
    };
    if let Some(case2) = case2 {
        let uniform: Option<Vec<String>> = case2
            .controllers()
            .iter()
            .map(|c| {
                let q = *c.q0.first()?;
                c.q0.iter().all(|&v| v == q).then(|| num(q))
            })
            .collect();
        match uniform {
            Some(q) => s.push_str(&format!(
                "; Case 2 uses {} rad in every coordinate",
                words(&q)
            )),
            None => s.push_str(&format!(
                "; Case 2 uses {}",
                words(
                    &case2
                        .controllers()
                        .iter()
                        .map(|c| format!("`q(0) = {}`", list(&c.q0)))
                        .collect::<Vec<_>>()
                )
            )),
        }
    }
    s.push('.');
    s
}

/// `[-1, 0, 1]` as `{−1, 0, 1}^3` and its node count.
fn grid(levels: &[f64]) -> (String, String) {
    if levels.is_empty() {
        return (UNSET.into(), UNSET.into());
    }
    let text: Vec<String> = levels.iter().map(|&l| num(l).replace('-', "−")).collect();
    (
        format!("{{{}}}^3", text.join(", ")),
        levels.len().pow(3).to_string(),
    )
}

fn wnn_sentence(wnn: Option<&NetworkParams>) -> String {
    let (grid, nodes) = grid(wnn.map_or(&[], |w| w.centres.as_slice()));
    let weights = match wnn.map(|w| &w.initial_weights) {
        Some(w) if w.len() > 1 => format!("`{}_i`", per(w)),
        other => format!("`{}`", other.map_or(UNSET.into(), per)),
    };
    format!(
        "WNN **[choice]**: one network per coordinate with input `(e_i, edot_i, s_i)`, {nodes} \
         nodes on the grid `{grid}`, dilation {}; initial weights {weights} on every node of \
         coordinate i (**[choice of reading]** of Table 5); `N_hat(0) = {}`, `nN = {}` **[choice]**.",
        opt(wnn.map(|w| w.dilation)),
        wnn.map_or(UNSET.into(), |w| per(&w.n_hat_initial)),
        opt(wnn.map(|w| w.n_learning_rate))
    )
}

fn rbf_sentence(wnn: Option<&NetworkParams>, rbf: Option<&NetworkParams>) -> String {
    match (wnn, rbf) {
        (Some(w), Some(r)) if w == r => "NFTSMC-RBF: the same as the WNN with a Gaussian basis, \
             same centres, width, rates and initial weights."
            .into(),
        (_, Some(r)) => format!(
            "NFTSMC-RBF: the WNN's structure with a Gaussian basis and its own network: {}.",
            Table::try_from(r)
                .unwrap_or_default()
                .iter()
                .map(|(k, v)| format!("`{k} = {}`", text(v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        (_, None) => format!("NFTSMC-RBF: {UNSET}."),
    }
}

fn observer_sentence(observer: Option<&ObserverParams>) -> String {
    let gain = match observer.map(|o| o.gain.as_slice()) {
        Some([one]) => format!("{} I", num(*one)),
        Some(all) => format!(
            "diag({})",
            all.iter().map(|&g| num(g)).collect::<Vec<_>>().join(", ")
        ),
        None => format!("{UNSET} I"),
    };
    format!(
        "NFTSMC-DO **[choice]**: Chen-type lumped-uncertainty observer, `L = {gain}`, `Gamma_hat(0) = 0`."
    )
}

/// The leaves of a table as `(dotted path, value)`, in key order.
fn leaves(t: &Table, prefix: &str, out: &mut Vec<(String, Value)>) {
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(sub) => leaves(sub, &path, out),
            _ => out.push((path, v.clone())),
        }
    }
}

/// The short name of a configuration key in prose: its last part, `N` for the gain `n_gain`.
fn key_name(path: &str) -> &str {
    match path.rsplit('.').next().unwrap_or(path) {
        "n_gain" => "N",
        other => other,
    }
}

/// The Fig. 3 variants against the first controller: `` `g2 = 1.3` and `1.9`, `N = 5` and `50` ``.
fn variants_text(s: Option<&CheckedScenario>) -> String {
    let Some(s) = s else {
        return UNSET.into();
    };
    // Each configuration as the TOML table `spacearm show` prints, to name its changed keys.
    let tables: Vec<Table> = feedback(s)
        .filter_map(|c| Table::try_from(c).ok())
        .collect();
    let Some(first) = tables.first() else {
        return UNSET.into();
    };
    let mut base = Vec::new();
    leaves(first, "", &mut base);
    // (changed keys, values in order of the variants)
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    for t in tables.iter().skip(1) {
        let mut mine = Vec::new();
        leaves(t, "", &mut mine);
        let changed: Vec<(&str, String)> = mine
            .iter()
            .filter(|(k, v)| base.iter().find(|(b, _)| b == k).map(|(_, bv)| bv) != Some(v))
            .map(|(k, v)| (key_name(k), text(v)))
            .collect();
        let values = distinct(changed.iter().map(|(_, v)| v.clone()));
        let (key, value) = match values.as_slice() {
            [one] => (
                changed
                    .iter()
                    .map(|(k, _)| *k)
                    .collect::<Vec<_>>()
                    .join(" = "),
                one.clone(),
            ),
            _ => (
                changed
                    .iter()
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                String::new(),
            ),
        };
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(value),
            None => groups.push((key, vec![value])),
        }
    }
    groups
        .iter()
        .map(|(key, values)| {
            let mut items: Vec<String> = values.iter().map(|v| format!("`{v}`")).collect();
            if let Some(first) = items.first_mut() {
                *first = if values[0].is_empty() {
                    format!("`{key}`")
                } else {
                    format!("`{key} = {}`", values[0])
                };
            }
            words(&items)
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The choices of docs/SPEC.md and the simulation settings that separate our numbers from the paper's.
pub fn differences(cases: &[Case]) -> Vec<String> {
    let Some(first) = cases.first().map(|c| &c.scenario) else {
        return Vec::new();
    };
    use ControllerConfig as C;
    let wnn = |case| {
        first_config(cases, case, |c| match c {
            C::NftsmcWnn(c) => Some(&c.wnn),
            _ => None,
        })
    };
    let rbf = first_config(cases, "case4", |c| match c {
        C::NftsmcRbf(c) => Some(&c.rbf),
        _ => None,
    });
    let observer = first_config(cases, "case4", |c| match c {
        C::NftsmcDo(c) => Some(&c.observer),
        _ => None,
    });
    let hosmc = first_config(cases, "case1-hosmc", |c| match c {
        C::Hosmc(c) => Some(&c.reaching),
        _ => None,
    });
    let tsmc = first_config(cases, "case1", |c| match c {
        C::NonsingularTsmc(c) => Some(c),
        _ => None,
    });
    let exponent = tsmc.map_or(UNSET.into(), |t| frac(t.surface.exponent));
    let main = scenario(cases, "case3").unwrap_or(first);
    let (sim, m) = (main.sim(), main.metrics());
    let window_end = if m.window_end == sim.duration {
        "T".to_string()
    } else {
        format!("{} s", m.window_end)
    };
    let [a, b] = paper::AVERAGING_WINDOW;
    let [e1, e2] = paper::ENERGY_UPPER_LIMITS;
    vec![
        reference_sentence(cases),
        initial_sentence(first, scenario(cases, "case2")),
        format!(
            "Uncertainty bound `rho = a0 + a1 |e| + a2 |edot|`, elementwise **[choice]**; switching gain `eps = {}` **[choice]**.",
            eps_values(cases.iter().map(|c| &c.scenario))
        ),
        wnn_sentence(wnn("case3")),
        rbf_sentence(wnn("case4"), rbf),
        observer_sentence(observer),
        format!(
            "HOSMC **[choice]**: super-twisting on the same surface, `k1 = {}`, `k2 = {}`.",
            opt(hosmc.map(|h| h.k1)),
            opt(hosmc.map(|h| h.k2))
        ),
        format!(
            "Case 1 \"TSMC\" **[choice]**: the nonsingular TSMC of Feng, Yu and Man (2002) with `beta = {}`, `p/q = {exponent}`, `eta = {}`; the paper's ref. [{}] is not specified further.",
            opt(tsmc.map(|t| t.surface.beta)),
            opt(tsmc.and_then(|t| rate(&t.reaching).0)),
            paper::TSMC_REFERENCE
        ),
        format!(
            "Fig. 3 parameter variants **[choice]**: the paper does not list them; we run the paper's set against {}, one change at a time.",
            variants_text(scenario(cases, "case1-params"))
        ),
        format!(
            "Steady-state window **[choice]**: `[{} s, {window_end}]` for the mean error, RMSE, IAE and ITAE (the paper's text mentions {a}–{b} s for averages); energy and smoothness over the whole run (the paper's formula shows an integral from 0 to {e1} or {e2}, the exponent being lost).",
            m.window_start
        ),
        format!(
            "Convergence time: the first `t_c` after which `|e_i| <= delta` for good, `delta = {} rad`; the paper does not state its threshold.",
            sci(m.delta)
        ),
        format!(
            "Simulation: sampled-data control every `Tc = {} s` with zero-order hold; plant integrated by `{:?}` with step `dt = {} s`; duration {} s; adaptive states by forward Euler at `Tc`; metrics on every control sample, threshold `delta = {} rad`, window `[{}, {}] s`. The paper states none of its step size, solver or thresholds.",
            sim.control_period, sim.integrator, sim.dt, sim.duration, m.delta, m.window_start, m.window_end
        ),
        "Why exact digits cannot match: the paper's step size, solver, sampling, convergence threshold, metric window and several signs and exponents (lost in extraction) are unknown; sliding-mode chattering makes steady-state metrics (RMSE, smoothness) depend strongly on the step size and sampling; and the paper's own tables are not always consistent with its printed percentages (see the \"from its table\" columns).".into(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CASES;
    use spacearm_sim::overrides::{Override, apply_all};
    use spacearm_sim::run::ScenarioOutcome;
    use spacearm_sim::source::{check_tree, scenario_tree};

    /// The report's cases as checked scenarios with empty outcomes, with `overrides(preset)`.
    fn cases(overrides: impl Fn(&str) -> Vec<Override>) -> Vec<Case> {
        CASES
            .iter()
            .map(|&def| {
                let mut tree = scenario_tree(def.preset).unwrap();
                apply_all(&mut tree, &def.overrides()).unwrap();
                apply_all(&mut tree, &overrides(def.name)).unwrap();
                let scenario = check_tree(tree, def.name).unwrap();
                Case {
                    def,
                    outcome: ScenarioOutcome {
                        name: def.name.into(),
                        description: String::new(),
                        n: 3,
                        scenario_toml: String::new(),
                        robot_files: Vec::new(),
                        runs: Vec::new(),
                    },
                    scenario,
                    wall_time: 0.0,
                }
            })
            .collect()
    }

    #[test]
    fn every_value_is_found_in_the_presets() {
        let cases = cases(|_| Vec::new());
        let text = differences(&cases).join("\n");
        assert!(!text.contains(UNSET), "{text}");
        assert!(!sensitivity_baseline(&cases, "case3").contains(UNSET));
        assert_eq!(
            settings_line(&cases, None),
            "Every case of docs/SPEC.md §6 (`case1` and `case2` again under the `zero_velocity` reading of the reference), duration 20 s (the paper's T), dt = control period = 1e-4 s, RK4."
        );
        assert_eq!(
            sensitivity_baseline(&cases, "case3"),
            "dt = 1e-4 s, eps = 0.5, sign, kappa = 0.8"
        );
        for expected in [
            "`q(0) = [2, 2, 2] rad`, `qdot(0) = 0`; Case 2 uses 1.5, 2 and 2.5 rad in every coordinate.",
            "27 nodes on the grid `{−1, 0, 1}^3`, dilation 2; initial weights `[0.1, 0.2, 0.5]_i`",
            "`N_hat(0) = 20`, `nN = 0.01`",
            "same centres, width, rates and initial weights.",
            "`L = 50 I`",
            "`k1 = 10`, `k2 = 20`",
            "`beta = 1`, `p/q = 5/3`, `eta = 0.5`",
            "against `g2 = 1.3` and `1.9`, `N = 5` and `50`, `b1 = b2 = 0.5` and `2`, one change",
            "`[5 s, T]`",
            "`delta = 1e-3 rad`",
            "its `literal` reading (the default, used by every table) as `q_d0 = 5/4 − 7/5 e^−t + 7/20 e^−4t`, `q_d1 = 27/20 + e^−t + 1/4 e^−4t`",
            "its `zero_velocity` reading (`reference.reading = \"zero_velocity\"`, cases `case1-zero-velocity` and `case2-zero-velocity`) as `q_d0 = 5/4 − 7/5 e^−t + 7/20 e^−4t`, `q_d1 = 27/20 − e^−t + 1/4 e^−4t`",
        ] {
            assert!(text.contains(expected), "{expected}\nnot in\n{text}");
        }
    }

    #[test]
    fn the_text_follows_the_presets() {
        let set = |key: &str, value: Value| Override {
            key: key.into(),
            value,
        };
        let float = Value::Float;
        let dt = || set("sim.dt", float(5e-5));
        let cases = cases(|preset| match preset {
            "case3" => vec![
                set("controllers.NFTSMC-WNN.wnn.dilation", float(3.0)),
                set("controllers.NFTSMC-WNN.wnn.initial_weights", float(0.3)),
                set(
                    "controllers.*.reaching.boundary.kind",
                    Value::String("sat".into()),
                ),
                set("controllers.*.reaching.boundary.phi", float(0.01)),
            ],
            "case4" => vec![
                set("controllers.NFTSMC-WNN.wnn.dilation", float(3.0)),
                set("controllers.NFTSMC-RBF.rbf.dilation", float(4.0)),
                set(
                    "controllers.NFTSMC-DO.observer.gain",
                    Value::Array(vec![float(50.0), float(40.0), float(30.0)]),
                ),
            ],
            "case1" => vec![dt(), set("controllers.TSMC.reaching.eps", float(0.7))],
            "case1-hosmc" => vec![dt(), set("controllers.HOSMC.reaching.k1", float(12.0))],
            _ => vec![dt()],
        });
        let text = differences(&cases).join("\n");
        assert!(text.contains("dilation 3;"), "{text}");
        assert!(
            text.contains("initial weights `0.3` on every node"),
            "{text}"
        );
        assert!(text.contains("`L = diag(50, 40, 30)`"), "{text}");
        assert!(text.contains("`eta = 0.7`"), "{text}");
        assert!(text.contains("`k1 = 12`, `k2 = 20`"), "{text}");
        assert!(
            text.contains(
                "NFTSMC-RBF: the WNN's structure with a Gaussian basis and its own network: "
            ),
            "the RBF's network differs from the WNN's: {text}"
        );
        assert!(text.contains("switching gain `eps = 0.5 / 0.7`"), "{text}");
        assert!(settings_line(&cases, None).contains("dt = 5e-5 s, control period = 1e-4 s"));
        assert_eq!(
            sensitivity_baseline(&cases, "case3"),
            "dt = 1e-4 s, eps = 0.5, sat, phi = 0.01, kappa = 0.8"
        );
    }

    #[test]
    fn fractions_and_numbers() {
        assert_eq!(frac(5.0 / 4.0), "5/4");
        assert_eq!(frac(7.0 / 20.0), "7/20");
        assert_eq!(frac(27.0 / 20.0), "27/20");
        assert_eq!(frac(5.0 / 3.0), "5/3");
        assert_eq!(frac(1.0), "1");
        assert_eq!(sci(1e-4), "1e-4");
        assert_eq!(num(2.0), "2");
        assert_eq!(words(&["a".into(), "b".into(), "c".into()]), "a, b and c");
    }

    #[test]
    fn the_papers_reference_reads_as_spec_writes_it() {
        use spacearm_sim::{PaperReading, trajectory::paper_trajectories};
        let formulas = |reading| -> Vec<String> {
            paper_trajectories(reading)
                .iter()
                .enumerate()
                .filter_map(|(i, t)| trajectory(i, t))
                .collect()
        };
        assert_eq!(
            formulas(PaperReading::Literal),
            [
                "q_d0 = 5/4 − 7/5 e^−t + 7/20 e^−4t",
                "q_d1 = 27/20 + e^−t + 1/4 e^−4t",
                "q_d2 = 11/20 + e^−t − 1/4 e^−4t"
            ]
        );
        assert_eq!(
            formulas(PaperReading::ZeroVelocity),
            [
                "q_d0 = 5/4 − 7/5 e^−t + 7/20 e^−4t",
                "q_d1 = 27/20 − e^−t + 1/4 e^−4t",
                "q_d2 = −11/20 + e^−t − 1/4 e^−4t"
            ]
        );
    }
}
