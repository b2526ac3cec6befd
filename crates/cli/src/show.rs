//! `spacearm show`: a scenario as a complete, commented TOML file.

use spacearm_sim::scenario::CheckedScenario;

use crate::error::InputError;

/// Comments placed before each table header.
const SECTION_NOTES: [(&str, &str); 9] = [
    (
        "[robot]",
        "The plant. Planar: base (index 0) then links. masses kg, inertias kg·m² about each CoM,\n# lengths m (lengths[0] = L0, base CoM to joint 1), com_offsets m (one per link; a leading 0 for the base may be given).\n# Spatial: urdf = \"FILE.urdf\" (relative to this file) or shipped = \"satellite-7dof\", and\n# base = \"free-floating\" (joints controlled) or \"attitude-controlled\" (base rotation vector, then joints).",
    ),
    (
        "[nominal]",
        "The controller's own model: exact, scaled (D0 = kappa D, H0 = kappa H) or perturbed parameters.",
    ),
    (
        "[[disturbance]]",
        "External torque tau_d(t) (N·m), a sum of terms: paper, sinusoids, step, noise.",
    ),
    (
        "[reference]",
        "Desired trajectory q_d(t) per coordinate (rad), with analytic derivatives.",
    ),
    (
        "[initial]",
        "Initial state: q (rad) and qdot (rad/s), a number for every coordinate or a list.",
    ),
    (
        "[sim]",
        "Sampled-data simulation: duration s, plant step dt s, control period s (a whole multiple of dt),\n# integrator rk4 | dopri5.",
    ),
    (
        "[metrics]",
        "docs/SPEC.md §5 metrics: convergence threshold delta (rad) and steady-state window (s).",
    ),
    (
        "[record]",
        "Record every k-th control sample in the time series (metrics always use every sample).",
    ),
    (
        "[[controllers]]",
        "A controller to compare: a label (also its result folder) and its parameters.",
    ),
];

/// Renders a checked scenario as commented TOML.
pub fn commented_toml(scenario: &CheckedScenario) -> Result<String, InputError> {
    let text = scenario
        .source()
        .to_toml_string()
        .map_err(|e| InputError::new(format!("could not write the scenario as TOML: {e}")))?;
    let mut out = String::new();
    out.push_str(&format!("# spacearm scenario `{}`\n", scenario.name()));
    for line in scenario.source().description.lines() {
        out.push_str(&format!("# {line}\n"));
    }
    out.push_str("# Run it with: spacearm run THIS_FILE.toml --out DIR  (override keys with --set KEY=VALUE)\n\n");
    let mut seen_controllers = false;
    for line in text.lines() {
        let trimmed = line.trim();
        if let Some((_, note)) = SECTION_NOTES.iter().find(|(h, _)| *h == trimmed) {
            let repeat = trimmed == "[[controllers]]" && seen_controllers;
            if !repeat {
                if !out.ends_with("\n\n") {
                    out.push('\n');
                }
                out.push_str(&format!("# {note}\n"));
            }
            seen_controllers |= trimmed == "[[controllers]]";
        }
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}
