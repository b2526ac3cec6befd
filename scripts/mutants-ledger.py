#!/usr/bin/env python3
"""The ledger of a long mutation run: which of a crate's mutants its tests have caught.

A whole-crate run of spacearm-sim takes many hours, and cargo-mutants keeps its results in
scratch folders (mutants.out/). The ledger is a committed text file with one line per mutant
(cargo-mutants' name), so a run can be stopped, resumed and split over clones and still add up
to one run over the same source:

    name <TAB> integration tests <TAB> unit tests <TAB> why it is acceptable (survivors only)

Each mutant is tested against the crate's integration tests (`--cargo-arg=--test=*`) and its
unit tests (`--cargo-arg=--lib`), one build each, and against the second kind only if the first
missed it: it is caught if either catches it, as in one run of all the tests. Which kind goes
first is the runner's choice, file by file (the one that catches most, first). Outcomes: `-`
(not tested yet), caught, missed, unviable, timeout, and `seen` (integration column only):
tested by a run that kept no per-mutant outcome, known only to be caught or unviable (that
run's survivors were kept by name). The caught share the summary prints leaves `seen` out, so
it is a lower bound. The names hold line numbers: a ledger is only valid for the source it was
listed from (`init` records the list's SHA-256, `check` compares a fresh `--list` with it);
after a change to some files, `rebase` starts those files again and keeps the others' rows.

    mutants-ledger.py init LEDGER LIST             start a ledger from `cargo mutants --list`
    mutants-ledger.py check LEDGER LIST            is LIST (a fresh --list) the ledger's?
    mutants-ledger.py rebase LEDGER LIST FILE...   the source changed in FILE...: take LIST,
                                                   untested in FILE..., as before elsewhere
    mutants-ledger.py merge LEDGER KIND OUTCOMES... record outcomes.json files of runs against
                                                   KIND (integration or unit) tests
    mutants-ledger.py seed LEDGER KIND DIR         DIR/mutants.out/caught.txt: what a KIND run
                                                   need not test, for `--iterate` to skip
    mutants-ledger.py pending LEDGER KIND [FILE...] what the other kind missed and KIND has
                                                   still to test
    mutants-ledger.py untested LEDGER              per file, mutants neither kind has tested
    mutants-ledger.py summary LEDGER               counts by file and in all; the survivors
    mutants-ledger.py set LEDGER NAME INTEGRATION UNIT   record one mutant by hand
    mutants-ledger.py why LEDGER NAME WHY          why a survivor is acceptable
"""

import collections
import fcntl
import hashlib
import json
import sys
from pathlib import Path

OUTCOMES = {"-", "caught", "missed", "unviable", "timeout", "seen"}
# The two kinds of test, and their columns.
KINDS = {"integration": 0, "unit": 1}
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


def kind_column(kind):
    if kind not in KINDS:
        fail(f"kind: expected integration or unit, got {kind!r}")
    return KINDS[kind]


def list_digest(names):
    return hashlib.sha256("".join(n + "\n" for n in names).encode()).hexdigest()


def read_list(path):
    names = [line for line in Path(path).read_text().splitlines() if line.strip()]
    if len(set(names)) != len(names):
        fail(f"{path}: a mutant name appears twice")
    return names


def file_of(name):
    return name.split(":", 1)[0]


def final(integration, unit):
    """The mutant's outcome over both kinds of test."""
    both = (integration, unit)
    for outcome in ("caught", "unviable", "seen"):
        if outcome in both:
            return outcome
    if both == ("-", "-"):
        return "untested"
    if "-" in both:
        return "pending"
    return "missed" if "missed" in both else "timeout"


class Ledger:
    """A ledger file: its header lines and, by name, [integration, unit, why]."""

    def __init__(self, path):
        self.path = Path(path)
        self.header = []
        self.rows = collections.OrderedDict()
        try:
            lines = self.path.read_text().splitlines()
        except OSError as e:
            fail(f"{path}: cannot read the ledger ({e})")
        for number, line in enumerate(lines, 1):
            if line.startswith("#"):
                self.header.append(line)
                continue
            fields = line.split("\t")
            if len(fields) != 4 or fields[1] not in OUTCOMES or fields[2] not in OUTCOMES:
                fail(f"{path}:{number}: expected a name, two outcomes and a note, tab-separated")
            self.rows[fields[0]] = fields[1:]
        digests = [h.split(":", 1)[1].strip() for h in self.header if h.startswith("# list sha256:")]
        if len(digests) != 1:
            fail(f"{path}: expected one '# list sha256:' line, found {len(digests)}")
        self.digest = digests[0]

    def row(self, name):
        if name not in self.rows:
            fail(f"{name!r} is not in {self.path}")
        return self.rows[name]

    def write(self):
        """Writes the ledger by staging and renaming: a stopped write leaves the old one."""
        text = "\n".join(self.header) + "\n"
        text += "".join("\t".join([n, *f]) + "\n" for n, f in self.rows.items())
        staged = self.path.with_name(self.path.name + ".tmp")
        staged.write_text(text)
        staged.replace(self.path)


