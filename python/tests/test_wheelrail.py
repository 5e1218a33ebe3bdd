"""The Python API against the CLI's JSON and CSV for the same inputs.

The CLI binary is $WHEELRAIL_BIN or ../target/release/wheelrail (built by
`cargo test --release` / `cargo build --release`). Numbers must be identical
(not close): both sides call the same library functions.
"""

import csv
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import wheelrail as wr

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("WHEELRAIL_BIN", str(ROOT / "target" / "release" / "wheelrail"))

# the run --json keys that are wall-clock timings (differ between any two runs)
TIMING_KEYS = {"setup_time_s", "march_time_s", "analysis_time_s", "wall_time_s"}


def cli(*args, check=True):
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"wheelrail {' '.join(args)} failed: {p.stderr}")
    return p


def cli_json(*args):
    return json.loads(cli(*args, "--json").stdout)


def without_timings(d):
    return {k: v for k, v in d.items() if k not in TIMING_KEYS and not k.endswith("_time_s")}


def test_binary_is_there():
    assert Path(BIN).is_file(), f"build the CLI first (cargo build --release): {BIN}"


# -- Config -----------------------------------------------------------------


def test_config_constructors_round_trip(tmp_path):
    d = wr.Config.default()
    assert wr.Config.preset("slab") == d
    assert wr.Config.from_dict(d.to_dict()) == d
    assert wr.Config.from_toml_str(d.to_toml()) == d
    f = tmp_path / "c.toml"
    f.write_text("[track]\npad_stiffness_n_per_m2 = 8e7\n")
    from_file = wr.Config.from_toml(f)
    replaced = d.replace(**{"track.pad_stiffness_n_per_m2": 8e7})
    assert from_file == replaced != d
    assert replaced.to_dict()["track"]["pad_stiffness_n_per_m2"] == 8e7
    # the printed file is the CLI's
    assert d.to_toml() == cli("params").stdout


