"""The Python package against the CLI (bit for bit), its errors, threads,
interruption and memory."""

import json
import os
import resource
import signal
import threading

import numpy as np
import pytest

import trackdyn as td

EX2 = "newton-clark-1979"
SHORT = ["run.duration_s=0.03"]


def npy_bytes(path):
    with open(path, "rb") as f:
        return f.read()


# --- the same numbers as the CLI -------------------------------------------


def test_run_equals_the_cli_bit_for_bit(cli, analyses, tmp_path):
    path = analyses / f"{EX2}.toml"
    cli("run", str(path), "--set", SHORT[0], "--quiet", "--out", str(tmp_path / "cli"))
    r = td.run(path, set=SHORT)
    cli_hist = np.load(tmp_path / "cli" / "history.npy")
    # In memory: every value the CLI wrote, to the bit.
    assert r.history_array.shape == cli_hist.shape
    assert np.array_equal(r.history_array, cli_hist)
    head = (tmp_path / "cli" / "history.csv").read_text().splitlines()[0].split(",")
    assert r.columns == head
    assert np.array_equal(r["contact_force_n_w4"], cli_hist[:, head.index("contact_force_n_w4")])
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert r.summary == cli_summary
    # Written: the CLI's files, byte for byte (run.json names the command).
    w = td.run(path, set=SHORT, out=tmp_path / "py")
    assert w.path is not None
    for name in ["history.npy", "history.csv", "summary.json", "scenario.toml", "contact_force.svg"]:
        a, b = tmp_path / "cli" / name, tmp_path / "py" / name
        if name == "scenario.toml":
            # The header names where the scenario came from: the same file.
            assert a.read_text() == b.read_text()
        else:
            assert npy_bytes(a) == npy_bytes(b), name


def test_a_dict_scenario_runs_as_its_file(analyses):
    sc = td.Scenario.load(analyses / f"{EX2}.toml", SHORT)
    again = td.Scenario.from_dict(sc.to_dict())
    a, b = td.run(sc), td.run(again)
    assert np.array_equal(a.history_array, b.history_array)
    assert td.Scenario.from_toml(sc.to_toml()).to_dict() == sc.to_dict()
    assert sc.with_set(["run.speed_kmh=60"]).to_dict()["run"]["speed_kmh"] == 60.0
    # None leaves a key to its default.
    d = sc.to_dict()
    d["run"]["dt_s"] = None
    assert td.Scenario.from_dict(d).to_dict()["run"]["dt_s"] == 2e-5


def test_modes_equal_the_cli(cli, analyses, tmp_path):
    path = analyses / f"{EX2}.toml"
    cli("modes", str(path), "--quiet", "--out", str(tmp_path / "cli"))
    m = td.modes(path, out=tmp_path / "py")
    for name in ["modes.npy", "modes.csv", "modes.json"]:
        assert npy_bytes(tmp_path / "cli" / name) == npy_bytes(tmp_path / "py" / name), name
    csv = (tmp_path / "cli" / "modes.csv").read_text().splitlines()
    assert len(m["frequency_hz"]) == len(csv) - 1
    assert m["label"][0] == csv[1].split(",")[3]
    # modes.npy holds the table's printed digits (6 decimals).
    table = np.load(tmp_path / "cli" / "modes.npy")
    assert np.array_equal(np.round(m["frequency_hz"], 6), table["frequency_hz"])
    assert list(table["label"]) == m["label"]
    mem = td.modes(path)
    assert np.array_equal(mem["frequency_hz"], m["frequency_hz"])
    assert mem["kinetic"].shape == (len(m["label"]), len(m["kinetic_groups"]))


def test_receptance_equals_the_cli(cli, analyses, tmp_path):
    path = analyses / f"{EX2}.toml"
    args = ["--points", "200"]
    cli("receptance", str(path), *args, "--quiet", "--out", str(tmp_path / "cli"))
    r = td.receptance(path, tmp_path / "py", points=200)
    assert npy_bytes(tmp_path / "cli" / "receptance.npy") == npy_bytes(tmp_path / "py" / "receptance.npy")
    table = r.pop("table")
    assert r == {**json.loads((tmp_path / "cli" / "receptance.json").read_text()), "path": str(tmp_path / "py")}
    cli_table = np.load(tmp_path / "cli" / "receptance.npy")
    first = next(iter(table.values())) if isinstance(table, dict) else table[cli_table.dtype.names[0]]
    assert len(first) == 200