def init(ledger_path, list_path):
    names = read_list(list_path)
    path = Path(ledger_path)
    if path.exists():
        fail(f"{path} exists: it would be overwritten")
    header = [
        "# spacearm mutation ledger (scripts/mutants-ledger.py): name, outcome against the",
        "# integration tests, against the unit tests, why a survivor is acceptable.",
        f"# list sha256: {list_digest(names)}",
    ]
    path.write_text("\n".join(header) + "\n" + "".join(f"{n}\t-\t-\t\n" for n in names))
    print(f"{path}: {len(names)} mutants, none tested")


def check(ledger_path, list_path):
    ledger = Ledger(ledger_path)
    names = read_list(list_path)
    if list_digest(names) != ledger.digest:
        new = len(set(names) - set(ledger.rows))
        gone = len(set(ledger.rows) - set(names))
        fail(
            f"{list_path} is not the list {ledger_path} was made from ({new} names new, "
            f"{gone} gone): the source changed"
        )
    print(f"{list_path}: the ledger's list ({len(names)} mutants)")


def rebase(ledger_path, list_path, changed):
    """Moves the ledger to a new list after a change to the files `changed`.

    Their mutants start again untested (their names hold line numbers, which the change may
    have moved onto other code). Every other file must list exactly the names it had: one that
    differs changed too, and is named in the refusal. The other files' outcomes are kept, which
    holds while a change leaves what the tests see of them as it was (a fix, a new test); a
    change of behaviour elsewhere calls for a new ledger.
    """
    ledger = Ledger(ledger_path)
    names = read_list(list_path)
    kept = {n for n in names if file_of(n) not in changed}
    before = {n for n in ledger.rows if file_of(n) not in changed}
    differ = sorted({file_of(n) for n in kept ^ before})
    if differ:
        fail(
            f"{list_path}: the mutants of {', '.join(differ)} differ from the ledger's, "
            "but the file is not named as changed"
        )
    settled = sum(
        1 for n, f in ledger.rows.items() if file_of(n) in changed and f[:2] != ["-", "-"]
    )
    ledger.rows = collections.OrderedDict(
        (n, ledger.rows[n] if n in kept else ["-", "-", ""]) for n in names
    )
    ledger.header = [
        f"# list sha256: {list_digest(names)}" if h.startswith("# list sha256:") else h
        for h in ledger.header
    ]
    ledger.write()
    print(
        f"{ledger_path}: {len(kept)} mutants kept, {len(names) - len(kept)} to test again "
        f"({settled} of them tested before the change)"
    )


def stale_build(outcome_path, entry):
    """Whether an "unviable" mutant's build failed only at linking, on a stale incremental cache.

    After a run stopped part way with `--in-place`, the next builds of that tree can fail to
    link ("undefined hidden symbol") whatever the mutant; `cargo clean -p <crate> --profile
    mutants` mends it. Such a mutant has not been tested at all.
    """
    log = entry.get("log_path")
    if not log:
        return False
    try:
        text = (outcome_path.parent / log).read_text(errors="replace")
    except OSError:
        return False
    return "undefined hidden symbol" in text


def merge(ledger_path, kind, outcome_paths):
    column = kind_column(kind)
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
            if summary == "unviable" and stale_build(Path(outcome_path), entry):
                counts["not recorded: a stale incremental build"] += 1
                continue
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
            if old != summary:
                fields[column] = summary
                counts[summary] += 1
    ledger.write()
    changed = ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) or "nothing new"
    print(f"{ledger_path}: {kind} tests: {changed}")


