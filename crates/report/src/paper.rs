//! The paper's published numbers (Mei et al. 2026, Aerospace 13(4) 334), as data.
//!
//! Every value is copied from the paper's Tables 2, 3, 4, 6, 7 and 8 (numbers survived the text
//! extraction; exponents were rebuilt from the `× 10−k` notation). Signs in Table 7 are as
//! extracted: a leading `−` survived for some entries, but the extraction lost other minus signs
//! elsewhere in the paper, so a positive sign there is not certain (marked in the report). Two
//! ITAE entries of NFTSMC-RBF are negative in the extracted table, which an integral of
//! `t |e|` cannot be.
//!
//! Besides the tables: the cases of ours that stand for the paper's study ([`CASES`], each a
//! preset of `spacearm_sim::presets` under a reading of the paper's reference), the citation,
//! the paper's duration, Case 2's convergence times from the text, the figures and the case and
//! plot of ours that stands for each, and the few other numbers the report's prose quotes.
//! Nothing outside this module writes a paper number.

use spacearm_sim::PaperReading;
use spacearm_sim::overrides::Override;
use toml::Value;

use crate::metric::Metric;

/// One case the report runs: the folder under `cases/`, the preset and the reading of the
/// paper's reference it runs under.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CaseDef {
    /// The case's name: its folder under `cases/` and its key among the outcomes.
    pub name: &'static str,
    /// The built-in preset it runs.
    pub preset: &'static str,
    /// The reading of the paper's reference (docs/SPEC.md §2.3); the preset's own (the
    /// default) unless `reference.reading` is overridden.
    pub reading: PaperReading,
}

const fn default_case(preset: &'static str) -> CaseDef {
    CaseDef {
        name: preset,
        preset,
        reading: PaperReading::Literal,
    }
}

/// The cases the report runs, in order (docs/SPEC.md §6): every preset under the default
/// (literal) reading of the reference, then Cases 1 and 2 again under the zero-velocity reading,
/// the only cases whose tables the report shows under both.
pub const CASES: [CaseDef; 8] = [
    default_case("case1"),
    default_case("case1-hosmc"),
    default_case("case1-params"),
    default_case("case2"),
    default_case("case3"),
    default_case("case4"),
    CaseDef {
        name: "case1-zero-velocity",
        preset: "case1",
        reading: PaperReading::ZeroVelocity,
    },
    CaseDef {
        name: "case2-zero-velocity",
        preset: "case2",
        reading: PaperReading::ZeroVelocity,
    },
];

/// The case of this name.
pub fn case_def(name: &str) -> Option<&'static CaseDef> {
    CASES.iter().find(|c| c.name == name)
}

impl CaseDef {
    /// The `--set` overrides that make this case from its preset (none for the default reading).
    pub fn overrides(&self) -> Vec<Override> {
        if self.reading == PaperReading::default() {
            return Vec::new();
        }
        vec![Override {
            key: "reference.reading".into(),
            value: Value::String(self.reading.name().into()),
        }]
    }
}

/// The paper, cited.
pub const PAPER: &str = "Mei, Zheng, Ai, Xiong, Zhu, Fu: “Adaptive Nonsingular Fast Terminal \
Sliding Mode Control for Space Robot Based on Wavelet Neural Network Under Lumped \
Uncertainties”, Aerospace 2026, 13(4), 334. doi:10.3390/aerospace13040334";

/// The paper's duration `T` of every case (s).
pub const DURATION: f64 = 20.0;

/// The window the paper's text mentions for averages (s).
pub const AVERAGING_WINDOW: [f64; 2] = [5.0, 20.0];

/// The upper limits the paper's energy formula shows for its integral from 0 (the exponent was
/// lost in extraction: 2 or 20 s).
pub const ENERGY_UPPER_LIMITS: [f64; 2] = [2.0, 20.0];

/// The steady-state accuracies the paper discusses for its error figures (powers of ten, rad).
pub const STEADY_STATE_EXPONENTS: [i32; 2] = [-4, -5];

/// The paper's reference number for Case 1's TSMC.
pub const TSMC_REFERENCE: u8 = 34;

