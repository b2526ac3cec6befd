#!/usr/bin/env python3
"""The ledger of a long mutation run: which of a crate's mutants each pass has tested, and how.

A whole-crate run of spacearm-sim takes longer than one working session, and cargo-mutants'
own results live in scratch folders (mutants.out/) that do not survive one. The ledger is a
committed text file with one line per mutant (cargo-mutants' name), so a run can be split over
sessions and clones and still add up to one run over the same source:

    name <TAB> pass 1 <TAB> pass 2 <TAB> why it is acceptable (survivors only)

Pass 1 is the crate's integration tests (`--cargo-arg=--test=*`), pass 2 its unit tests
(`--cargo-arg=--lib`) on what pass 1 missed; a mutant is caught if either pass catches it, as
in `scripts/mutants.sh --two-pass`. Outcomes: `-` (not tested yet), caught, missed, unviable,
timeout, and `seen` (pass 1 only): tested by a run whose per-mutant lists were lost, known only
to be caught or unviable (its survivors were kept by name). The caught share the summary prints
leaves `seen` out, so it is a lower bound. The names hold line numbers: the ledger is only valid
for the source it was listed from (`init` records the list's SHA-256; `check` compares it with
a fresh `--list`).

    mutants-ledger.py init LEDGER LIST          start a ledger from `cargo mutants --list`
    mutants-ledger.py check LEDGER LIST         is LIST (a fresh --list) the ledger's?
    mutants-ledger.py merge LEDGER 1|2 OUTCOMES...   record outcomes.json files of one pass
    mutants-ledger.py seed LEDGER DIR           DIR/mutants.out/caught.txt: what pass 1 has
                                                tested, for `--iterate` to skip
    mutants-ledger.py pending LEDGER [FILE...]  names pass 2 has still to test (pass 1 missed)
    mutants-ledger.py untested LEDGER           per file, mutants pass 1 has still to test
    mutants-ledger.py summary LEDGER            counts, per file and in all, and the survivors
    mutants-ledger.py set LEDGER NAME P1 P2 [WHY]   record one mutant by hand (a result read
                                                from a run's log; a survivor's reason)
"""

import collections
import hashlib
import json
import sys
from pathlib import Path

OUTCOMES = {"-", "caught", "missed", "unviable", "timeout", "seen"}
# cargo-mutants' outcome summaries, as outcomes.json spells them.
SUMMARIES = {
    "CaughtMutant": "caught",
    "MissedMutant": "missed",
    "Unviable": "unviable",
    "Timeout": "timeout",
}


def fail(message):
    print(f"mutants-ledger: {message}", file=sys.stderr)
    sys.exit(2)


def list_digest(names):
    return hashlib.sha256("".join(n + "\n" for n in names).encode()).hexdigest()


def read_list(path):
    names = [line.rstrip("\n") for line in Path(path).read_text().splitlines() if line.strip()]
    if len(set(names)) != len(names):
        fail(f"{path}: a mutant name appears twice")
    return names


class Ledger:
    def __init__(self, path):
        self.path = Path(path)
        self.header = []
        self.rows = collections.OrderedDict()
        for number, line in enumerate(self.path.read_text().splitlines(), 1):
            if line.startswith("#"):
                self.header.append(line)
                continue
            fields = line.split("\t")
            if len(fields) != 4 or fields[1] not in OUTCOMES or fields[2] not in OUTCOMES:
                fail(f"{path}:{number}: expected name, pass 1, pass 2 and a note, tab-separated")
            self.rows[fields[0]] = fields[1:]
        digests = [h.split(":", 1)[1].strip() for h in self.header if h.startswith("# list sha256:")]
        if len(digests) != 1:
            fail(f"{path}: no '# list sha256:' line")
        self.digest = digests[0]

    def write(self):
        text = "\n".join(self.header) + "\n"
        text += "".join("\t".join([n, *f]) + "\n" for n, f in self.rows.items())
        staged = self.path.with_suffix(self.path.suffix + ".tmp")
        staged.write_text(text)
        staged.replace(self.path)


def file_of(name):
    return name.split(":", 1)[0]


def final(pass1, pass2):
    """The mutant's outcome over both passes."""
    if pass1 in ("caught", "unviable", "seen"):
        return pass1
    if pass1 == "-":
        return "untested"
    if pass2 == "caught":
        return "caught"
    if pass2 == "-":
        return "pending"
    return pass2  # missed or timeout by both


def init(ledger_path, list_path):
    names = read_list(list_path)
    path = Path(ledger_path)
    if path.exists():
        fail(f"{path} exists: it would be overwritten")
    header = [
        "# spacearm mutation ledger (scripts/mutants-ledger.py): name, pass 1 (integration",
        "# tests), pass 2 (unit tests, on what pass 1 missed), why a survivor is acceptable.",
        f"# list sha256: {list_digest(names)}",
    ]
    path.write_text("\n".join(header) + "\n" + "".join(f"{n}\t-\t-\t\n" for n in names))
    print(f"{path}: {len(names)} mutants, none tested")


def check(ledger_path, list_path):
    ledger = Ledger(ledger_path)
    names = read_list(list_path)
    if list_digest(names) != ledger.digest:
        missing = set(names) - set(ledger.rows)
        gone = set(ledger.rows) - set(names)
        fail(
            f"{list_path} is not the list {ledger_path} was made from "
            f"({len(missing)} names new, {len(gone)} gone): the source changed"
        )
    print(f"{list_path}: the ledger's list ({len(names)} mutants)")


