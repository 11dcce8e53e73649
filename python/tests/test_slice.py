"""slice(): input conversions, results, errors, progress, cancellation."""

import _thread
import re
import signal
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import mlsslice


def sphere(n=3000):
    """A unit sphere on a Fibonacci lattice: points, and its exact normals."""
    i = np.arange(n)
    z = 1 - (2 * i + 1) / n
    r = np.sqrt(1 - z * z)
    t = np.pi * (3 - np.sqrt(5)) * i
    p = np.stack([r * np.cos(t), r * np.sin(t), z], axis=1)
    return p, p.copy()


def test_layers_and_contours():
    p, n = sphere()
    result = mlsslice.slice(p, n, uniform=0.25)
    layers = result.layers
    assert len(layers) == len(result) == 8
    first = layers[0]
    assert first.index == 0 and first.thickness == pytest.approx(0.25)
    assert first.bottom < first.slice_height < first.top
    c = first.contours[0]
    assert c.closed and not c.hole
    assert c.points.dtype == np.float64 and c.points.shape[1] == 3
    assert result.stats["layers"] == 8
    assert result.process == "contours" and result.toolpaths is None


def layers_json(*args, **kwargs):
    """The JSON document of a slice, without its wall-clock times."""
    return re.sub(r'"seconds":\{[^}]*\}', "", mlsslice.slice(*args, **kwargs).to_json())


def test_float32_and_any_memory_order_give_the_same_layers():
    p, n = sphere()
    p32 = p.astype(np.float32)
    base = layers_json(p32.astype(np.float64), n, uniform=0.25)
    assert layers_json(p32, n, uniform=0.25) == base
    fortran = np.asfortranarray(p32)
    assert not fortran.flags.c_contiguous
    assert layers_json(fortran, n, uniform=0.25) == base
    strided = np.zeros((len(p), 6), np.float32)
    strided[:, ::2] = p32
    assert layers_json(strided[:, ::2], n, uniform=0.25) == base
    # A list of lists works too.
    assert len(mlsslice.slice(p.tolist(), n.tolist(), uniform=0.5).layers) == 4


def test_fdm_toolpaths_and_formats(tmp_path):
    p, n = sphere()
    result = mlsslice.slice(p, n, cusp=0.02, units_mm=20, process="fdm", infill=0.15)
    assert result.process == "fdm"
    assert result.toolpaths and "fill" in result.toolpaths[len(result.toolpaths) // 2]
    result.write(tmp_path / "ball.gcode")
    assert b";TYPE:WALL-OUTER" in (tmp_path / "ball.gcode").read_bytes()
    for fmt in ("cli", "cli-binary", "svg"):
        result.write(tmp_path / "ball.x", format=fmt)
        assert (tmp_path / "ball.x").stat().st_size > 0
    with pytest.raises(mlsslice.Error):
        result.to_json()  # JSON holds contours, not toolpaths
    with pytest.raises(mlsslice.Error) as e:
        result.write(tmp_path / "ball.x", format="stl")
    assert e.value.field == "format"


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(cusp=-1.0), "cusp"),
        (dict(infill=1.5, process="fdm"), "infill"),
        (dict(hole_weight=2.0), "hole_weight"),
        (dict(threads=0), "threads"),
        (dict(h=-1.0), "h"),
        (dict(containment="sideways"), "containment"),
        (dict(seam="left", process="fdm"), "seam"),
        (dict(axis=(0, 0, 0)), "axis"),
        (dict(units_mm=-3), "units_mm"),
        (dict(nozzle="wide", process="fdm"), "nozzle"),
    ],
)
def test_a_bad_value_names_its_keyword(kwargs, field):
    p, n = sphere(500)
    with pytest.raises(mlsslice.Error) as e:
        mlsslice.slice(p, n, **kwargs)
    assert isinstance(e.value, ValueError)
    assert e.value.field == field, str(e.value)


