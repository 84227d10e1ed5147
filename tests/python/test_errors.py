"""Errors: the scenario reader's and the engine's messages, as ValueError and RuntimeError."""
import numpy as np
import pytest

import marsadcs
from conftest import cli


def cli_error(*args):
    """The one-line error `marsadcs` prints for args (exit 2: bad input)."""
    r = cli(*args, check=False)
    assert r.returncode == 2, r.stderr
    return r.stderr.strip().splitlines()[-1]


def test_bad_scenario_file_same_message_as_the_cli(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[control]\ndecay_time = -5.0\n")
    with pytest.raises(ValueError) as e:
        marsadcs.Scenario.load(str(bad))
    msg = str(e.value)
    assert msg.startswith(f"{bad}:2: control.decay_time")
    assert msg in cli_error("simulate", "--scenario", bad, "--out", tmp_path / "x.csv")


def test_unknown_key_and_syntax_error(tmp_path):
    with pytest.raises(ValueError, match=r"scenario:2: unknown key 'decay_tme' in \[control\].*did you mean 'decay_time'"):
        marsadcs.Scenario.from_toml("[control]\ndecay_tme = 5.0\n")
    with pytest.raises(ValueError, match=r"here.toml:1: TOML syntax error"):
        marsadcs.Scenario.from_toml("[control\n", source="here.toml")


def test_assignment_validates_and_keeps_the_scenario(paper):
    s = paper.copy()
    with pytest.raises(ValueError) as e:
        s.control.decay_time = -5.0
    # The reader's message for that key, without a line (the value is not in a file).
    assert str(e.value).startswith("scenario: control.decay_time")
    assert s.control.decay_time == 120.0
    with pytest.raises(ValueError, match=r"spacecraft.inertia: must be an array of 3 numbers, got 2"):
        s.spacecraft.inertia = [1.0, 2.0]
    with pytest.raises(AttributeError, match=r"unknown key 'decay_tme' in \[control\].*did you mean 'decay_time'"):
        s.control.decay_tme = 5.0
    with pytest.raises(AttributeError, match=r"unknown scenario section 'contrl'.*did you mean 'control'"):
        s.contrl


def test_simulate_argument_errors(paper):
    with pytest.raises(ValueError, match=r"^unknown case 'orbit' \(allowed: sun, nadir, gmo, mission, free\)$"):
        marsadcs.simulate(paper, case="orbit")
    with pytest.raises(ValueError, match=r"^dt must be a finite number > 0 s$"):
        marsadcs.simulate(paper, dt=-1.0)
    with pytest.raises(ValueError, match=r"^duration must be a finite number > 0 s$"):
        marsadcs.simulate(paper, duration=float("nan"))


def test_runtime_failure_is_a_runtime_error(paper):
    with pytest.raises(RuntimeError, match=r"non-finite torque u_B = \[nan, 0, 0\] N m at t = 0 s; the run stops"):
        marsadcs.simulate(paper, case="sun", control=lambda x: [np.nan, 0.0, 0.0])


def test_control_law_exception_keeps_its_traceback(paper):
    def law(x):
        if x.t >= 3.0:
            raise ZeroDivisionError("law broke at t = %g" % x.t)
        return [0.0, 0.0, 0.0]

    with pytest.raises(ZeroDivisionError, match=r"law broke at t = 3") as e:
        marsadcs.simulate(paper, case="sun", control=law)
    assert any(entry.name == "law" for entry in e.traceback)
    with pytest.raises(ValueError, match=r"returned 2 numbers at t = 0 s"):
        marsadcs.simulate(paper, case="sun", control=lambda x: [0.0, 0.0])
