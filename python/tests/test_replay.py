"""The 3D replay page from Python: the bytes `spacearm run` writes as `plots/replay.html`, and
an object Jupyter shows inline."""

from __future__ import annotations

import html
import json
import re

import pytest

import spacearm
from conftest import run_cli

SET = {"sim.duration": 0.5, "metrics.window": [0.25, 0.5]}


def _data(page: str) -> dict:
    found = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', page, re.S)
    assert found, "the page embeds its data"
    return json.loads(found.group(1).replace("<\\/", "</"))


@pytest.mark.parametrize("scenario", ["case3", "spatial-case3"])
def test_results_replay_is_the_commands_page(cli, tmp, scenario):
    done = run_cli(
        cli, "run", scenario, "--out", str(tmp / "cli"), "-q",
        "--set", "sim.duration=0.5", "--set", "metrics.window=[0.25, 0.5]",
    )
    assert done.returncode == 0, done.stderr
    results = spacearm.run(scenario, set=SET)
    replay = results.replay(tmp / "page.html")
    command_page = (tmp / "cli" / "plots" / "replay.html").read_bytes()
    assert (tmp / "page.html").read_bytes() == command_page
    assert replay.html.encode() == command_page
    assert replay.path == tmp / "page.html"
    labels = [r["label"] for r in _data(replay.html)["runs"]]
    assert labels == list(results)


def test_run_replay_holds_that_run_alone_and_shows_inline():
    results = spacearm.run("spatial-case3", set=SET)
    run = results["NFTSMC-DO"]
    replay = run.replay()
    assert replay.path is None
    data = _data(replay.html)
    assert [r["label"] for r in data["runs"]] == ["NFTSMC-DO"]
    assert len(data["bodies"]) == 8, "the satellite bus and seven links"
    inline = replay._repr_html_()
    assert inline.startswith("<iframe") and 'srcdoc="' in inline
    srcdoc = inline.split('srcdoc="', 1)[1].rsplit('"', 1)[0]
    assert '"' not in srcdoc, "the page is escaped inside the attribute"
    assert html.unescape(srcdoc) == replay.html


def test_a_run_without_its_columns_is_a_scenario_error():
    results = spacearm.run("case3", set=SET)
    run = results["NFTSMC"]
    del run.columns["q1"]
    with pytest.raises(spacearm.ScenarioError, match="run `NFTSMC`: the recorded samples have no `q1` column"):
        run.replay()
