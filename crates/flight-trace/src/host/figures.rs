//! The firmware's figures: what it prints under QEMU and the image's section sizes.

use std::collections::BTreeMap;
use std::string::String;

use anyhow::{Context, Result, anyhow};

/// The line the firmware prints after a replay starts with this word, followed by `key=value`
/// pairs.
pub const FIGURES_TAG: &str = "figures";

/// What the firmware measured during one replay (SysTick ticks under `qemu-system-arm -icount
/// shift=0`, where one instruction takes 1 ns of virtual time and SysTick counts the 25 MHz
/// system clock: 40 instructions per tick, checked by the calibration loop).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    /// Updates replayed.
    pub samples: u64,
    /// Stack high-water mark of the whole program (bytes below the initial stack pointer that
    /// the program wrote: cortex-m-rt painted the stack before `main`): the deeper of start-up and
    /// the replay loop.
    pub stack_bytes: u64,
    /// Start-up's high-water mark: building the controller (and the model) before the loop.
    pub startup_stack_bytes: u64,
    /// The replay loop's high-water mark below its stack pointer (the controller's update and
    /// what it calls), measured after painting the free stack again.
    pub update_stack_bytes: u64,
    /// Ticks over all updates.
    pub ticks: u64,
    /// Fewest ticks of one update.
    pub ticks_min: u64,
    /// Most ticks of one update.
    pub ticks_max: u64,
    /// Ticks of an empty measurement (subtracted from each update).
    pub overhead_ticks: u64,
    /// Instructions the calibration loop executes.
    pub calibration_instructions: u64,
    /// Ticks it took.
    pub calibration_ticks: u64,
}

impl Measured {
    /// Parses the firmware's figures line out of its output.
    pub fn parse(output: &str) -> Result<Self> {
        let line = output
            .lines()
            .find(|l| l.split_whitespace().next() == Some(FIGURES_TAG))
            .ok_or_else(|| anyhow!("no `{FIGURES_TAG} ...` line in the firmware's output"))?;
        let pairs: BTreeMap<&str, &str> = line
            .split_whitespace()
            .skip(1)
            .filter_map(|kv| kv.split_once('='))
            .collect();
        let get = |key: &str| -> Result<u64> {
            pairs
                .get(key)
                .ok_or_else(|| anyhow!("no {key}= in {line:?}"))?
                .parse()
                .with_context(|| std::format!("{key}= in {line:?}"))
        };
        Ok(Self {
            samples: get("samples")?,
            stack_bytes: get("stack_bytes")?,
            startup_stack_bytes: get("startup_stack_bytes")?,
            update_stack_bytes: get("update_stack_bytes")?,
            ticks: get("ticks")?,
            ticks_min: get("ticks_min")?,
            ticks_max: get("ticks_max")?,
            overhead_ticks: get("overhead_ticks")?,
            calibration_instructions: get("calibration_instructions")?,
            calibration_ticks: get("calibration_ticks")?,
        })
    }

    /// Instructions per SysTick tick, from the calibration loop.
    pub fn instructions_per_tick(&self) -> f64 {
        self.calibration_instructions as f64 / self.calibration_ticks as f64
    }

    /// Mean instructions per update.
    pub fn mean_instructions(&self) -> f64 {
        let net = self.ticks as f64 - (self.samples * self.overhead_ticks) as f64;
        net / self.samples as f64 * self.instructions_per_tick()
    }

    /// Fewest and most instructions of one update (to one tick).
    pub fn instruction_range(&self) -> (f64, f64) {
        let per = self.instructions_per_tick();
        let net = |t: u64| t.saturating_sub(self.overhead_ticks) as f64 * per;
        (net(self.ticks_min), net(self.ticks_max))
    }
}

/// Section sizes of an image as `llvm-size` prints them (Berkeley format: `text` is code and
/// read-only data, `data` initialised statics, `bss` zeroed statics; bytes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sizes {
    /// Code and read-only data (bytes).
    pub text: u64,
    /// Initialised statics: in flash and copied to RAM (bytes).
    pub data: u64,
    /// Zeroed statics (bytes).
    pub bss: u64,
}

impl Sizes {
    /// Parses `llvm-size` output (the first line after the heading).
    pub fn parse(output: &str) -> Result<Self> {
        let line = output
            .lines()
            .find(|l| {
                l.split_whitespace()
                    .next()
                    .is_some_and(|w| w.parse::<u64>().is_ok())
            })
            .ok_or_else(|| anyhow!("no size line in {output:?}"))?;
        let mut words = line.split_whitespace().map(str::parse::<u64>);
        let mut next = || -> Result<u64> {
            Ok(words
                .next()
                .ok_or_else(|| anyhow!("short line {line:?}"))??)
        };
        Ok(Self {
            text: next()?,
            data: next()?,
            bss: next()?,
        })
    }

    /// Flash: code, read-only data and the initial values of `data` (bytes).
    pub fn flash(&self) -> u64 {
        self.text + self.data
    }

    /// Static RAM: `data` and `bss` (bytes; the stack comes on top).
    pub fn ram(&self) -> u64 {
        self.data + self.bss
    }
}

/// `n` with thousands separators, for tables.
pub fn grouped(n: u64) -> String {
    let digits = std::format!("{n}");
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_firmware_line_and_llvm_size() {
        let out = "replaying case3-nftsmc\nfigures name=case3-nftsmc samples=4 stack_bytes=2048 \
                   startup_stack_bytes=2048 update_stack_bytes=1500 ticks=400 ticks_min=90 ticks_max=120 overhead_ticks=1 \
                   calibration_instructions=200000 calibration_ticks=5000\n";
        let m = Measured::parse(out).unwrap();
        assert_eq!(m.instructions_per_tick(), 40.0);
        assert_eq!(m.mean_instructions(), (400.0 - 4.0) / 4.0 * 40.0);
        assert_eq!(m.instruction_range(), (89.0 * 40.0, 119.0 * 40.0));
        assert!(Measured::parse("figures samples=1").is_err());

        let size = "   text\t   data\t    bss\t    dec\t    hex\tfilename\n  30720\t      0\t   9000\t  39720\t   9b28\tcase3\n";
        let s = Sizes::parse(size).unwrap();
        assert_eq!((s.flash(), s.ram()), (30720, 9000));
        assert_eq!(grouped(1234567), "1,234,567");
        assert_eq!(grouped(999), "999");
    }
}