def test_unknown_option_and_bad_process():
    p, n = sphere(500)
    with pytest.raises(mlsslice.Error) as e:
        mlsslice.slice(p, n, infil=0.3)
    assert e.value.field == "infil" and "infill" in str(e.value)
    with pytest.raises(mlsslice.Error) as e:
        mlsslice.slice(p, n, process="cnc")
    assert e.value.field == "process" and "fdm" in str(e.value)


def test_bad_points():
    p, n = sphere(500)
    bad = p.copy()
    bad[7, 1] = np.nan
    for points, field in [(bad, "points"), (np.zeros((0, 3)), "points"),
                          (np.zeros((10, 2)), "points"), ("abc", "points")]:
        with pytest.raises(mlsslice.Error) as e:
            mlsslice.slice(points)
        assert e.value.field == field, str(e.value)
    with pytest.raises(mlsslice.Error) as e:
        mlsslice.slice(p, n[:10])
    assert e.value.field == "normals"
    assert mlsslice.Error("made by hand").field is None


def test_progress_is_called():
    p, n = sphere()
    seen = []
    mlsslice.slice(p, n, cusp=0.01, progress=lambda s, d, t: seen.append((s, d, t)))
    stages = [s for s, _, _ in seen]
    assert stages[0] == "read" and "contours" in stages
    done = [(d, t) for s, d, t in seen if s == "contours"]
    assert done[-1][0] == done[-1][1] > 0  # every layer counted


def test_an_error_in_the_callback_stops_the_slice():
    p, n = sphere()

    def boom(stage, done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        mlsslice.slice(p, n, cusp=0.01, progress=boom)


def test_a_notice_is_a_warning():
    p, n = sphere(1000)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        mlsslice.slice(p * 0.05, n, process="slm")  # a 0.1 mm part: in metres?
    assert any("units" in str(x.message) and x.category is mlsslice.SliceWarning for x in w)


@pytest.mark.parametrize("how", ["interrupt_main", "SIGINT"])
def test_ctrl_c_interrupts_a_slow_slice(how):
    cloud = mlsslice.read("synth:sphere:200000")
    fired = []

    def ctrl_c():
        fired.append(time.monotonic())
        if how == "SIGINT":
            signal.raise_signal(signal.SIGINT)  # a real signal, as a terminal sends it
        else:
            _thread.interrupt_main()

    timer = threading.Timer(1.0, ctrl_c)
    t = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            # Tens of seconds of work uninterrupted.
            mlsslice.slice(cloud.points, cloud.normals, cusp=0.0005, containment="excess",
                           restack="all")
            pytest.fail(f"the slice finished in {time.monotonic() - t:.1f} s, before Ctrl-C")
    finally:
        timer.cancel()
    latency = time.monotonic() - fired[0]
    assert latency < 1.5, f"KeyboardInterrupt came {latency:.2f} s after Ctrl-C"
    # The module still works after an interrupt.
    p, n = sphere(500)
    assert len(mlsslice.slice(p, n, uniform=0.5).layers) == 4



def test_a_prusaslicer_config_sets_the_machine(tmp_path):
    """`config=` reads a PrusaSlicer .ini as the binary's --config: its temperatures and
    start script reach the G-code, a keyword wins over it, and what has no meaning here is
    one warning."""
    ini = Path(__file__).resolve().parents[2] / "crates/slicer-cli/tests/data/prusa_mk3s.ini"
    p, n = sphere()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        s = mlsslice.slice(p, n, units_mm=20, process="fdm", config=str(ini),
                           bed_temperature=70)
    assert any("avoid_crossing_perimeters" in str(w.message) for w in caught)
    out = tmp_path / "c.gcode"
    s.write(str(out))
    g = out.read_text()
    assert 'M862.3 P "MK3S"' in g
    assert "M104 S210 ; set extruder temp" in g
    assert "M190 S70 ; wait for bed temp" in g
    with pytest.raises(mlsslice.Error) as e:
        bad = tmp_path / "bad.ini"
        bad.write_text("nozzle_diameter = 0.4\nnot a setting\n")
        mlsslice.slice(p, n, units_mm=20, process="fdm", config=str(bad))
    assert "line 2" in str(e.value)