def test_montecarlo_equals_the_cli_on_any_thread_count(cli, analyses, tmp_path):
    path = analyses / "rough-track-fra4.toml"
    set_ = ["run.distance_m=4"]
    cli("montecarlo", str(path), "--runs", "3", "--set", set_[0], "--quiet", "--out", str(tmp_path / "cli"))
    one = td.montecarlo(path, tmp_path / "py1", 3, set=set_, threads=1)
    two = td.montecarlo(path, tmp_path / "py2", 3, set=set_, threads=2)
    for name in ["runs.npy", "stats.json"]:
        ref = npy_bytes(tmp_path / "cli" / name)
        assert npy_bytes(tmp_path / "py1" / name) == ref, name
        assert npy_bytes(tmp_path / "py2" / name) == ref, name
    assert np.array_equal(one.pop("table"), np.load(tmp_path / "cli" / "runs.npy"))
    two.pop("table")
    one.pop("path"), two.pop("path")
    assert one == two


# --- errors ------------------------------------------------------------------


def test_errors_name_the_field(analyses, tmp_path):
    path = analyses / f"{EX2}.toml"
    with pytest.raises(td.ScenarioError) as e:
        td.Scenario.load(path, ["run.speeed_kmh=80"])
    assert "speeed_kmh" in str(e.value)
    with pytest.raises(td.InvalidValueError) as e:
        td.Scenario.load(path, ["run.speed_kmh=-5"])
    assert e.value.field == "run.speed_kmh" and float(e.value.value) == -5.0
    assert "run.speed_kmh" in str(e.value) and e.value.rule
    with pytest.raises(td.ScenarioError) as e:
        td.Scenario.load(tmp_path / "missing.toml")
    assert "missing.toml" in str(e.value)
    assert issubclass(td.InvalidValueError, td.TrackdynError)
    with pytest.raises(TypeError):
        td.scenario(42)


HOSTILE = [
    {"run": 5},
    {"run": {"speed_kmh": float("nan")}},
    {"run": {"speed_kmh": float("inf")}},
    {"run": {"speed_kmh": 10**30}},
    {"run": {"speed_kmh": "fast"}},
    {"track": {"sleepers": 10**9}},
    {"wagon": {"body_mass_kg": -1.0}},
    {1: 2},
    {"run": {"speed_kmh": object()}},
    {"a" * 10000: {}},
]


def nested(depth):
    d = {}
    for _ in range(depth):
        d = {"x": d}
    return d


@pytest.mark.parametrize("hostile", HOSTILE + [nested(100)], ids=range(len(HOSTILE) + 1))
def test_a_hostile_dict_raises_never_crashes(analyses, hostile):
    base = td.Scenario.load(analyses / f"{EX2}.toml", SHORT).to_dict()
    for key, value in hostile.items():
        d = dict(base)
        if isinstance(key, str) and isinstance(value, dict) and isinstance(base.get(key), dict):
            d[key] = {**base[key], **value}
        else:
            d[key] = value
        with pytest.raises(td.TrackdynError):
            sc = td.Scenario.from_dict(d)
            td.run(sc, max_steps=1e6, max_memory="2GiB")


def test_hostile_values_by_hypothesis(analyses):
    hyp = pytest.importorskip("hypothesis")
    st = hyp.strategies
    base = td.Scenario.load(analyses / f"{EX2}.toml", SHORT).to_dict()

    @hyp.settings(max_examples=60, deadline=None, derandomize=True)
    @hyp.given(
        st.sampled_from(sorted(base["run"].keys())),
        st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(), st.text(max_size=5), st.none()),
    )
    def check(key, value):
        d = {**base, "run": {**base["run"], key: value}}
        try:
            td.run(td.Scenario.from_dict(d), max_steps=2e4, max_memory="2GiB")
        except td.TrackdynError:
            pass

    check()


# --- threads, interruption, memory -------------------------------------------