def test_config_errors_are_parameter_errors_with_the_cli_message(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("[track]\npad_stiffness_n_per_m2 = -1\n")
    with pytest.raises(wr.ParameterError) as e:
        wr.Config.from_toml(f)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.parameter == "track.pad_stiffness_n_per_m2"
    assert err.value == -1.0 and err.unit == "N/m^2" and err.bound == "> 0"
    p = cli("run", "--config", str(f), check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {err}"
    # out of range: the bound is the accepted range
    with pytest.raises(wr.ParameterError) as e:
        wr.Config.default().replace(**{"track.pad_stiffness_n_per_m2": 1e15})
    assert e.value.bound.startswith("[") and e.value.value == 1e15
    # an unknown key names the nearest one
    with pytest.raises(Exception) as e:
        wr.Config.from_dict({"track": {"pad_stifness_n_per_m2": 1e8}})
    assert "pad_stiffness_n_per_m2" in str(e.value)
    with pytest.raises(wr.ParameterError) as e:
        wr.Config.preset("nonesuch")
    assert e.value.parameter == "preset"


# -- models -----------------------------------------------------------------


def test_modes_equal_the_cli():
    py = wr.modes(wr.Config.default())
    c = cli_json("modes")
    assert set(py) == set(c)
    for k, v in c.items():
        if isinstance(v, list):
            assert isinstance(py[k], np.ndarray) and py[k].dtype == np.float64
            assert py[k].tolist() == v, k
        else:
            assert py[k] == v, k


@pytest.mark.parametrize("v", [0.0, 84.0])
def test_receptance_and_force_transfer_equal_the_cli(v):
    f = [100.0, 1050.0, 2500.0]
    cfg = wr.Config.default()
    r = wr.receptance(cfg, v, f)
    t = wr.force_transfer(cfg, v, np.array(f))
    c = cli_json("receptance", "--velocity", str(v), "--freq", ",".join(map(str, f)))
    assert r["rail"].dtype == np.complex128 and r["contact"].dtype == np.float64
    for i, p in enumerate(c["points"]):
        assert r["f_hz"][i] == p["f_hz"]
        for k in ("wheel", "rail"):
            assert [r[k][i].real, r[k][i].imag] == p[k], k
        assert r["contact"][i] == p["contact"]
        z = t["force_per_roughness"][i]
        assert [z.real, z.imag] == p["force_per_roughness"]


def test_receptance_bad_input():
    cfg = wr.Config.default()
    with pytest.raises(wr.ParameterError) as e:
        wr.receptance(cfg, 600.0, [100.0])
    assert e.value.parameter == "velocity" and e.value.value == 600.0
    with pytest.raises(wr.ParameterError) as e:
        wr.receptance(cfg, 84.0, [float("nan")])
    assert e.value.parameter == "f_hz"


# -- run and sweep ----------------------------------------------------------


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def test_run_equals_the_cli(tmp_path):
    cfg = wr.Config.default()
    r = wr.run(cfg, velocity=84.0)
    c = cli_json("run", "--velocity", "84")
    assert without_timings(r.summary) == without_timings(c)
    assert set(r.summary) == set(c)
    out = tmp_path / "run"
    cli("run", "--velocity", "84", "--out", str(out))
    header, data = read_csv(out / "time_history.csv")
    assert header == ["t_s", "x_m", "roughness_m", "z_wheel_m", "z_rail_m", "q_n"]
    for j, k in enumerate(header):
        a = r.history[k]
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (len(data),)
        assert np.array_equal(a, data[:, j]), k


def test_run_overrides_equal_the_cli_flags():
    cfg = wr.Config.default()
    r = wr.run(cfg, velocity=60.0, amplitude=1e-5, wavelength=0.06, engine="direct", duration=0.7)
    c = cli_json("run", "--velocity", "60", "--amplitude", "1e-5", "--wavelength", "0.06",
                 "--engine", "direct", "--duration", "0.7")
    assert without_timings(r.summary) == without_timings(c)
    # the duration the user sets is honoured (to the last step of the grid)
    assert r.summary["engine"] == "direct" and abs(r.summary["duration_s"] - 0.7) < r.summary["time_step_s"]


def test_run_bad_input_names_the_keyword():
    cfg = wr.Config.default()
    with pytest.raises(wr.ParameterError) as e:
        wr.run(cfg, velocity=500.0)
    assert e.value.parameter == "velocity" and e.value.unit == "m/s"
    assert "critical speed" in str(e.value)
    with pytest.raises(wr.ParameterError) as e:
        wr.run(cfg, amplitude=-1.0)
    assert e.value.parameter == "amplitude" and e.value.bound == "> 0"
    with pytest.raises(wr.ParameterError) as e:
        wr.run(cfg, velocity=60.0, wavelength=0.06, amplitude=1e-5, duration=0.3)
    assert e.value.parameter == "duration" and e.value.unit == "s" and e.value.value == 0.3
    with pytest.raises(wr.ParameterError) as e:
        wr.run(cfg, engine="slow")
    assert e.value.parameter == "engine"


def test_sweep_equals_the_cli(tmp_path):
    cfg = wr.Config.default()
    vs = [40.0, 60.0, 80.0]
    rows = wr.sweep(cfg, vs)
    out = tmp_path / "sweep"
    cli("sweep", "--from", "40", "--to", "80", "--step", "20", "--out", str(out))
    header, data = read_csv(out / "sweep.csv")
    assert list(rows) == header
    for j, k in enumerate(header):
        assert np.array_equal(rows[k], data[:, j]), k
    assert rows["velocity_m_per_s"].tolist() == vs


def test_sweep_keeps_the_finished_velocities():
    with pytest.raises(wr.SweepError) as e:
        wr.sweep(wr.Config.default(), [50.0, 1000.0])
    assert e.value.rows["velocity_m_per_s"].tolist() == [50.0]
    (v, err), = e.value.errors
    assert v == 1000.0 and isinstance(err, wr.ParameterError)


def test_the_gil_is_released_during_a_sweep():
    cfg = wr.Config.default()
    done = threading.Event()

    def work():
        # 16 velocities: a few tenths of a second of work on any machine
        wr.sweep(cfg, [40.0 + 4.0 * k for k in range(16)])
        done.set()

    t = threading.Thread(target=work)
    t.start()
    # while the sweep runs, this thread keeps executing Python bytecode; with
    # the GIL held by the sweep it could not run at all until it finished
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0)
    t.join()
    # with the GIL held this loop runs at most a couple of times (before the
    # sweep takes the GIL and after it ends); released, it runs thousands of
    # times per second of sweep: 100 separates the two without depending on
    # how fast the sweep is
    assert ticks > 100, ticks


# -- examples ---------------------------------------------------------------


def test_quickstart_runs(tmp_path):
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "quickstart.py"), str(tmp_path)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert "Q_max" in p.stdout


def test_dask_sweep_equals_the_cli(tmp_path):
    pytest.importorskip("dask.distributed")
    out = tmp_path / "grid.csv"
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "dask_sweep.py"),
                        "--velocity", "60:80:20", "--wavelength", "0.06:0.08:0.02",
                        "--workers", "2", "--out", str(out)],
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr
    header, data = read_csv(out)
    assert len(data) == 4
    for row in data:
        rec = dict(zip(header, row))
        c = cli_json("run", "--velocity", repr(float(rec["velocity_m_per_s"])),
                     "--wavelength", repr(float(rec["wavelength_m"])))
        for k in ("q_max_n", "q_min_n", "steps", "loss_of_contact_fraction"):
            assert rec[k] == c[k], k


def test_quickstart_notebook_cells_run(tmp_path):
    nb = json.loads((ROOT / "examples" / "quickstart.ipynb").read_text())
    code = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")
    script = tmp_path / "nb.py"
    script.write_text("import matplotlib\nmatplotlib.use('Agg')\n" + code + "\n")
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr


def test_receptance_on_a_discrete_track_equals_the_cli(tmp_path):
    cfg = wr.Config.preset("ballasted-discrete")
    f = tmp_path / "d.toml"
    f.write_text(cfg.to_toml())
    r = wr.receptance(cfg, 0.0, [1000.0])
    c = cli_json("receptance", "--config", str(f), "--velocity", "0", "--freq", "1000")
    assert [r["rail"][0].real, r["rail"][0].imag] == c["points"][0]["rail"]
    t = wr.force_transfer(cfg, 0.0, [1000.0])["force_per_roughness"][0]
    assert [t.real, t.imag] == c["points"][0]["force_per_roughness"]
    with pytest.raises(wr.ParameterError) as e:
        wr.force_transfer(cfg, 30.0, [500.0])
    assert e.value.parameter == "velocity"