def merge(ledger_path, which, outcome_paths):
    if which not in ("1", "2"):
        fail(f"pass: expected 1 or 2, got {which!r}")
    column = int(which) - 1
    ledger = Ledger(ledger_path)
    counts = collections.Counter()
    for outcome_path in outcome_paths:
        try:
            outcomes = json.loads(Path(outcome_path).read_text())["outcomes"]
        except (OSError, ValueError, KeyError) as e:
            fail(f"{outcome_path}: not a cargo-mutants outcomes.json ({e})")
        for entry in outcomes:
            scenario = entry.get("scenario")
            if not isinstance(scenario, dict) or "Mutant" not in scenario:
                continue  # the baseline
            name = scenario["Mutant"]["name"]
            summary = SUMMARIES.get(entry.get("summary"))
            if summary is None:
                continue  # not finished (stopped part way) or a failure to run
            if name not in ledger.rows:
                fail(f"{outcome_path}: {name!r} is not in the ledger: another source?")
            fields = ledger.rows[name]
            old = fields[column]
            # Tests are only ever added during a run: a catch stands, and a later catch
            # replaces an earlier miss.
            if old in ("caught", "seen") or (old == "unviable" and summary != "unviable"):
                if summary != old:
                    counts[f"kept {old} over {summary}"] += 1
                continue
            if column == 1 and fields[0] not in ("missed", "timeout"):
                fail(f"{name!r}: a pass-2 outcome for a mutant pass 1 did not miss")
            fields[column] = summary
            counts[summary] += 1
    ledger.write()
    print(f"{ledger_path}: pass {which}: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))


def seed(ledger_path, directory):
    ledger = Ledger(ledger_path)
    out = Path(directory) / "mutants.out"
    out.mkdir(parents=True, exist_ok=True)
    seen = [n for n, f in ledger.rows.items() if f[0] != "-"]
    (out / "caught.txt").write_text("".join(n + "\n" for n in seen))
    print(f"{out}/caught.txt: {len(seen)} mutants pass 1 has tested")


def pending(ledger_path, files):
    ledger = Ledger(ledger_path)
    for name, (p1, p2, _) in ledger.rows.items():
        if final(p1, p2) == "pending" and (not files or file_of(name) in files):
            print(name)


def untested(ledger_path):
    ledger = Ledger(ledger_path)
    left = collections.Counter(file_of(n) for n, f in ledger.rows.items() if f[0] == "-")
    for file, count in sorted(left.items(), key=lambda kv: -kv[1]):
        print(f"{count:5} {file}")


def summary(ledger_path):
    ledger = Ledger(ledger_path)
    per_file = collections.defaultdict(collections.Counter)
    for name, (p1, p2, _) in ledger.rows.items():
        per_file[file_of(name)][final(p1, p2)] += 1
    kinds = ["caught", "unviable", "seen", "missed", "timeout", "pending", "untested"]
    print(f"{'file':44} {'all':>5} " + " ".join(f"{k:>8}" for k in kinds))
    total = collections.Counter()
    for file in sorted(per_file):
        c = per_file[file]
        total.update(c)
        print(f"{file:44} {sum(c.values()):5} " + " ".join(f"{c[k]:8}" for k in kinds))
    print(f"{'all':44} {sum(total.values()):5} " + " ".join(f"{total[k]:8}" for k in kinds))
    viable = total["caught"] + total["missed"] + total["timeout"]
    if viable:
        print(
            f"of {viable} viable mutants tested to the end: {total['caught']} caught "
            f"({100 * total['caught'] / viable:.1f} %; {total['seen']} more caught or unviable)"
        )
    for name, (p1, p2, why) in ledger.rows.items():
        if final(p1, p2) in ("missed", "timeout"):
            print(f"survivor: {name}" + (f"  [{why}]" if why else "  [no reason recorded]"))


def set_row(ledger_path, name, p1, p2, why=""):
    ledger = Ledger(ledger_path)
    if name not in ledger.rows:
        fail(f"{name!r} is not in the ledger")
    for label, value in (("pass 1", p1), ("pass 2", p2)):
        if value not in OUTCOMES or (label == "pass 2" and value == "seen"):
            fail(f"{label}: expected one of {sorted(OUTCOMES)}, got {value!r}")
    if p2 != "-" and p1 not in ("missed", "timeout"):
        fail(f"pass 2: only a mutant pass 1 missed has one, got pass 1 {p1!r}")
    if "\t" in why or "\n" in why:
        fail("why: expected one line without tabs")
    ledger.rows[name] = [p1, p2, why]
    ledger.write()


def main(argv):
    commands = {
        "init": (init, 2),
        "check": (check, 2),
        "seed": (seed, 2),
        "untested": (untested, 1),
        "summary": (summary, 1),
    }
    if len(argv) >= 2 and argv[0] in commands and len(argv) - 1 == commands[argv[0]][1]:
        commands[argv[0]][0](*argv[1:])
    elif len(argv) >= 4 and argv[0] == "merge":
        merge(argv[1], argv[2], argv[3:])
    elif argv[:1] == ["set"] and len(argv) in (5, 6):
        set_row(*argv[1:])
    elif len(argv) >= 2 and argv[0] == "pending":
        pending(argv[1], set(argv[2:]))
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main(sys.argv[1:])
