//! Small value types shared by scenario sections: per-coordinate numbers, the checks of single
//! values, the serde helpers of `kind`-tagged tables, and how long a value a message echoes.

use crate::error::InputError;
use crate::numbers::{echo_list, echo_number};
use serde::{Deserialize, Serialize};
use spacearm_model::Vector;

/// For a variant without keys of a `kind`-tagged enum (`#[serde(tag = "kind")]`):
/// `#[serde(deserialize_with = "no_keys")]` refuses any key beside its `kind`, as
/// `deny_unknown_fields` does for the other variants (serde ignores unknown keys next to the tag
/// of a unit variant).
pub(crate) fn no_keys<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<(), D::Error> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct NoKeys {}
    NoKeys::deserialize(deserializer).map(drop)
}

/// `#[serde(with = "kind_or_table")]` on a field that holds a `kind`-tagged enum and may also
/// be written as its kind alone: `integrator = "dopri5"` reads as `integrator = { kind =
/// "dopri5" }`, and a value whose table holds nothing but its `kind` is written as that name
/// (`integrator = "rk4"`).
pub(crate) mod kind_or_table {
    use serde::de::{self, value::MapAccessDeserializer};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use std::marker::PhantomData;

    /// Writes the value, or its kind alone when that is all its table holds.
    pub fn serialize<T: Serialize, S: Serializer>(
        value: &T, serializer: S,
    ) -> Result<S::Ok, S::Error> {
        if let Ok(toml::Value::Table(table)) = toml::Value::try_from(value) {
            if let (1, Some(toml::Value::String(kind))) = (table.len(), table.get("kind")) {
                return serializer.serialize_str(kind);
            }
        }
        value.serialize(serializer)
    }

    /// Reads a kind name as the table `{ kind = name }`, and a table as it is.
    pub fn deserialize<'de, T: Deserialize<'de>, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<T, D::Error> {
        struct Visitor<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> de::Visitor<'de> for Visitor<T> {
            type Value = T;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a kind name or a table with `kind`")
            }
            fn visit_str<E: de::Error>(self, kind: &str) -> Result<T, E> {
                let table = std::iter::once(("kind", kind));
                T::deserialize(de::value::MapDeserializer::new(table))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
                T::deserialize(MapAccessDeserializer::new(map))
            }
        }
        deserializer.deserialize_any(Visitor(PhantomData))
    }
}

/// A per-coordinate quantity in a scenario file: one number for every coordinate, or a list
/// with exactly one entry per coordinate (base first).
///
/// In TOML: `q = 2.0` or `q = [1.5, 2.0, 2.5]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum NumberOrList {
    /// The same value for every coordinate.
    Number(f64),
    /// One value per coordinate, base first.
    List(Vec<f64>),
}

