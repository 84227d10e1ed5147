"""inspect.signature() works on the module's functions: names and defaults as documented."""
import inspect

import marsadcs


def params(f):
    return [(p.name, p.default) for p in inspect.signature(f).parameters.values()]


E = inspect.Parameter.empty


def test_simulate_signature():
    assert params(marsadcs.simulate) == [("scenario", E), ("case", "mission"), ("dt", None), ("duration", None),
                                         ("control", None)]
    # The docstring still gives the types (pybind11's line) and the description.
    assert marsadcs.simulate.__doc__.startswith("simulate(scenario: marsadcs.Scenario, case: str")
    assert "Simulates one case" in marsadcs.simulate.__doc__


def test_every_function_has_a_signature():
    funcs = {n: f for n, f in vars(marsadcs).items() if inspect.isbuiltin(f)}
    assert {"simulate", "analyse", "mc", "render_frame", "plot", "run", "read_png"} <= set(funcs)
    for name, f in funcs.items():
        assert params(f), name
    assert params(marsadcs.mc) == [("campaign", E), ("case", "mission"), ("runs", None), ("seed", None), ("jobs", 1)]
    assert params(marsadcs.plot) == [("trajectory", E), ("out_dir", E)]
    assert [n for n, _ in params(marsadcs.run)] == ["scenario", "out_dir", "jobs", "frames", "videos", "size"]
    assert params(marsadcs.run)[3:5] == [("frames", True), ("videos", True)]
    size = dict(params(marsadcs.render_frame))["size"]
    assert isinstance(size, tuple) and len(size) == 2 and all(isinstance(v, int) for v in size)
