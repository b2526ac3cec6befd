//! The report as a value: what [`super::build`] returns and [`super::write`] and
//! [`super::render`] turn into files. Plain data, no I/O.

use spacearm_sim::PaperReading;

use crate::compare::{self, Claim, TextTable, Verdict};

/// A block of the report after the summary.
#[derive(Clone, Debug)]
pub enum Section {
    /// A heading with paragraphs.
    Heading {
        /// HTML id.
        id: &'static str,
        /// Heading text.
        title: String,
        /// Paragraphs (`code` spans allowed).
        text: Vec<String>,
    },
    /// A table.
    Table(TextTable),
    /// A figure.
    Figure(FigureEntry),
    /// A bullet list.
    List(Vec<String>),
    /// A list of links: text, relative href, note.
    Links(Vec<(String, String, String)>),
}

/// One figure of the report.
#[derive(Clone, Debug)]
pub struct FigureEntry {
    /// HTML id, e.g. `fig10`.
    pub id: String,
    /// Title, e.g. "Fig. 10 (paper): Trajectory tracking errors".
    pub title: String,
    /// What produced it.
    pub caption: String,
    /// The command that reproduces it alone.
    pub command: String,
    /// Relative path of the SVG file beside the report.
    pub file: String,
    /// The SVG text.
    pub svg: String,
    /// Draw at half width.
    pub small: bool,
}

/// Everything the report shows.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Key findings in words, shown at the top.
    pub findings: Vec<String>,
    /// The claims with verdicts.
    pub claims: Vec<Claim>,
    /// The run settings, one line.
    pub settings: String,
    /// Wall time of the simulations (s).
    pub wall_time: f64,
    /// Runs that stopped early, as `preset/label`.
    pub stopped: Vec<String>,
    /// The body.
    pub sections: Vec<Section>,
}

/// How many claims got each verdict, and how many sit near an edge of their band: the one
/// place the summary's counts are computed (the HTML, the Markdown, the log and
/// `tables/counts.csv` all print [`VerdictCounts::items`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct VerdictCounts {
    /// Confirmed.
    pub confirmed: usize,
    /// Contradicted.
    pub contradicted: usize,
    /// Fragile (signed mean and mean `|e|` disagree).
    pub fragile: usize,
    /// Fragile (ill-conditioned): resting on an ill-conditioned metric, or changing verdict
    /// inside the ensemble.
    pub ill_conditioned: usize,
    /// Not comparable.
    pub not_comparable: usize,
    /// Claims of any verdict within 10 % of an edge of their band (counted apart: each is also
    /// in its verdict's count).
    pub near_edge: usize,
}

impl VerdictCounts {
    /// Counts the verdicts of `claims`, and those near an edge.
    pub fn of<'a>(claims: impl IntoIterator<Item = &'a Claim>) -> Self {
        let mut n = Self::default();
        for c in claims {
            match c.verdict {
                Verdict::Confirmed => n.confirmed += 1,
                Verdict::Contradicted => n.contradicted += 1,
                Verdict::Fragile => n.fragile += 1,
                Verdict::IllConditioned => n.ill_conditioned += 1,
                Verdict::NotComparable => n.not_comparable += 1,
            }
            if c.margin.is_some_and(|m| m.near()) {
                n.near_edge += 1;
            }
        }
        n
    }

    /// The total (each claim once).
    pub fn total(&self) -> usize {
        self.confirmed
            + self.contradicted
            + self.fragile
            + self.ill_conditioned
            + self.not_comparable
    }

    /// Every count with its words, in the summary's order: the verdicts (which add up to the
    /// total), then the claims near an edge.
    pub fn items(&self) -> [(&'static str, usize); 6] {
        [
            (Verdict::Confirmed.word(), self.confirmed),
            (Verdict::Contradicted.word(), self.contradicted),
            (Verdict::Fragile.word(), self.fragile),
            (Verdict::IllConditioned.word(), self.ill_conditioned),
            (Verdict::NotComparable.word(), self.not_comparable),
            (NEAR_EDGE_WORDS, self.near_edge),
        ]
    }
}

/// How the summary names the claims near an edge of their band.
pub const NEAR_EDGE_WORDS: &str = "near the edge";

impl std::fmt::Display for VerdictCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [verdicts @ .., (near_words, near)] = self.items();
        let list: Vec<String> = verdicts.iter().map(|(w, n)| format!("{n} {w}")).collect();
        write!(f, "{} ({near} {near_words})", list.join(", "))
    }
}

impl Report {
    /// The verdicts of the claims judged under the default reading of the paper's reference
    /// (the summary's counts; the claims re-judged under the other reading are listed apart).
    pub fn verdict_counts(&self) -> VerdictCounts {
        VerdictCounts::of(
            self.claims
                .iter()
                .filter(|c| c.reading == PaperReading::default()),
        )
    }

    /// The verdicts of the claims judged under a reading other than the default.
    pub fn other_reading_counts(&self) -> VerdictCounts {
        VerdictCounts::of(
            self.claims
                .iter()
                .filter(|c| c.reading != PaperReading::default()),
        )
    }

