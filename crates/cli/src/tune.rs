//! `spacearm tune`: loads a tune file, keeps its journal, runs the tuner and writes its files.

use std::io::Write;
use std::time::Instant;

use anyhow::{Context, Result};
use spacearm_sim::numbers::format_number;
use spacearm_sim::sweep::Journal;
use spacearm_sim::tune::{TuneError, Tuner, write_tune};

use crate::args::TuneArgs;
use crate::commands::{JournalUse, check_out, journal_error, open_journal};
use crate::error::EXIT_FAILURE;

fn tune_error(e: TuneError) -> anyhow::Error {
    match e {
        TuneError::Input(e) => e.into(),
        TuneError::Journal(e) => journal_error(e),
        other => other.into(),
    }
}

/// `spacearm tune`.
pub fn tune(args: &TuneArgs, out: &mut impl Write) -> Result<u8> {
    let start = Instant::now();
    let tuner = Tuner::load(&args.file)?;
    let out_dir = check_out(&args.out, &[&args.file])?;
    let header = tuner.header();
    let (journal, done) = open_journal(
        &out_dir,
        &header,
        JournalUse {
            what: "tune",
            resume: args.resume,
            fresh: args.fresh,
        },
        |path, header| {
            Journal::resume(path, header, &[]).map_err(|e| {
                journal_error(e).context(format!(
                    "{} is not the journal of this tune file as it is now",
                    path.display()
                ))
            })
        },
    )?;
    let spec = tuner.spec();
    if !args.quiet {
        writeln!(
            out,
            "tuning `{}`: {} key(s), {} of {} run(s) per evaluation, {} evaluations ({}){}",
            tuner.label(),
            tuner.dimensions().len(),
            spec.statistic,
            tuner.draws_per_evaluation(),
            spec.budget,
            spec.optimiser.name(),
            if done.is_empty() {
                String::new()
            } else {
                format!("; resuming with {} run(s) from the journal", done.len())
            }
        )?;
        out.flush()?;
    }
    let quiet = args.quiet;
    let progress = |seen: usize, budget: usize, best: f64| {
        if !quiet {
            println!(
                "  {seen}/{budget} evaluations, best {}, {:.1} s",
                format_number(best),
                start.elapsed().as_secs_f64()
            );
        }
    };
    let result = tuner
        .run(args.jobs, Some(&journal), done, &progress)
        .map_err(tune_error)?;
    let no_plots = args.no_plots;
    write_tune(&result, &out_dir, |dir| {
        if no_plots {
            return Ok(());
        }
        spacearm_report::tune_figures::write_tune_figures(&result, tuner.dimensions(), dir)
    })
    .with_context(|| format!("writing the tune's files to {}", out_dir.display()))?;
    journal
        .remove()
        .context("the output is complete, but its journal could not be removed")?;
    if !args.quiet {
        write!(out, "{}", result.summary_md())?;
        writeln!(
            out,
            "{} evaluations in {:.1} s; files in {}/ (evaluations.csv, evaluations.parquet, \
             best.toml, validation.csv, summary.md{})",
            result.evaluations.len(),
            start.elapsed().as_secs_f64(),
            out_dir.display(),
            if args.no_plots { "" } else { ", figures/" }
        )?;
    }
    if result.best.is_none() {
        eprintln!(
            "spacearm: every evaluation failed ({}); the files were written all the same",
            result.evaluations.len()
        );
        return Ok(EXIT_FAILURE);
    }
    Ok(0)
}
