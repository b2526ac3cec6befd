"""Tests of scripts/mutants-ledger.py: a merge never loses a catch, a stale build is not a result,
a seed skips exactly what is settled, and a ledger refuses another source's list.

    python3 -m unittest discover -s scripts/tests
"""

import contextlib
import importlib.util
import io
import json
import tempfile
import unittest
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "mutants-ledger.py"
spec = importlib.util.spec_from_file_location("mutants_ledger", SCRIPT)
ledger_tool = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ledger_tool)

NAMES = [
    "crates/x/src/a.rs:1:5: replace f -> u32 with 0",
    "crates/x/src/a.rs:2:7: replace + with - in g",
    "crates/x/src/b.rs:3:9: replace h -> bool with true",
    "crates/x/src/b.rs:4:9: delete field y from S",
]


def run(*argv):
    """Runs the tool's command line; returns (exit status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    status = 0
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            ledger_tool.main([str(a) for a in argv])
        except SystemExit as e:
            status = e.code
    return status, out.getvalue(), err.getvalue()


class LedgerTest(unittest.TestCase):
    def setUp(self):
        self.dir = Path(tempfile.mkdtemp())
        self.list = self.dir / "list.txt"
        self.list.write_text("".join(n + "\n" for n in NAMES))
        self.ledger = self.dir / "x.tsv"
        status, _, err = run("init", self.ledger, self.list)
        self.assertEqual(status, 0, err)

    def rows(self):
        return ledger_tool.Ledger(self.ledger).rows

    def outcomes(self, file_name, results, logs=None):
        """Writes an outcomes.json with {name: summary}, and each log text named in `logs`."""
        folder = self.dir / file_name
        (folder / "log").mkdir(parents=True, exist_ok=True)
        entries = [{"scenario": "Baseline", "summary": "Success"}]
        for i, (name, summary) in enumerate(results.items()):
            entry = {"scenario": {"Mutant": {"name": name}}, "summary": summary}
            if logs and name in logs:
                entry["log_path"] = f"log/{i}.log"
                (folder / "log" / f"{i}.log").write_text(logs[name])
            entries.append(entry)
        path = folder / "outcomes.json"
        path.write_text(json.dumps({"outcomes": entries}))
        return path

    def test_init_refuses_to_overwrite_and_check_refuses_another_list(self):
        status, _, err = run("init", self.ledger, self.list)
        self.assertEqual(status, 2)
        self.assertIn("exists", err)
        self.assertEqual(run("check", self.ledger, self.list)[0], 0)
        moved = self.dir / "moved.txt"
        moved.write_text("".join(n.replace(":3:9:", ":4:9:") + "\n" for n in NAMES))
        status, _, err = run("check", self.ledger, moved)
        self.assertEqual(status, 2)
        self.assertIn("1 names new, 1 gone", err)

    def test_final_outcome_over_both_kinds(self):
        final = ledger_tool.final
        self.assertEqual(final("-", "-"), "untested")
        self.assertEqual(final("missed", "-"), "pending")
        self.assertEqual(final("-", "missed"), "pending")
        self.assertEqual(final("missed", "caught"), "caught")
        self.assertEqual(final("missed", "missed"), "missed")
        self.assertEqual(final("timeout", "missed"), "missed")
        self.assertEqual(final("timeout", "timeout"), "timeout")
        self.assertEqual(final("unviable", "-"), "unviable")
        self.assertEqual(final("seen", "-"), "seen")

    def test_merge_keeps_a_catch_and_lets_a_catch_replace_a_miss(self):
        a, b, c, _ = NAMES
        first = self.outcomes("one", {a: "CaughtMutant", b: "MissedMutant", c: "Unviable"})
        self.assertEqual(run("merge", self.ledger, "integration", first)[0], 0)
        self.assertEqual([f[0] for f in self.rows().values()], ["caught", "missed", "unviable", "-"])
        # A later run of the same kind: a miss does not undo a catch (nor a build that failed),
        # a catch replaces a miss.
        later = self.outcomes("two", {a: "MissedMutant", b: "CaughtMutant", c: "MissedMutant"})
        status, out, _ = run("merge", self.ledger, "integration", later)
        self.assertEqual(status, 0)
        self.assertEqual(
            [f[0] for f in self.rows().values()], ["caught", "caught", "unviable", "-"]
        )
        self.assertIn("kept caught over missed 1", out)
        self.assertIn("kept unviable over missed 1", out)
        # The other kind's column is its own.
        self.assertEqual([f[1] for f in self.rows().values()], ["-"] * 4)

    def test_merge_leaves_a_stale_build_untested_and_refuses_foreign_names(self):
        a, b = NAMES[:2]
        stale = "error: linking with `cc` failed\n  undefined hidden symbol: foo\n"
        real = "error[E0308]: mismatched types\n"
        path = self.outcomes("stale", {a: "Unviable", b: "Unviable"}, logs={a: stale, b: real})
        status, out, _ = run("merge", self.ledger, "unit", path)
        self.assertEqual(status, 0)
        self.assertEqual(self.rows()[a][1], "-")
        self.assertEqual(self.rows()[b][1], "unviable")
        self.assertIn("not recorded: a stale incremental build 1", out)
        before = self.ledger.read_text()
        foreign = self.outcomes("foreign", {"crates/x/src/z.rs:9:9: replace q": "CaughtMutant"})
        status, _, err = run("merge", self.ledger, "unit", foreign)
        self.assertEqual(status, 2)
        self.assertIn("is not in the ledger", err)
        self.assertEqual(self.ledger.read_text(), before, "a refused merge must not write")

    def test_seed_skips_what_is_settled_and_forgets_earlier_runs_lists(self):
        a, b, c, d = NAMES
        run("set", self.ledger, a, "caught", "-")
        run("set", self.ledger, b, "missed", "-")
        run("set", self.ledger, c, "-", "missed")
        folder = self.dir / "run"
        (folder / "mutants.out").mkdir(parents=True)
        (folder / "mutants.out" / "unviable.txt").write_text(d + "\n")
        (folder / "mutants.out" / "previously_caught.txt").write_text(b + "\n" + d + "\n")
        self.assertEqual(run("seed", self.ledger, "unit", folder)[0], 0)
        caught = (folder / "mutants.out" / "caught.txt").read_text().splitlines()
        # The unit tests need not see a (caught) or c (seen by them); they must see b and d.
        self.assertEqual(caught, [a, c])
        for other in ("unviable.txt", "previously_caught.txt"):
            self.assertEqual((folder / "mutants.out" / other).read_text(), "", other)
        self.assertEqual(run("seed", self.ledger, "integration", folder)[0], 0)
        caught = (folder / "mutants.out" / "caught.txt").read_text().splitlines()
        self.assertEqual(caught, [a, b])

    def test_pending_lists_what_the_other_kind_missed(self):
        a, b, c, _ = NAMES
        run("set", self.ledger, a, "missed", "-")
        run("set", self.ledger, b, "missed", "caught")
        run("set", self.ledger, c, "timeout", "-")
        self.assertEqual(run("pending", self.ledger, "unit")[1].splitlines(), [a, c])
        self.assertEqual(
            run("pending", self.ledger, "unit", "crates/x/src/b.rs")[1].splitlines(), [c]
        )
        self.assertEqual(run("pending", self.ledger, "integration")[1], "")

    def test_summary_counts_and_names_survivors_with_their_reasons(self):
        a, b, c, d = NAMES
        run("set", self.ledger, a, "caught", "-")
        run("set", self.ledger, b, "missed", "missed")
        run("why", self.ledger, b, "equivalent: g is only called with 0")
        run("set", self.ledger, c, "missed", "caught")
        run("set", self.ledger, d, "unviable", "-")
        status, out, _ = run("summary", self.ledger)
        self.assertEqual(status, 0)
        self.assertIn("of 3 viable mutants tested to the end: 2 caught (66.7 %", out)
        self.assertIn(f"survivor: {b}  [equivalent: g is only called with 0]", out)
        self.assertEqual(out.count("survivor:"), 1)

    def test_bad_input_is_refused_with_its_value(self):
        status, _, err = run("merge", self.ledger, "doc", self.list)
        self.assertEqual(status, 2)
        self.assertIn("expected integration or unit, got 'doc'", err)
        status, _, err = run("set", self.ledger, NAMES[0], "caught", "seen")
        self.assertEqual(status, 2)
        self.assertIn("got 'seen'", err)
        self.ledger.write_text(self.ledger.read_text() + "only a name\n")
        status, _, err = run("summary", self.ledger)
        self.assertEqual(status, 2)
        self.assertIn(f"{self.ledger}:8: expected a name, two outcomes and a note", err)

    def test_rebase_starts_the_changed_files_again_and_keeps_the_others(self):
        a, b, c, d = NAMES
        for name, integration, unit in [
            (a, "caught", "-"),
            (b, "missed", "missed"),
            (c, "missed", "caught"),
            (d, "unviable", "-"),
        ]:
            self.assertEqual(run("set", self.ledger, name, integration, unit)[0], 0)
        self.assertEqual(run("why", self.ledger, b, "equivalent: g is only called with 0")[0], 0)
        # a.rs changed: a line moved, one kept its number (but may now hold other code), and it
        # has a mutant more; b.rs is as it was.
        moved = [
            a.replace(":1:5:", ":2:5:"),
            b,
            "crates/x/src/a.rs:4:1: replace k with ()",
            c,
            d,
        ]
        new_list = self.dir / "new.txt"
        new_list.write_text("".join(n + "\n" for n in moved))
        status, out, err = run("rebase", self.ledger, new_list, "crates/x/src/a.rs")
        self.assertEqual(status, 0, err)
        self.assertIn("2 mutants kept, 3 to test again (2 of them tested before the change)", out)
        self.assertEqual(
            list(self.rows().items()),
            [
                (moved[0], ["-", "-", ""]),
                (moved[1], ["-", "-", ""]),
                (moved[2], ["-", "-", ""]),
                (c, ["missed", "caught", ""]),
                (d, ["unviable", "-", ""]),
            ],
        )
        self.assertEqual(run("check", self.ledger, new_list)[0], 0)

    def test_rebase_refuses_a_changed_file_it_was_not_told_of(self):
        moved = self.dir / "moved.txt"
        moved.write_text("".join(n.replace(":3:9:", ":4:9:") + "\n" for n in NAMES))
        before = self.ledger.read_text()
        status, _, err = run("rebase", self.ledger, moved, "crates/x/src/a.rs")
        self.assertEqual(status, 2)
        self.assertIn("the mutants of crates/x/src/b.rs differ from the ledger's", err)
        self.assertEqual(self.ledger.read_text(), before)
        self.assertEqual(run("rebase", self.ledger, moved)[0], 2)


if __name__ == "__main__":
    unittest.main()