def test_two_threads_give_the_sequential_results(analyses):
    a = td.Scenario.load(analyses / f"{EX2}.toml", SHORT)
    b = td.Scenario.load(analyses / "zhai-1996.toml", ["run.duration_s=0.03"])
    seq = [td.run(a).history_array, td.run(b).history_array]
    out = [None, None]

    def go(k, sc):
        out[k] = td.run(sc).history_array

    ts = [threading.Thread(target=go, args=(0, a)), threading.Thread(target=go, args=(1, b))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert np.array_equal(out[0], seq[0]) and np.array_equal(out[1], seq[1])


def test_a_callback_reports_progress_and_stops_the_run(analyses, tmp_path):
    seen = []

    def cb(step, steps, t):
        seen.append((step, steps, t))
        return step < steps // 2

    with pytest.raises(td.Interrupted):
        td.run(analyses / f"{EX2}.toml", set=SHORT, callback=cb, out=tmp_path / "out")
    assert not (tmp_path / "out").exists()  # nothing published
    steps = seen[0][1]
    assert seen[0][0] == 0 and seen[-1][0] >= steps // 2 and seen[-1][0] < steps


def test_ctrl_c_interrupts_a_long_run(analyses):
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        td.run(analyses / "rough-track-fra4.toml", set=["run.distance_m=2000"])
    timer.cancel()


def test_a_long_window_run_keeps_memory_bounded(analyses):
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    r = td.run(analyses / "rough-track-fra4.toml", set=["run.distance_m=1000"])
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    # 2.25 million steps, 225 000 rows recorded: the in-memory history keeps
    # at most 2^17 rows (every other row beyond), ~47 MB of 45 columns.
    assert r.history_array.shape[0] <= 1 << 17
    assert (after - before) * 1024 < 400e6, (before, after)
    assert r.summary["steps"] > 2_000_000


def test_schema_lists_every_key():
    text = td.schema()
    assert "run.speed_kmh" in text
    assert isinstance(td.schema(json=True), dict)


def test_spectrum_equals_the_cli_from_a_scenario_and_from_a_run(cli, analyses, tmp_path):
    path = analyses / "rough-track-fra4.toml"
    set_ = ["run.distance_m=40"]
    cli("spectrum", str(path), "--set", set_[0], "--quiet", "--out", str(tmp_path / "cli"))
    s = td.spectrum(path, tmp_path / "py", set=set_)
    for name in ["spectrum.npy", "bands.npy", "spectrum.json"]:
        assert npy_bytes(tmp_path / "cli" / name) == npy_bytes(tmp_path / "py" / name), name
    assert s["signals"] == json.loads((tmp_path / "cli" / "spectrum.json").read_text())["signals"]
    # From a finished run (anti-aliased: a decimated history must be), as
    # `trackdyn spectrum --from`.
    aa = set_ + ["output.anti_alias=true"]
    cli("run", str(path), "--set", aa[0], "--set", aa[1], "--quiet", "--out", str(tmp_path / "cli-run"))
    cli("spectrum", "--from", str(tmp_path / "cli-run"), "--quiet", "--out", str(tmp_path / "cli-from"))
    r = td.run(path, set=aa, out=tmp_path / "run")
    f = td.spectrum(None, tmp_path / "from", from_run=r)
    assert npy_bytes(tmp_path / "from" / "spectrum.npy") == npy_bytes(tmp_path / "cli-from" / "spectrum.npy")
    assert [x["signal"] for x in f["signals"]] == [x["signal"] for x in s["signals"]]


def test_roughness_equals_the_cli_and_its_target(cli, tmp_path):
    cli("roughness", "--spectrum", "fra4", "--band-m", "1.5:30", "--length-m", "500", "--quiet", "--out", str(tmp_path / "cli"))
    r = td.roughness("fra4", band_m=(1.5, 30.0), length_m=500.0, out=tmp_path / "py")
    for name in ["profile.npy", "summary.json"]:
        if (tmp_path / "cli" / name).exists():
            assert npy_bytes(tmp_path / "cli" / name) == npy_bytes(tmp_path / "py" / name), name
    ref = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert r["summary"] == {**ref, "path": str(tmp_path / "py")}
    # The profile's variance against the target's integral over the band
    # (σ² = ∫ S dΩ): within the statistical scatter of one 500 m draw.
    z, w, s = r["depth_m"], r["wavenumber_rad_per_m"], r["target_psd_m2_per_rad_per_m"]
    band = (w >= 2 * np.pi / 30.0) & (w <= 2 * np.pi / 1.5)
    target = np.trapezoid(s[band], w[band]) if hasattr(np, "trapezoid") else np.trapz(s[band], w[band])
    assert abs(np.var(z) / target - 1.0) < 0.3, (np.var(z), target)
    assert r["x_m"][1] - r["x_m"][0] == pytest.approx(0.05)


def test_provenance_names_the_scenario(analyses):
    sc = td.Scenario.load(analyses / f"{EX2}.toml", SHORT)
    p = sc.provenance()
    assert p["tool"] == "trackdyn" and p["overrides"] == SHORT
    r = td.run(sc)
    assert r.provenance["overrides"] == SHORT and r.provenance["wheels"] == p["wheels"]


def test_sweep_equals_the_cli(cli, analyses, tmp_path):
    path = analyses / "zhai-1996.toml"
    vary = "run.speed_kmh=40:80:20"
    cli("sweep", str(path), "--vary", vary, "--set", "run.duration_s=0.05", "--quiet", "--out", str(tmp_path / "cli"))
    s = td.sweep(path, tmp_path / "py", [vary], set=["run.duration_s=0.05"], threads=2)
    for name in ["sweep.npy", "sweep.csv", "sweep.json"]:
        assert npy_bytes(tmp_path / "cli" / name) == npy_bytes(tmp_path / "py" / name), name
    assert list(s["table"]["run.speed_kmh"]) == [40.0, 60.0, 80.0]


def test_without_out_the_tables_come_back_and_nothing_stays(analyses, tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    import tempfile

    tempfile.tempdir = None
    r = td.receptance(analyses / f"{EX2}.toml", points=50)
    assert r["path"] is None and r["table"] is not None
    m = td.montecarlo(analyses / "rough-track-fra4.toml", None, 2, set=["run.distance_m=3"])
    assert m["path"] is None and len(m["table"]) == 2
    assert list(tmp_path.iterdir()) == []
    tempfile.tempdir = None
