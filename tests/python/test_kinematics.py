"""Kinematics from Python: analyze on a bundled trial matches the CLI's summary.json."""
import json
import subprocess

import numpy as np
import pytest

import undulate


def _without_provenance(summary):
    return {k: v for k, v in summary.items()
            if k not in ("undulate_version", "command_line", "parameters", "files", "created")}


@pytest.fixture(scope="module")
def lamprey(repo):
    return repo / "data" / "lamprey" / "lampreydata.csv", repo / "data" / "lamprey" / "trial.toml"


def test_analyze_matches_the_cli_summary(cli, lamprey, tmp_path):
    tracks, config = lamprey
    out = tmp_path / "analyze"
    subprocess.run([cli, "-q", "analyze", str(tracks), "--config", str(config), "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL)
    cli_summary = json.loads((out / "summary.json").read_text())
    analysis = undulate.analyze(tracks, config=config)
    for key, value in analysis.summary.items():
        assert key in cli_summary
        assert cli_summary[key] == value, key
    # every non-provenance key of the CLI's summary is in the Python one
    assert set(_without_provenance(cli_summary)) <= set(analysis.summary) | {"files"}
    assert analysis.xi == cli_summary["xi"]["value"]
    assert analysis.sigma == cli_summary["sigma"]["value"]
    # shape.csv's w1, w2 agree with the arrays
    lines = [l for l in (out / "shape.csv").read_text().splitlines() if not l.startswith("#")]
    names = lines[0].split(",")
    table = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    np.testing.assert_allclose(table[:, names.index("w1")], analysis.w1, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(table[:, names.index("w2")], analysis.w2, rtol=1e-9, atol=1e-12)


def test_arrays_give_the_same_analysis_as_the_file(lamprey):
    tracks_file, config = lamprey
    tracks = undulate.read_tracks(tracks_file, columns={"x": "mxmm", "y": "mymm"})
    assert tracks.points.shape == (len(tracks.frames), len(tracks.point_names), 2)
    assert tracks.format == "long-csv"
    from_file = undulate.analyze(tracks_file, config=config)
    from_tracks = undulate.analyze(tracks, config=config)
    from_array = undulate.analyze(tracks.points, config=config, frames=tracks.frames,
                                  point_names=tracks.point_names)
    for other in (from_tracks, from_array):
        assert other.summary["xi"] == from_file.summary["xi"]
        assert other.summary["sigma"] == from_file.summary["sigma"]
        np.testing.assert_array_equal(other.shape, from_file.shape)
    assert len(tracks.to_pandas()) == tracks.points.shape[0] * tracks.points.shape[1]


def test_read_tracks_then_analyze_arrays(lamprey):
    tracks_file, config = lamprey
    with pytest.raises(ValueError, match="x"):
        undulate.read_tracks(tracks_file)  # the lamprey file's x column is mxmm, not x
    analysis = undulate.analyze(tracks_file, config=config)
    assert analysis.shape.shape == (len(analysis.frames), 2)
    assert analysis.curvature.shape == (len(analysis.frames), len(analysis.s))
    assert analysis.direction in ("head_to_tail", "tail_to_head")
    assert analysis.coordination is None


def test_synthetic_wave_from_arrays():
    # a travelling serpenoid wave, head to tail, tracked at 21 points
    frames, n, fps, xi = 200, 21, 50.0, 1.0
    s = np.linspace(0, 1, n)
    t = np.arange(frames) / fps
    points = np.zeros((frames, n, 2))
    ds = 1.0 / (n - 1)
    for f in range(frames):
        kappa = 6.0 * np.sin(2 * np.pi * (xi * s - 1.0 * t[f]))
        theta = np.concatenate([[0.0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1]) * ds)])
        points[f, :, 0] = -np.concatenate([[0.0], np.cumsum(np.cos(theta[:-1]) * ds)])
        points[f, :, 1] = np.concatenate([[0.0], np.cumsum(np.sin(theta[:-1]) * ds)])
    analysis = undulate.analyze(points, fps=fps, tracks={"y_down": False})
    assert analysis.xi == pytest.approx(xi, abs=0.1)
    assert analysis.sigma > 0.8
    assert analysis.frequency_hz == pytest.approx(1.0, rel=0.05)
    assert analysis.to_pandas().shape[0] == frames


def test_plot_draws_the_cli_figures_from_python_results(cli, lamprey, tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import undulate.plot

    tracks, config = lamprey
    out = tmp_path / "cli"
    subprocess.run([cli, "-q", "analyze", str(tracks), "--config", str(config), "--out", str(out),
                    "--figures"], check=True, stdout=subprocess.DEVNULL)
    own = tmp_path / "python"
    own.mkdir()
    written = undulate.plot.analysis_figures(undulate.analyze(tracks, config=config), str(own))
    assert [p.split("/")[-1] for p in written] == ["curvature.png", "shape.png"]
    for name in ("curvature.png", "shape.png"):  # the same drawing code, the same bytes
        assert (own / name).read_bytes() == (out / name).read_bytes()