/// A statement of the paper's text on Case 2 (§5.2, Figs. 7–8): the controller converges from
/// `q(0) = q0` in every coordinate in about `time` seconds (slowest joint).
#[derive(Clone, Copy, Debug)]
pub struct Case2Time {
    /// The initial angle of every coordinate (rad).
    pub q0: f64,
    /// The convergence time the text states (s).
    pub time: f64,
}

/// Where the paper states Case 2's convergence times.
pub const CASE2_SOURCE: &str = "§5.2 text (Figs. 7–8)";

/// The controller of Case 2's statement and our preset that runs it.
pub const CASE2_COLUMN: Column = Column {
    paper: "NFTSMC",
    preset: "case2",
    label: "NFTSMC",
};

/// Case 2's convergence times from the text.
pub const CASE2_TIMES: [Case2Time; 3] = [
    Case2Time { q0: 1.5, time: 2.0 },
    Case2Time { q0: 2.0, time: 1.8 },
    Case2Time {
        q0: 2.5,
        time: 1.83,
    },
];

/// A paper figure and the case and standard plot of ours that stand for it.
#[derive(Clone, Copy, Debug)]
pub struct PaperFigure {
    /// The figure's number in the paper.
    pub number: u8,
    /// The paper's caption (shortened).
    pub caption: &'static str,
    /// Our preset that draws it.
    pub preset: &'static str,
    /// The standard plot of that preset (`cases/<preset>/plots/<stem>.svg`).
    pub stem: &'static str,
}

/// Figs. 3–16 of the paper.
pub const FIGURES: [PaperFigure; 14] = [
    PaperFigure {
        number: 3,
        caption: "Tracking errors under different parameters",
        preset: "case1-params",
        stem: "error",
    },
    PaperFigure {
        number: 4,
        caption: "Trajectory tracking (NFTSMC vs TSMC)",
        preset: "case1",
        stem: "tracking",
    },
    PaperFigure {
        number: 5,
        caption: "Trajectory tracking errors (NFTSMC vs TSMC)",
        preset: "case1",
        stem: "error",
    },
    PaperFigure {
        number: 6,
        caption: "Tracking error comparisons with Higher-Order Sliding Mode Controller",
        preset: "case1-hosmc",
        stem: "error_log",
    },
    PaperFigure {
        number: 7,
        caption: "Trajectory tracking under different initial states",
        preset: "case2",
        stem: "tracking",
    },
    PaperFigure {
        number: 8,
        caption: "Trajectory tracking errors (different initial states)",
        preset: "case2",
        stem: "error",
    },
    PaperFigure {
        number: 9,
        caption: "Trajectory tracking (NFTSMC vs NFTSMC-WNN)",
        preset: "case3",
        stem: "tracking",
    },
    PaperFigure {
        number: 10,
        caption: "Trajectory tracking errors (NFTSMC vs NFTSMC-WNN)",
        preset: "case3",
        stem: "error_log",
    },
    PaperFigure {
        number: 11,
        caption: "Input torques (NFTSMC vs NFTSMC-WNN)",
        preset: "case3",
        stem: "torque",
    },
    PaperFigure {
        number: 12,
        caption: "The adaptive value of ψ̂ (weight norm per coordinate)",
        preset: "case3",
        stem: "weights",
    },
    PaperFigure {
        number: 13,
        caption: "The adaptive value of N̂",
        preset: "case3",
        stem: "n_hat",
    },
    PaperFigure {
        number: 14,
        caption: "Trajectory tracking (WNN vs RBF vs DO)",
        preset: "case4",
        stem: "tracking",
    },
    PaperFigure {
        number: 15,
        caption: "Trajectory tracking errors (WNN vs RBF vs DO)",
        preset: "case4",
        stem: "error_log",
    },
    PaperFigure {
        number: 16,
        caption: "Input torques (WNN vs RBF vs DO)",
        preset: "case4",
        stem: "torque",
    },
];

/// A printed overall figure, by table, metric and baseline column.
#[derive(Clone, Copy, Debug)]
pub struct Cited {
    /// The table's number.
    pub table: u8,
    /// The metric.
    pub metric: Metric,
    /// Index of the baseline column.
    pub baseline: usize,
}

/// The printed overall figures the report quotes as reproduced by the mean of per-joint
/// percentages, from the paper's own values.
pub const CITED_MEAN: [Cited; 3] = [
    Cited {
        table: 2,
        metric: Metric::ConvergenceTime,
        baseline: 1,
    },
    Cited {
        table: 4,
        metric: Metric::ConvergenceTime,
        baseline: 1,
    },
    Cited {
        table: 6,
        metric: Metric::ConvergenceTime,
        baseline: 1,
    },
];