def seed(ledger_path, kind, directory):
    column = kind_column(kind)
    ledger = Ledger(ledger_path)
    out = Path(directory) / "mutants.out"
    out.mkdir(parents=True, exist_ok=True)
    skip = [
        n
        for n, f in ledger.rows.items()
        if f[column] != "-" or final(f[0], f[1]) in ("caught", "unviable", "seen")
    ]
    (out / "caught.txt").write_text("".join(n + "\n" for n in skip))
    # `--iterate` also skips what earlier runs there caught or called unviable (it gathers them
    # in previously_caught.txt): the ledger alone decides, since it leaves stale builds untested.
    for other in ("unviable.txt", "previously_caught.txt"):
        (out / other).write_text("")
    print(f"{out}/caught.txt: {len(skip)} mutants a {kind} run need not test")


def pending(ledger_path, kind, files):
    column = kind_column(kind)
    ledger = Ledger(ledger_path)
    for name, fields in ledger.rows.items():
        if fields[column] == "-" and fields[1 - column] in ("missed", "timeout"):
            if not files or file_of(name) in files:
                print(name)


def untested(ledger_path):
    ledger = Ledger(ledger_path)
    left = collections.Counter(
        file_of(n) for n, f in ledger.rows.items() if final(f[0], f[1]) == "untested"
    )
    for file, count in sorted(left.items(), key=lambda kv: -kv[1]):
        print(f"{count:5} {file}")


def summary(ledger_path):
    ledger = Ledger(ledger_path)
    per_file = collections.defaultdict(collections.Counter)
    for name, (integration, unit, _) in ledger.rows.items():
        per_file[file_of(name)][final(integration, unit)] += 1
    kinds = ["caught", "unviable", "seen", "missed", "timeout", "pending", "untested"]
    print(f"{'file':40} {'all':>5} " + " ".join(f"{k:>8}" for k in kinds))
    total = collections.Counter()
    for file in sorted(per_file):
        counts = per_file[file]
        total.update(counts)
        print(f"{file:40} {sum(counts.values()):5} " + " ".join(f"{counts[k]:8}" for k in kinds))
    print(f"{'all':40} {sum(total.values()):5} " + " ".join(f"{total[k]:8}" for k in kinds))
    viable = total["caught"] + total["missed"] + total["timeout"]
    if viable:
        print(
            f"of {viable} viable mutants tested to the end: {total['caught']} caught "
            f"({100 * total['caught'] / viable:.1f} %; {total['seen']} more caught or unviable)"
        )
    for name, (integration, unit, why) in ledger.rows.items():
        if final(integration, unit) in ("missed", "timeout"):
            print(f"survivor: {name}  [{why or 'no reason recorded'}]")


def set_row(ledger_path, name, integration, unit, why=None):
    ledger = Ledger(ledger_path)
    fields = ledger.row(name)
    for kind, value in (("integration", integration), ("unit", unit)):
        if value not in OUTCOMES or (kind == "unit" and value == "seen"):
            allowed = sorted(OUTCOMES - ({"seen"} if kind == "unit" else set()))
            fail(f"{kind}: expected one of {allowed}, got {value!r}")
    if why is not None and ("\t" in why or "\n" in why):
        fail(f"why: expected one line without tabs, got {why!r}")
    ledger.rows[name] = [integration, unit, fields[2] if why is None else why]
    ledger.write()


def set_why(ledger_path, name, why):
    fields = Ledger(ledger_path).row(name)
    set_row(ledger_path, name, fields[0], fields[1], why)


def main(argv):
    # name: (function, the number of arguments, or None for any number from the minimum)
    commands = {
        "init": (init, 2),
        "check": (check, 2),
        "rebase": (lambda ledger, names, *files: rebase(ledger, names, set(files)), None),
        "merge": (lambda ledger, kind, *paths: merge(ledger, kind, paths), None),
        "seed": (seed, 3),
        "pending": (lambda ledger, kind, *files: pending(ledger, kind, set(files)), None),
        "untested": (untested, 1),
        "summary": (summary, 1),
        "set": (set_row, 4),
        "why": (set_why, 3),
    }
    minimum = {"merge": 3, "pending": 2, "rebase": 3}
    command = commands.get(argv[0]) if argv else None
    given = len(argv) - 1
    if command is None or given != (command[1] or given) or given < minimum.get(argv[0], 0):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    # One reader-writer at a time: merges from several clones' runs may overlap.
    with open(Path(argv[1]).with_name(Path(argv[1]).name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        command[0](*argv[1:])


if __name__ == "__main__":
    main(sys.argv[1:])
