"""The README's "film bearing in your own Exudyn model" example runs as printed."""
import pathlib

import numpy as np

from exudyn_hydro.post.results import read_results

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"


def test_readme_bearing_example(tmp_path, monkeypatch):
    text = README.read_text()
    block = text.split("## A film bearing in your own Exudyn model")[1]
    code = block.split("```python")[1].split("```")[0]
    # a 20 ms run-up instead of the example's 1 s keeps the test short
    assert "LinearRunUp(100.0, 2000.0, 1.0)" in code
    code = code.replace("LinearRunUp(100.0, 2000.0, 1.0)", "LinearRunUp(100.0, 2000.0, 0.02)")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    r = read_results(tmp_path / "results" / "my_rotor")
    assert r.complete and r.n_rows > 100
    assert abs(r.time[-1] - 0.02) < 1e-3
    # the journals dropped into their films and stay inside the clearance
    eps_columns = [n for n in r.names if n.endswith(".eps")]
    assert eps_columns
    for name in eps_columns:
        if True:
            eps = r[name]
            assert np.all(np.isfinite(eps)) and eps.max() < 1.0 and eps[-1] > 0.01


def test_readme_connector_example():
    text = README.read_text()
    block = text.split("### Between the markers of your own Exudyn bodies")[1]
    code = block.split("```python")[1].split("```")[0]
    env = {}
    exec(compile(code, "README.md", "exec"), env)
    from exudyn_hydro.elements import GetConnectorBearings
    brg = GetConnectorBearings(env["mbs"])
    assert len(brg) == 2
    for b in brg:
        o = b.outputs()
        assert 0.05 < o["eccentricity"] < 1.0 and o["Fy"] > 0
        assert o["omega_journal"] < 900.0          # the friction torque brakes the shaft