/// The printed overall figures the report quotes as reproduced by the improvement of the sums.
pub const CITED_TOTALS: [Cited; 4] = [
    Cited {
        table: 7,
        metric: Metric::Rmse,
        baseline: 1,
    },
    Cited {
        table: 7,
        metric: Metric::Iae,
        baseline: 1,
    },
    Cited {
        table: 8,
        metric: Metric::Energy,
        baseline: 1,
    },
    Cited {
        table: 8,
        metric: Metric::Smoothness,
        baseline: 1,
    },
];

/// The paper's table of this number.
pub fn table(number: u8) -> Option<&'static PaperTable> {
    TABLES.iter().find(|t| t.number == number)
}

impl Cited {
    /// The printed overall figure and its convention.
    pub fn printed(&self) -> Option<(f64, Overall)> {
        table(self.table)?
            .printed
            .iter()
            .find(|p| p.metric == self.metric && p.baseline == self.baseline)?
            .overall
    }
}

impl PaperTable {
    /// The paper's values of `metric` for column `column`, per coordinate.
    pub fn values_of(&self, metric: Metric, column: usize) -> Option<[f64; 3]> {
        let k = self.metrics.iter().position(|&m| m == metric)?;
        self.values.get(k)?.get(column).copied()
    }
}

/// How the paper turns per-coordinate improvements into one "overall" figure: sim's
/// [`Convention`](spacearm_sim::metrics::Convention). Tables 2, 3, 4 and 6 take the mean of the
/// per-coordinate improvements (Table 4's 20.74 % is the mean of 18.64, 25.00 and 18.59 %);
/// Tables 7, 8 and the abstract the improvement of the sums (Table 8's energy 77.36 % is
/// (31.11 − 7.044) / 31.11).
pub use spacearm_sim::metrics::Convention as Overall;

/// A controller column of a paper table and the run of ours that stands for it.
#[derive(Clone, Copy, Debug)]
pub struct Column {
    /// The paper's name for it.
    pub paper: &'static str,
    /// Our preset that runs it.
    pub preset: &'static str,
    /// The controller's label in that preset.
    pub label: &'static str,
}

/// An improvement percentage printed in the paper, of the first column over `baseline`.
#[derive(Clone, Copy, Debug)]
pub struct Printed {
    /// The metric.
    pub metric: Metric,
    /// Index of the baseline column.
    pub baseline: usize,
    /// Per-coordinate percentages, if printed.
    pub per_coordinate: Option<[f64; 3]>,
    /// The overall percentage and how the paper forms it.
    pub overall: Option<(f64, Overall)>,
    /// Where the claim is also stated (abstract, text), for the verdict table.
    pub source: &'static str,
}

/// One of the paper's result tables.
#[derive(Clone, Copy, Debug)]
pub struct PaperTable {
    /// Table number in the paper.
    pub number: u8,
    /// The paper's title of the table.
    pub title: &'static str,
    /// The controllers compared; the first is the one the paper promotes.
    pub columns: &'static [Column],
    /// The metrics tabulated.
    pub metrics: &'static [Metric],
    /// `values[metric][column][coordinate]`, in the metric's unit.
    pub values: &'static [&'static [[f64; 3]]],
    /// The improvement percentages printed in the table and the text.
    pub printed: &'static [Printed],
}

const NFTSMC1: Column = Column {
    paper: "NFTSMC",
    preset: "case1",
    label: "NFTSMC",
};
const TSMC: Column = Column {
    paper: "TSMC",
    preset: "case1",
    label: "TSMC",
};
const PROPOSED_H: Column = Column {
    paper: "Proposed (constant-rate reaching)",
    preset: "case1-hosmc",
    label: "NFTSMC",
};
const HOSMC: Column = Column {
    paper: "HOSMC",
    preset: "case1-hosmc",
    label: "HOSMC",
};
const WNN3: Column = Column {
    paper: "Proposed (NFTSMC-WNN)",
    preset: "case3",
    label: "NFTSMC-WNN",
};
const NFTSMC3: Column = Column {
    paper: "NFTSMC",
    preset: "case3",
    label: "NFTSMC",
};
const WNN4: Column = Column {
    paper: "Proposed (NFTSMC-WNN)",
    preset: "case4",
    label: "NFTSMC-WNN",
};
const RBF4: Column = Column {
    paper: "NFTSMC-RBF",
    preset: "case4",
    label: "NFTSMC-RBF",
};