impl<'de> Deserialize<'de> for NumberOrList {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = NumberOrList;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a number or a list of numbers (one per coordinate, base first)")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<NumberOrList, E> {
                Ok(NumberOrList::Number(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<NumberOrList, E> {
                Ok(NumberOrList::Number(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<NumberOrList, E> {
                Ok(NumberOrList::Number(v as f64))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self, mut seq: A,
            ) -> Result<NumberOrList, A::Error> {
                let mut out = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    out.push(v);
                }
                Ok(NumberOrList::List(out))
            }
        }
        deserializer.deserialize_any(V)
    }
}

impl Default for NumberOrList {
    fn default() -> Self {
        NumberOrList::Number(0.0)
    }
}

impl From<f64> for NumberOrList {
    fn from(v: f64) -> Self {
        NumberOrList::Number(v)
    }
}

impl From<Vec<f64>> for NumberOrList {
    fn from(v: Vec<f64>) -> Self {
        NumberOrList::List(v)
    }
}

impl<const K: usize> From<[f64; K]> for NumberOrList {
    fn from(v: [f64; K]) -> Self {
        NumberOrList::List(v.to_vec())
    }
}

impl NumberOrList {
    /// Expands to exactly `n` values, checking the list length and that every entry satisfies
    /// `rule` (described by `expected` in the error). `path` names the key for errors.
    pub fn resolve(
        &self, n: usize, path: &str, expected: &str, rule: impl Fn(f64) -> bool,
    ) -> Result<Vec<f64>, InputError> {
        let values = match self {
            NumberOrList::Number(v) => vec![*v; n],
            NumberOrList::List(list) => {
                if list.len() != n {
                    return Err(InputError::invalid(
                        path,
                        echo_list(list),
                        format!(
                            "a single number or a list of {n} numbers (one per coordinate, base first)"
                        ),
                    ));
                }
                list.clone()
            }
        };
        for (i, &v) in values.iter().enumerate() {
            if !rule(v) {
                let at = match self {
                    NumberOrList::Number(_) => path.to_string(),
                    NumberOrList::List(_) => format!("{path}[{i}]"),
                };
                return Err(InputError::invalid(at, echo_number(v), expected));
            }
        }
        Ok(values)
    }
}

/// The most characters of a value that an error message echoes.
pub const MAX_ECHO: usize = 80;

/// `text` if it has at most [`MAX_ECHO`] characters, else its first characters and `… (N
/// values)` for a list written as `[a, b, …]` (N its entries) or `… (N characters)` otherwise.
pub fn shorten(text: &str) -> String {
    if text.chars().count() <= MAX_ECHO || text.contains(" values)]") {
        return text.to_string();
    }
    let head: String = text.chars().take(MAX_ECHO - 24).collect();
    let trimmed = text.trim();
    if trimmed.starts_with('[') && trimmed.ends_with(']') {
        // Cut at the last whole entry shown; count top-level entries.
        let cut = head.rfind(',').map_or(head.as_str(), |i| &head[..i]);
        let (mut depth, mut entries, mut in_string) = (0i32, 1usize, false);
        for c in trimmed.chars() {
            match c {
                '"' => in_string = !in_string,
                '[' | '{' if !in_string => depth += 1,
                ']' | '}' if !in_string => depth -= 1,
                ',' if !in_string && depth == 1 => entries += 1,
                _ => {}
            }
        }
        format!("{cut}, … ({entries} values)]")
    } else {
        format!("{head}… ({} characters)", text.chars().count())
    }
}

/// The widest source excerpt a syntax error shows, in characters.
pub const EXCERPT: usize = 120;

/// The longest line other than a source line that a message prints whole, in characters.
pub const LONG_LINE: usize = 8 * EXCERPT;

/// A message with every long line made short, the one rule for every message the library and
/// the `spacearm` command print: a quoted source line (`47 | text`, as a TOML error shows it)
/// cut to [`EXCERPT`] characters around the caret of the line after it (the caret moved to
/// match); any other line of more than [`LONG_LINE`] characters (a message quoting a long value
/// or path) cut to its start and its end, where the advice usually is, saying how long it was.
/// A megabyte-long line gives a message of a few hundred bytes; a message without long lines is
/// returned as it is.
pub fn shorten_lines(message: &str) -> String {
    let lines: Vec<&str> = message.lines().collect();
    if lines.iter().all(|l| l.chars().count() <= 2 * EXCERPT) {
        return message.to_string();
    }
    let mut out: Vec<String> = Vec::with_capacity(lines.len());
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let caret = lines.get(i + 1).filter(|l| l.trim_start().starts_with('|'));
        let source = line.split_once(" | ").filter(|(gutter, _)| {
            !gutter.trim().is_empty() && gutter.trim().chars().all(|c| c.is_ascii_digit())
        });
        match (source, caret) {
            (Some((gutter, text)), Some(caret)) if line.chars().count() > 2 * EXCERPT => {
                let skip = gutter.chars().count() + 3;
                let column = caret
                    .chars()
                    .position(|c| c == '^')
                    .map_or(0, |p| p.saturating_sub(skip));
                let start = column.saturating_sub(EXCERPT / 2);
                let window: String = text.chars().skip(start).take(EXCERPT).collect();
                let total = text.chars().count();
                let (before, after) = (
                    if start > 0 { "…" } else { "" },
                    if start + EXCERPT < total { "…" } else { "" },
                );
                out.push(format!(
                    "{gutter} | {before}{window}{after} ({total} characters)"
                ));
                let marks = caret
                    .chars()
                    .skip(skip + column)
                    .take_while(|&c| c == '^')
                    .count();
                out.push(format!(
                    "{} | {}{}",
                    " ".repeat(gutter.chars().count()),
                    " ".repeat(column - start + before.chars().count()),
                    "^".repeat(marks.clamp(1, EXCERPT))
                ));
                i += 2;
            }
            _ => {
                // A message line (its list of expected keys kept whole) is cut only when it
                // quotes a long value or path.
                let chars: Vec<char> = line.chars().collect();
                out.push(if chars.len() > LONG_LINE {
                    let head: String = chars[..LONG_LINE * 2 / 3].iter().collect();
                    let tail: String = chars[chars.len() - LONG_LINE / 3..].iter().collect();
                    format!("{head} … {tail} ({} characters)", chars.len())
                } else {
                    line.to_string()
                });
                i += 1;
            }
        }
    }
    let mut shortened = out.join("\n");
    if message.ends_with('\n') {
        shortened.push('\n');
    }
    shortened
}

/// Checks that `v` is finite, else an error at `path`.
pub(crate) fn finite(v: f64, path: &str) -> Result<f64, InputError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(InputError::invalid(path, echo_number(v), "a finite number"))
    }
}

