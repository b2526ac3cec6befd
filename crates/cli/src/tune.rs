//! `spacearm tune`: loads a tune file, keeps its journal, runs the tuner and writes its files.

use std::io::Write;
use std::time::Instant;

use anyhow::{Context, Result};
use spacearm_sim::numbers::format_number;
use spacearm_sim::sweep::{Journal, read_rows};
use spacearm_sim::tune::{TuneError, Tuner, write_tune};

use crate::args::TuneArgs;
use crate::commands::{check_out, journal_error};
use crate::error::{EXIT_FAILURE, InputError};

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
    let journal_path = Journal::path_for(&out_dir).ok_or_else(|| {
        InputError::new(format!(
            "--out {}: expected a folder name (the journal goes beside it)",
            out_dir.display()
        ))
    })?;
    if args.fresh && journal_path.exists() {
        std::fs::remove_file(&journal_path)
            .with_context(|| format!("removing {}", journal_path.display()))?;
    }
    let header = tuner.header();
    let (journal, done) = if journal_path.exists() {
        if !args.resume {
            let held = read_rows(&journal_path).map_or_else(
                |e| format!("is left from a tune into it (unreadable: {e})"),
                |r| {
                    format!(
                        "holds {} finished run(s) of an interrupted tune",
                        r.rows.len()
                    )
                },
            );
            return Err(InputError::new(format!(
                "{}: the journal beside {} {held}: rerun with --resume to finish that tune, or \
                 with --fresh to discard the journal and start over",
                journal_path.display(),
                out_dir.display()
            ))
            .into());
        }
        Journal::resume(&journal_path, &header, &[]).map_err(|e| {
            journal_error(e).context(format!(
                "{} is not the journal of this tune file as it is now",
                journal_path.display()
            ))
        })?
    } else {
        let journal = Journal::create(&journal_path, &header)
            .with_context(|| format!("starting the journal {}", journal_path.display()))?;
        (journal, Vec::new())
    };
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