/// Tables 2, 3, 4, 6, 7 and 8 of the paper.
pub const TABLES: [PaperTable; 6] = [
    // Table 2. Comparison of convergence time between TSMC and the NFTSMC (Case 1).
    PaperTable {
        number: 2,
        title: "Comparison of convergence time between TSMC and the NFTSMC",
        columns: &[NFTSMC1, TSMC],
        metrics: &[Metric::ConvergenceTime],
        values: &[&[[2.7, 1.8, 2.1], [3.6, 3.7, 2.9]]],
        printed: &[Printed {
            metric: Metric::ConvergenceTime,
            baseline: 1,
            per_coordinate: Some([25.0, 51.35, 27.59]),
            overall: Some((34.65, Overall::MeanOfCoordinates)),
            source: "Table 2; §5.1 text",
        }],
    },
    // Table 3. Tracking performance comparisons with Higher-Order Sliding Mode Controller.
    // Printed q0 convergence percentage −4.65 % does not follow from 2.58 vs 2.67 s (−3.49 %).
    PaperTable {
        number: 3,
        title: "Tracking performance comparisons with Higher-Order Sliding Mode Controller",
        columns: &[PROPOSED_H, HOSMC],
        metrics: &[Metric::ConvergenceTime, Metric::MeanError],
        values: &[
            &[[2.67, 1.76, 2.09], [2.58, 1.8, 2.02]],
            &[
                [2.4272e-5, 2.038e-5, 1.8721e-5],
                [4.1325e-4, 9.7804e-4, 1.0822e-3],
            ],
        ],
        printed: &[
            Printed {
                metric: Metric::ConvergenceTime,
                baseline: 1,
                per_coordinate: Some([-4.65, 2.22, -3.47]),
                overall: Some((-1.97, Overall::MeanOfCoordinates)),
                source: "Table 3; §5.1 text (\"slight delay of 1.97 %\")",
            },
            Printed {
                metric: Metric::MeanError,
                baseline: 1,
                per_coordinate: Some([94.13, 97.92, 98.27]),
                overall: Some((96.77, Overall::MeanOfCoordinates)),
                source: "Table 3; §5.1 text (\"96.77 % in tracking accuracy\")",
            },
        ],
    },
    // Table 4. Controller performance comparison (Case 3).
    PaperTable {
        number: 4,
        title: "Controller performance comparison (convergence time)",
        columns: &[WNN3, NFTSMC3],
        metrics: &[Metric::ConvergenceTime],
        values: &[&[[1.92, 1.59, 2.54], [2.36, 2.12, 3.12]]],
        printed: &[Printed {
            metric: Metric::ConvergenceTime,
            baseline: 1,
            per_coordinate: Some([18.64, 25.00, 18.59]),
            overall: Some((20.74, Overall::MeanOfCoordinates)),
            source: "Table 4; abstract (\"reduces the convergence time by 20.74 %\")",
        }],
    },
    // Table 6. Comparison of convergence time between NFTSMC-RBF and the proposed control (Case 4).
    PaperTable {
        number: 6,
        title: "Comparison of convergence time between NFTSMC-RBF and the proposed control",
        columns: &[WNN4, RBF4],
        metrics: &[Metric::ConvergenceTime],
        values: &[&[[2.75, 1.74, 1.9], [2.78, 1.76, 1.97]]],
        printed: &[Printed {
            metric: Metric::ConvergenceTime,
            baseline: 1,
            per_coordinate: Some([1.08, 1.13, 3.55]),
            overall: Some((1.92, Overall::MeanOfCoordinates)),
            source: "Table 6; §5.4 text",
        }],
    },
    // Table 7. Tracking performance comparison (Cases 3 and 4; window 5-20 s [choice]).
    PaperTable {
        number: 7,
        title: "Tracking performance comparison",
        columns: &[WNN3, NFTSMC3, RBF4],
        metrics: &[Metric::MeanError, Metric::Rmse, Metric::Iae, Metric::Itae],
        values: &[
            &[
                [8.2062e-7, 1.0888e-5, -6.0091e-5],
                [2.8777e-6, 2.2947e-6, -1.3698e-4],
                [-3.6183e-6, -7.8962e-6, 1.1156e-5],
            ],
            &[
                [1.8188e-5, 1.8890e-5, 1.4855e-4],
                [3.0297e-5, 3.1501e-5, 2.2757e-4],
                [2.0336e-4, 2.2915e-4, 3.3738e-4],
            ],
            &[
                [1.5479e-4, 1.5757e-4, 1.3584e-3],
                [2.6152e-4, 2.6901e-4, 1.8349e-3],
                [1.6964e-3, 1.8708e-3, 2.8204e-3],
            ],
            &[
                [7.7746e-4, 8.0826e-4, 7.2543e-3],
                [1.3019e-3, 1.3594e-3, 1.0077e-2],
                [8.4812e-3, -9.4175e-3, -2.5112e-2],
            ],
        ],
        printed: &[
            Printed {
                metric: Metric::MeanError,
                baseline: 1,
                per_coordinate: None,
                overall: Some((63.29, Overall::OfTotals)),
                source: "§5.4 text; abstract",
            },
            Printed {
                metric: Metric::Rmse,
                baseline: 1,
                per_coordinate: None,
                overall: Some((35.85, Overall::OfTotals)),
                source: "§5.4 text; abstract",
            },
            Printed {
                metric: Metric::Iae,
                baseline: 1,
                per_coordinate: None,
                overall: Some((29.37, Overall::OfTotals)),
                source: "§5.4 text; abstract",
            },
            Printed {
                metric: Metric::Itae,
                baseline: 1,
                per_coordinate: None,
                overall: Some((93.06, Overall::OfTotals)),
                source: "§5.4 text; abstract",
            },
            Printed {
                metric: Metric::MeanError,
                baseline: 2,
                per_coordinate: None,
                overall: Some((87.75, Overall::OfTotals)),
                source: "§5.4 text",
            },
            Printed {
                metric: Metric::Rmse,
                baseline: 2,
                per_coordinate: None,
                overall: Some((81.66, Overall::OfTotals)),
                source: "§5.4 text",
            },
            Printed {
                metric: Metric::Iae,
                baseline: 2,
                per_coordinate: None,
                overall: Some((80.25, Overall::OfTotals)),
                source: "§5.4 text",
            },
            Printed {
                metric: Metric::Itae,
                baseline: 2,
                per_coordinate: None,
                overall: Some((73.54, Overall::OfTotals)),
                source: "§5.4 text",
            },
        ],
    },
    // Table 8. Energy consumption and control smoothness (Cases 3 and 4).
    PaperTable {
        number: 8,
        title: "Energy consumption and control smoothness",
        columns: &[WNN3, NFTSMC3, RBF4],
        metrics: &[Metric::Energy, Metric::Smoothness],
        values: &[
            &[
                [0.1810, 2.5895, 4.2739],
                [18.16, 6.2756, 6.6744],
                [4.1797, 2.4821, 3.3465],
            ],
            &[
                [3.16107e7, 3.04162e6, 3.16409e5],
                [2.3633e8, 3.15032e7, 1.82690e6],
                [2.58678e9, 3.96135e8, 4.89273e7],
            ],
        ],
        printed: &[
            Printed {
                metric: Metric::Energy,
                baseline: 1,
                per_coordinate: None,
                overall: Some((77.36, Overall::OfTotals)),
                source: "§5.4 text; the abstract attributes it to RBFNN",
            },
            Printed {
                metric: Metric::Smoothness,
                baseline: 1,
                per_coordinate: None,
                overall: Some((87.03, Overall::OfTotals)),
                source: "§5.4 text; the abstract attributes it to RBFNN",
            },
            Printed {
                metric: Metric::Energy,
                baseline: 2,
                per_coordinate: None,
                overall: Some((29.61, Overall::OfTotals)),
                source: "§5.4 text",
            },
            Printed {
                metric: Metric::Smoothness,
                baseline: 2,
                per_coordinate: None,
                overall: Some((98.85, Overall::OfTotals)),
                source: "§5.4 text",
            },
        ],
    },
];
