//! The tune file the tuning tests share: a short robust tune of Case 3's NFTSMC-WNN.

/// `budget` evaluations on `draws` draws of kappa (uniform on [0.6, 1]), seed `seed`, 0.5 s runs
/// with the metric window [0.1, 0.5] s, CMA-ES with 4 candidates per generation, two keys
/// (`surface.b1` on a log scale in [0.2, 5], `wnn.n_hat_initial` in [5, 60]), the summed RMSE
/// plus 1e-3 times the largest coordinate's energy, validated on 2 fresh draws. `extra` is put
/// in among the top-level settings (say `"sigma = 0.8"`).
pub fn case3_tune(budget: usize, draws: usize, seed: u64, extra: &str) -> String {
    format!(
        r#"
scenario = "case3"
controller = "NFTSMC-WNN"
budget = {budget}
population = 4
seed = {seed}
draws = {draws}
validation_draws = 2
objective = [{{ metric = "rmse", reduce = "sum" }}, {{ metric = "energy", reduce = "max", weight = 1e-3 }}]
{extra}
[set]
"sim.duration" = 0.5
"metrics.window" = [0.1, 0.5]
[[parameters]]
key = "nominal.kappa"
distribution = {{ kind = "uniform", low = 0.6, high = 1.0 }}
[[keys]]
key = "controllers.NFTSMC-WNN.surface.b1"
low = 0.2
high = 5.0
scale = "log"
[[keys]]
key = "controllers.NFTSMC-WNN.wnn.n_hat_initial"
low = 5.0
high = 60.0
"#
    )
}
