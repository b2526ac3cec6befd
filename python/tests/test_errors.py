"""Bad input raises spacearm.ScenarioError (a ValueError) with exactly the command's message."""

from __future__ import annotations

import pathlib

import pytest

import spacearm
from conftest import run_cli

BAD_OVERRIDES = [
    ["sim.dt=-1"],
    ["sim.control_period=3e-4", "sim.dt=2e-4"],
    ["robot.masses[7]=1"],
    ["controllers.nope.reaching.eps=1"],
    ["sim.duration.x=1"],
    ["sim.integrator=euler"],
    ["initial.q=[1, 2]"],
    ["controllers.NFTSMC-WNN.wnn.learning_rate=-0.5"],
]


def _cli_message(cli, *args: str) -> str:
    done = run_cli(cli, "check", *args)
    assert done.returncode == 2, (args, done.stdout, done.stderr)
    prefix = "spacearm: "
    assert done.stderr.startswith(prefix), done.stderr
    assert done.stderr.endswith("\n")
    return done.stderr[len(prefix) : -1]


def test_scenario_error_is_a_value_error():
    assert issubclass(spacearm.ScenarioError, ValueError)


@pytest.mark.parametrize("overrides", BAD_OVERRIDES, ids=lambda o: " ".join(o))
def test_bad_overrides_raise_the_commands_message(cli, overrides):
    args = ["case3"]
    for o in overrides:
        args += ["--set", o]
    expected = _cli_message(cli, *args)
    as_dict = dict(o.split("=", 1) for o in overrides)
    for set_ in (overrides, as_dict):
        with pytest.raises(spacearm.ScenarioError) as info:
            spacearm.run("case3", set=set_)
        assert str(info.value) == expected
    with pytest.raises(spacearm.ScenarioError) as info:
        spacearm.scenario("case3", set=overrides)
    assert str(info.value) == expected


def test_unknown_preset_or_file(cli):
    expected = _cli_message(cli, "no-such-case")
    assert "neither a preset" in expected
    with pytest.raises(spacearm.ScenarioError) as info:
        spacearm.run("no-such-case")
    assert str(info.value) == expected
    with pytest.raises(spacearm.ScenarioError) as info:
        spacearm.scenario(pathlib.Path("no-such-case"))
    assert str(info.value) == expected


def test_bad_file(cli, tmp):
    path = tmp / "bad.toml"
    path.write_text('name = "bad"\n[sim]\nduration = "long"\n')
    expected = _cli_message(cli, str(path))
    with pytest.raises(spacearm.ScenarioError) as info:
        spacearm.run(path)
    assert str(info.value) == expected


def test_bad_sweep_file(cli, tmp):
    path = tmp / "sweep.toml"
    path.write_text('scenario = "case3"\n[[parameters]]\nkey = "sim.no_such_key"\nvalues = [1, 2]\n')
    done = run_cli(cli, "sweep", str(path), "--out", str(tmp / "out"), "-q")
    assert done.returncode == 2, done.stderr
    expected = done.stderr[len("spacearm: ") : -1]
    with pytest.raises(spacearm.ScenarioError) as info:
        spacearm.sweep(path)
    assert str(info.value) == expected


def test_dict_scenario_errors_name_the_key_path():
    s = spacearm.scenario("case3")
    s["sim"]["dt"] = -1.0
    with pytest.raises(spacearm.ScenarioError) as info:
        spacearm.run(s)
    assert str(info.value).startswith("case3: invalid scenario: ")
    assert "sim.dt" in str(info.value)


def test_values_without_a_toml_form_are_type_errors():
    with pytest.raises(TypeError, match="sim.duration"):
        spacearm.run("case3", set={"sim.duration": None})
    with pytest.raises(TypeError):
        spacearm.run(42)