/// Checks that `v` is finite and strictly positive.
pub(crate) fn positive(v: f64, path: &str, unit: &str) -> Result<f64, InputError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(InputError::invalid(
            path,
            echo_number(v),
            format!("a positive finite number{unit}"),
        ))
    }
}

/// Copies a slice of exactly `N` values into a vector.
pub(crate) fn to_vector<const N: usize>(values: &[f64]) -> Vector<N> {
    debug_assert_eq!(values.len(), N);
    let mut v = Vector::<N>::zeros();
    for (slot, &x) in v.iter_mut().zip(values) {
        *slot = x;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_lines_keep_their_start_and_end_and_short_messages_are_unchanged() {
        let short = "sim.dt = 0: expected a positive finite number (s)\n";
        assert_eq!(shorten_lines(short), short);
        // A long path in a message (the command's --out, say): its start and its end, where
        // the advice is, and the length; the trailing newline kept.
        let long = format!(
            "--out: refusing to create /{}: give a shorter path\n",
            "d".repeat(5000)
        );
        let cut = shorten_lines(&long);
        assert!(cut.len() < LONG_LINE + 100, "{}", cut.len());
        assert!(cut.starts_with("--out: refusing to create /ddd"), "{cut}");
        assert!(
            cut.ends_with(": give a shorter path (5048 characters)\n"),
            "{cut}"
        );
        // A line of exactly the limit is kept whole.
        let at = "x".repeat(LONG_LINE);
        assert_eq!(
            shorten_lines(&format!("{at}\n{}", "y".repeat(300)))
                .lines()
                .next(),
            Some(at.as_str())
        );
    }

    fn parse(text: &str) -> Result<NumberOrList, toml::de::Error> {
        #[derive(Deserialize)]
        struct Doc {
            v: NumberOrList,
        }
        toml::from_str::<Doc>(&format!("v = {text}")).map(|d| d.v)
    }

    /// The error reading `text` as a `T`.
    fn refusal<T: serde::de::DeserializeOwned + std::fmt::Debug>(text: &str) -> String {
        toml::from_str::<T>(text).unwrap_err().to_string()
    }

    #[test]
    fn a_kind_without_keys_refuses_keys_beside_it_as_the_others_do() {
        use crate::disturbance::DisturbanceTerm;
        use crate::hardware::{ActuatorFault, Velocity};
        use crate::scenario::NominalSpec;
        assert_eq!(
            toml::from_str::<DisturbanceTerm>("kind = \"paper\"").unwrap(),
            DisturbanceTerm::Paper
        );
        assert_eq!(
            toml::from_str::<NominalSpec>("kind = \"exact\"").unwrap(),
            NominalSpec::Exact
        );
        assert_eq!(
            toml::from_str::<Velocity>("kind = \"measured\"").unwrap(),
            Velocity::Measured
        );
        for (unit, text) in [
            (
                "paper",
                refusal::<DisturbanceTerm>("kind = \"paper\"\nstd = 1"),
            ),
            ("exact", refusal::<NominalSpec>("kind = \"exact\"\nstd = 1")),
            (
                "measured",
                refusal::<Velocity>("kind = \"measured\"\nstd = 1"),
            ),
        ] {
            assert!(
                text.contains("unknown field `std`, there are no fields"),
                "{unit}: {text}"
            );
        }
        // A variant with keys: the same words, with the keys it has.
        let e = refusal::<ActuatorFault>("kind = \"stuck\"\ncoordinate = 0\ntime = 1\nstd = 1");
        assert!(
            e.contains("unknown field `std`, expected `coordinate` or `time`"),
            "{e}"
        );
        let e = refusal::<ActuatorFault>("kind = \"melted\"\ncoordinate = 0\ntime = 1");
        assert!(
            e.contains("unknown variant `melted`, expected one of `loss`, `bias`, `stuck`"),
            "{e}"
        );
        // Written as before: the tag, then the variant's own keys.
        let fault = ActuatorFault::Loss {
            coordinate: 1,
            time: 5.0,
            factor: 0.5,
        };
        assert_eq!(
            toml::to_string(&fault).unwrap(),
            "kind = \"loss\"\ncoordinate = 1\ntime = 5.0\nfactor = 0.5\n"
        );
        assert_eq!(
            toml::to_string(&DisturbanceTerm::Paper).unwrap(),
            "kind = \"paper\"\n"
        );
    }

    #[test]
    fn a_kind_may_stand_for_its_table_and_a_bare_table_is_written_as_its_kind() {
        use crate::integrator::{DopriSettings, Integrator};
        #[derive(Debug, PartialEq, Serialize, Deserialize)]
        struct Sim {
            #[serde(with = "kind_or_table")]
            integrator: Integrator,
        }
        let read = |text: &str| toml::from_str::<Sim>(text).map(|s| s.integrator);
        let dopri = Integrator::Dopri5(DopriSettings::default());
        assert_eq!(read("integrator = \"rk4\"").unwrap(), Integrator::Rk4);
        assert_eq!(
            read("integrator = { kind = \"rk4\" }").unwrap(),
            Integrator::Rk4
        );
        assert_eq!(read("integrator = \"dopri5\"").unwrap(), dopri);
        assert_eq!(read("integrator = { kind = \"dopri5\" }").unwrap(), dopri);
        let tight = Integrator::Dopri5(DopriSettings {
            rtol: 1e-9,
            ..DopriSettings::default()
        });
        assert_eq!(
            read("integrator = { kind = \"dopri5\", rtol = 1e-9 }").unwrap(),
            tight
        );
        for (text, words) in [
            (
                "integrator = \"euler\"",
                "unknown variant `euler`, expected `rk4` or `dopri5`",
            ),
            (
                "integrator = { kind = \"rk4\", rtol = 1 }",
                "unknown field `rtol`, there are no fields",
            ),
            (
                "integrator = { kind = \"dopri5\", rtl = 1 }",
                "unknown field `rtl`",
            ),
            (
                "integrator = 4",
                "expected a kind name or a table with `kind`",
            ),
        ] {
            let e = read(text).unwrap_err().to_string();
            assert!(e.contains(words), "{text}: {e}");
        }
        let write = |integrator| toml::to_string(&Sim { integrator }).unwrap();
        assert_eq!(write(Integrator::Rk4), "integrator = \"rk4\"\n");
        let text = write(tight);
        // The table, tag first (as a table of its own in TOML).
        assert!(text.contains("kind = \"dopri5\"\nrtol = "), "{text}");
        assert_eq!(read(&text).unwrap(), tight);
    }

    #[test]
    fn a_number_or_a_list_reads_integers_as_numbers() {
        assert_eq!(parse("2.5").unwrap(), NumberOrList::Number(2.5));
        assert_eq!(parse("-3").unwrap(), NumberOrList::Number(-3.0));
        // JSON hands a non-negative integer over as a u64 and a negative one as an i64.
        let json = |text: &str| serde_json::from_str::<NumberOrList>(text).unwrap();
        assert_eq!(json("4"), NumberOrList::Number(4.0));
        assert_eq!(json("-4"), NumberOrList::Number(-4.0));
        assert_eq!(
            parse("[1, 2.5]").unwrap(),
            NumberOrList::List(vec![1.0, 2.5])
        );
        assert_eq!(parse("[]").unwrap(), NumberOrList::List(vec![]));
        assert!(parse("\"fast\"").is_err());
        assert!(parse("[1, \"a\"]").is_err());
        assert_eq!(NumberOrList::default(), NumberOrList::Number(0.0));
        assert_eq!(NumberOrList::from(1.5), NumberOrList::Number(1.5));
        assert_eq!(NumberOrList::from(vec![1.0]), NumberOrList::List(vec![1.0]));
        assert_eq!(
            NumberOrList::from([1.0, 2.0]),
            NumberOrList::List(vec![1.0, 2.0])
        );
    }

    #[test]
    fn resolving_broadcasts_a_number_and_checks_a_lists_length_and_entries() {
        let positive = |v: f64| v > 0.0;
        let rule = "a positive number";
        assert_eq!(
            NumberOrList::Number(2.0).resolve(3, "k", rule, positive),
            Ok(vec![2.0; 3])
        );
        assert_eq!(
            NumberOrList::List(vec![1.0, 2.0]).resolve(2, "k", rule, positive),
            Ok(vec![1.0, 2.0])
        );
        let err = NumberOrList::List(vec![1.0, 2.0]).resolve(3, "gains.k", rule, positive);
        assert_eq!(
            err.unwrap_err(),
            InputError::invalid(
                "gains.k",
                "[1, 2]",
                "a single number or a list of 3 numbers (one per coordinate, base first)"
            )
        );
        let err = NumberOrList::List(vec![1.0, -2.0, 3.0]).resolve(3, "gains.k", rule, positive);
        assert_eq!(
            err.unwrap_err(),
            InputError::invalid("gains.k[1]", "-2", rule)
        );
        let err = NumberOrList::Number(f64::NAN).resolve(3, "gains.k", rule, positive);
        assert_eq!(
            err.unwrap_err(),
            InputError::invalid("gains.k", "nan", rule)
        );
    }

    #[test]
    fn long_values_are_shortened() {
        let short = "x".repeat(MAX_ECHO);
        assert_eq!(shorten(&short), short);
        let long = "y".repeat(MAX_ECHO + 1);
        assert_eq!(
            shorten(&long),
            format!("{}… (81 characters)", "y".repeat(MAX_ECHO - 24))
        );
        // A list is cut after its last whole entry shown, and its top-level entries counted
        // (not the commas inside nested lists or strings).
        let entries: Vec<String> = (0..30).map(|i| format!("[{i}, \"a,b\"]")).collect();
        let list = format!("[{}]", entries.join(", "));
        let shortened = shorten(&list);
        assert!(shortened.ends_with(", … (30 values)]"), "{shortened}");
        assert!(shortened.chars().count() <= MAX_ECHO, "{shortened}");
        assert_eq!(shorten(&shortened), shortened, "already shortened");
        // Text that only starts like a list is cut by characters.
        let open = format!("[{}", "y".repeat(MAX_ECHO + 20));
        assert_eq!(
            shorten(&open),
            format!("[{}… (101 characters)", "y".repeat(MAX_ECHO - 25))
        );
        // Commas and brackets inside top-level strings are not entries or nesting.
        let strings: Vec<&str> = (0..30)
            .map(|i| if i % 2 == 0 { "\"a, [b\"" } else { "\"c], d\"" })
            .collect();
        let shortened = shorten(&format!("[{}]", strings.join(", ")));
        assert!(shortened.ends_with(", … (30 values)]"), "{shortened}");
    }

    #[test]
    fn finite_and_positive_checks_name_their_key() {
        assert_eq!(finite(-1.0, "a"), Ok(-1.0));
        assert_eq!(
            finite(f64::INFINITY, "a"),
            Err(InputError::invalid("a", "inf", "a finite number"))
        );
        assert_eq!(positive(2.0, "b", " (s)"), Ok(2.0));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = positive(bad, "b", " (s)").unwrap_err();
            assert_eq!(
                (err.path.as_str(), err.expected().unwrap()),
                ("b", "a positive finite number (s)")
            );
        }
        assert_eq!(
            to_vector::<3>(&[1.0, 2.0, 3.0]),
            Vector::<3>::new(1.0, 2.0, 3.0)
        );
    }
}
