"""A control law in Python: the plug-in ABI's inputs, once per step, its torque held."""
import re

import numpy as np
import pytest

import marsadcs
from conftest import ROOT


def abi_fields():
    """The member names of marsadcs_control_in, read from the C header (an independent list)."""
    text = (ROOT / "include" / "marsadcs" / "controller.h").read_text()
    body = re.search(r"typedef struct \{(.*?)\} marsadcs_control_in;", text, re.S).group(1)
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.S)
    names = []
    for decl in body.split(";"):
        decl = decl.strip()
        if decl:
            names += [re.match(r"\s*(\w+)", part.split()[-1] if i == 0 else part).group(1)
                      for i, part in enumerate(decl.split(","))]
    return names


def test_input_fields_are_the_abi_struct():
    assert marsadcs.ControlInput.fields == abi_fields()


@pytest.mark.parametrize("case", ["mission", "sun"])
def test_python_pd_equals_the_builtin(paper, case):
    K, P = paper.gains["K"], paper.gains["P"]

    def pd(x):  # Eq. 29, the built-in law
        return -K * x.sigma_BR - P * x.omega_BR_B

    ref = marsadcs.simulate(paper, case=case)
    py = marsadcs.simulate(paper, case=case, control=pd)
    for name in ref.columns:
        a, b = ref.as_dict()[name], py.as_dict()[name]
        if name == "mode":
            assert np.array_equal(a, b)
        else:
            # The same IEEE operations in the same order as the engine's PD: 1e-15 asked, 0 expected.
            assert np.max(np.abs(a - b)) <= 1e-15, name
    assert py.events == ref.events


def test_inputs_are_the_step_state(paper):
    seen = []

    def law(x):
        seen.append((x.t, x.dt, x.mode, x.sigma_BN.copy(), x.omega_BR_B.copy(), x.inertia.copy()))
        return [0.0, 0.0, 0.0]

    tr = marsadcs.simulate(paper, case="nadir", duration=20.0, control=law)
    assert len(seen) == len(tr)  # once per step, and once for the last row's logged torque
    for k, (t, dt, mode, sigma, w_BR, inertia) in enumerate(seen):
        assert t == tr.t[k] and dt == 1.0 and mode == 2
        assert np.array_equal(sigma, tr.sigma_BN[k]) and np.array_equal(w_BR, tr.omega_BR_B[k])
        assert list(inertia) == paper.spacecraft.inertia
    assert not np.any(tr.u_B)


def test_torque_is_held_and_limited(paper):
    s = paper.copy()
    s.actuators.max_torque = [1e-3, 1e-3, 1e-3]
    tr = marsadcs.simulate(s, case="sun", duration=5.0, control=lambda x: np.array([1.0, -1.0, 0.0]))
    assert np.array_equal(tr.u_B[:, 0], np.full(6, 1e-3)) and np.array_equal(tr.u_B[:, 1], np.full(6, -1e-3))
    assert tr.saturated.all() and "saturated" in tr.columns