    /// The summary's counts as a table (`tables/counts.csv`): one row per reading, one column
    /// per count of [`VerdictCounts::items`], then the total.
    pub fn counts_table(&self) -> TextTable {
        let mut header = vec!["Reading".to_string()];
        header.extend(VerdictCounts::default().items().map(|(w, _)| w.to_string()));
        header.push("total".into());
        let row = |reading: &str, n: VerdictCounts| {
            let mut r = vec![reading.to_string()];
            r.extend(n.items().map(|(_, k)| k.to_string()));
            r.push(n.total().to_string());
            r
        };
        let mut rows = vec![row(PaperReading::default().name(), self.verdict_counts())];
        let other = self.other_reading_counts();
        if other.total() > 0 {
            rows.push(row("other", other));
        }
        TextTable {
            id: "counts".into(),
            title: "The summary's counts".into(),
            note: "The verdicts add up to the total; near the edge counts claims of any verdict within 10 % of an edge of their band.".into(),
            header,
            rows,
        }
    }

    /// The settings line under the title.
    pub fn settings_line(&self) -> String {
        format!(
            "{} Simulated in {:.1} s wall time. Generated by `spacearm reproduce` {}.",
            self.settings,
            self.wall_time,
            env!("CARGO_PKG_VERSION")
        )
    }

    /// The claims as a table.
    pub fn claims_table(&self) -> TextTable {
        TextTable {
            id: "claims".into(),
            title: "Claims and verdicts".into(),
            note: format!(
                "A percentage is confirmed when ours has the paper's sign and lies within a factor \
                 of two of it; an ordering is confirmed when it holds on every coordinate (a \
                 difference under {} % is a tie, which does not confirm a strict ordering). A \
                 claim about the mean error is judged on the signed mean and on the mean of |e|; \
                 where the two disagree it is fragile (docs/SPEC.md §5). Reading: the reading of \
                 the paper's reference the runs used (docs/SPEC.md §2.3; `{}` is the default).",
                compare::TIE_PERCENT,
                PaperReading::default().name()
            ),
            header: vec![
                "Source".into(),
                "Reading".into(),
                "Claim".into(),
                "Paper".into(),
                "Ours".into(),
                "Verdict".into(),
                "Margin".into(),
                "Reason".into(),
            ],
            rows: self
                .claims
                .iter()
                .map(|c| {
                    vec![
                        c.source.clone(),
                        c.reading.name().to_string(),
                        c.statement.clone(),
                        c.paper.clone(),
                        c.ours.clone(),
                        c.verdict.word().to_string(),
                        c.margin.map_or("—".into(), |m| m.words()),
                        c.reason.clone(),
                    ]
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::Margin;

    /// Each verdict lands in its own count, and the total is their sum; near the edge is
    /// counted apart (inclusive: 10 % of the edge), whatever the verdict.
    #[test]
    fn verdicts_are_counted_one_by_one() {
        let claim = |verdict, margin: Option<(f64, f64)>| Claim {
            source: String::new(),
            statement: String::new(),
            paper: String::new(),
            ours: String::new(),
            verdict,
            reason: String::new(),
            reading: PaperReading::default(),
            rests_on: Vec::new(),
            margin: margin.map(|(value, edge)| Margin {
                value,
                edge,
                what: "ratio",
            }),
        };
        use Verdict::*;
        let v = [
            (Confirmed, Some((0.54, 0.5))),
            (Contradicted, Some((0.49, 0.5))),
            (Contradicted, Some((2.3, 2.0))),
            (Fragile, None),
            (Fragile, Some((0.56, 0.5))),
            (Fragile, None),
            (IllConditioned, Some((1.8, 2.0))),
            (IllConditioned, None),
            (IllConditioned, None),
            (IllConditioned, None),
            (IllConditioned, None),
            (NotComparable, None),
        ];
        let claims: Vec<Claim> = v.iter().map(|&(v, m)| claim(v, m)).collect();
        let n = VerdictCounts::of(&claims);
        assert_eq!(
            (
                n.confirmed,
                n.contradicted,
                n.fragile,
                n.ill_conditioned,
                n.not_comparable,
                n.near_edge
            ),
            (1, 2, 3, 5, 1, 3)
        );
        assert_eq!(n.total(), 12);
        assert_eq!(
            n.to_string(),
            "1 confirmed, 2 contradicted, 3 fragile, 5 fragile (ill-conditioned), 1 not \
             comparable (3 near the edge)"
        );
        assert_eq!(VerdictCounts::of(&[]).total(), 0);
        let report = Report {
            claims,
            ..Report::default()
        };
        let t = report.counts_table();
        assert_eq!(
            t.header,
            [
                "Reading",
                "confirmed",
                "contradicted",
                "fragile",
                "fragile (ill-conditioned)",
                "not comparable",
                "near the edge",
                "total"
            ]
        );
        assert_eq!(t.rows, [["literal", "1", "2", "3", "5", "1", "3", "12"]]);
    }
}
