"""Mechanics from Python: science.md §8's Purcell values, fields, gaits, sweeps."""
import json
import math
import subprocess

import numpy as np
import pytest

import undulate


def test_import_names():
    assert undulate.__version__
    for name in ("Model", "Field", "Gait", "analyze", "read_tracks", "sweep", "presets"):
        assert hasattr(undulate, name)
    assert "purcell-viscous" in {p.name for p in undulate.presets()}


def test_purcell_connection_at_the_straight_shape():
    model = undulate.Model.preset("purcell-viscous")
    a = model.connection([0.0, 0.0])
    expected = np.array([[0, 0], [1 / 18, 1 / 18], [7 / 27, -7 / 27]])
    assert a.shape == (3, 2)
    np.testing.assert_allclose(a, expected, atol=1e-12)


@pytest.mark.parametrize("k", [0.5, 2.0, 3.0])
def test_purcell_height_function_at_the_origin(k):
    model = undulate.Model.preset("purcell-viscous", substrate={"drag_ratio": k})
    h = model.height_function([0.0, 0.0])
    assert h.x == pytest.approx(5 * (k - 1) / 243, abs=1e-6)
    if k == 2.0:
        assert abs(h.x - 0.0205761) < 1e-7  # science.md §8; GSP's grid gets 0.02031
    np.testing.assert_allclose(h.total, h.exterior_derivative + h.bracket, atol=1e-15)


def test_overrides_as_set_and_sections_agree():
    a = undulate.Model.preset("purcell-viscous", set={"substrate.drag_ratio": 3})
    b = undulate.Model.preset("purcell-viscous", substrate={"drag_ratio": 3})
    c = undulate.Model.preset("purcell-viscous", set=["substrate.drag_ratio=3"])
    assert a.parameters == b.parameters == c.parameters
    assert a.parameters["substrate"]["drag_ratio"] == 3


def test_model_from_toml_and_from_dict_match_the_preset():
    preset = next(p for p in undulate.presets() if p.name == "purcell-viscous")
    from_text = undulate.Model.from_toml(preset.toml)
    from_dict = undulate.Model.from_dict({
        "name": "purcell-viscous",
        "body": {"kind": "chain", "links": 3, "lengths": [1.0, 1.0, 1.0], "points_per_link": 2,
                 "frame": "link-centre", "frame_link": 2},
        "substrate": {"law": "viscous", "drag_ratio": 2.0},
        "field": {"r1": [-2.0, 2.0], "r2": [-2.0, 2.0], "points": 51},
    })
    a = undulate.Model.preset("purcell-viscous").connection([0.3, -0.2])
    np.testing.assert_allclose(from_text.connection([0.3, -0.2]), a, atol=1e-15)
    np.testing.assert_allclose(from_dict.connection([0.3, -0.2]), a, atol=1e-15)
    assert from_dict.parameters == from_text.parameters


def test_field_arrays_on_the_grid():
    model = undulate.Model.preset("purcell-viscous")
    field = model.field(11, r1=(-1, 1), r2=(-1, 1))
    assert field.r1.shape == (11,) and field.r2.shape == (11,)
    assert field.connection.shape == (11, 11, 3, 2)
    assert field.height.shape == (11, 11, 3)
    assert field.tipover.dtype == bool
    i = j = 5  # r = (0, 0)
    assert field.r1[i] == pytest.approx(0) and field.r2[j] == pytest.approx(0)
    assert field.height[i, j, 0] == pytest.approx(5 / 243, abs=1e-6)
    # [i, j] is r = (r1[i], r2[j]): the same as the point solve
    np.testing.assert_allclose(field.connection[2, 7], model.connection([field.r1[2], field.r2[7]]),
                               atol=1e-12)
    assert field.summary["grid"]["points"] == [11, 11]


def test_field_discretisation_matches_the_cli_field_json(cli, tmp_path):
    # A backbone: A and H recomputed with twice the elements on the subgrid, as field.json has it.
    out = tmp_path / "field"
    done = subprocess.run([cli, "-q", "field", "serpenoid-viscous", "--grid", "5", "--set",
                           "body.elements=8", "--out", str(out)], check=True,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    assert "warning: H changes by" in done.stderr  # the CLI's warning; Python's is a UserWarning
    expected = json.loads((out / "field.json").read_text())["discretisation"]
    with pytest.warns(UserWarning, match=r"H changes by .* % of its largest value between 8 and "
                                         r"16 body elements.*raise body.elements"):
        field = undulate.Model.preset("serpenoid-viscous", body={"elements": 8}).field(5)
    assert field.discretisation == field.summary["discretisation"] == expected
    assert expected["elements"] == 8 and expected["refined_elements"] == 16
    assert expected["points"] == 25 and expected["converged"] is False
    # The same model from its text: the refined model is read from that text, not a file.
    preset = next(p for p in undulate.presets() if p.name == "serpenoid-viscous")
    with pytest.warns(UserWarning):
        from_text = undulate.Model.from_toml(preset.toml, body={"elements": 8}).field(5)
    assert from_text.discretisation == expected


def test_field_discretisation_of_a_link_chain_and_turned_off():
    model = undulate.Model.preset("purcell-viscous")
    field = model.field(5)
    assert set(field.discretisation) == {"method"}
    assert field.discretisation["method"].startswith("none: the trunk is a chain of straight links")
    off = model.field(5, discretisation=False)
    assert off.discretisation is None and "discretisation" not in off.summary


def test_field_discretisation_of_a_preset_never_reads_a_file_of_its_name(tmp_path, monkeypatch):
    # A chain model in a file called like a backbone preset: the preset is refined, not the file.
    monkeypatch.chdir(tmp_path)
    purcell = next(p for p in undulate.presets() if p.name == "purcell-viscous")
    (tmp_path / "serpenoid-viscous").write_text(purcell.toml)
    with pytest.warns(UserWarning):
        field = undulate.Model.preset("serpenoid-viscous", body={"elements": 8}).field(5)
    assert field.discretisation["refined_elements"] == 16


def test_small_circle_moves_by_pi_r2_hx():
    model = undulate.Model.preset("purcell-viscous")
    r = 0.1
    result = model.gait(f"circle:r={r}", steps=200)
    assert result.exact[0] == pytest.approx(math.pi * r * r * 5 / 243, rel=0.02)
    assert result.stokes is not None
    assert result.summary["displacement"]["exact"]["x"] == result.exact[0]


def test_gait_objects():
    g = undulate.Gait.ellipse(1.0, 0.5, angle=30, clockwise=True)
    assert g.signed_area() == pytest.approx(-math.pi * 0.5)
    assert g.shape(np.linspace(0, 1, 5)).shape == (5, 2)
    f = undulate.Gait.fourier([0, 0], [[1], [0]], [[0], [1]])
    assert f.signed_area() == pytest.approx(math.pi)
    loop = undulate.Model.preset("purcell-viscous").loop("circle:r=0.5", samples=20)
    assert loop["phi"].shape == (21,)


def test_sweep_into_a_structured_result():
    result = undulate.sweep("purcell-viscous", "circle:r=0.5",
                            {"substrate.drag_ratio": [1.0, 2.0, 3.0]}, steps=100)
    assert len(result) == 3
    assert list(result.columns[:2]) == ["substrate.drag_ratio", "exact_x"]
    assert (result["status"] == "ok").all()
    assert abs(result["exact_x"][0]) < 1e-9  # isotropic drag: no net motion
    assert result.best()["substrate.drag_ratio"] == 3.0


def test_sweep_of_a_model_built_from_text_and_a_gait_field():
    preset = next(p for p in undulate.presets() if p.name == "purcell-viscous")
    model = undulate.Model.from_toml(preset.toml, substrate={"drag_ratio": 3})
    result = undulate.sweep(model, "circle:r=0.5", {"r": [0.25, 0.5]}, steps=100)
    assert result["exact_x"][1] > result["exact_x"][0] > 0


def test_sweep_of_model_keys_takes_a_fitted_gait_and_gait_fields_need_a_spec():
    circle = undulate.Gait.parse("circle:r=0.5")
    fitted = undulate.Gait.fourier(circle._core.offset, [[0.5], [0.0]], [[0.0], [0.5]])
    keys = undulate.sweep("purcell-viscous", fitted, {"substrate.drag_ratio": [2.0]}, steps=100)
    spec = undulate.sweep("purcell-viscous", circle, {"substrate.drag_ratio": [2.0]}, steps=100)
    assert keys.ok.all()
    assert keys["exact_x"][0] == pytest.approx(spec["exact_x"][0], rel=1e-9)
    with pytest.raises(ValueError, match="gait field can only be varied on a gait SPEC"):
        undulate.sweep("purcell-viscous", fitted, {"r": [0.5]})


def test_preset_is_the_builtin_model_even_beside_a_file_of_that_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "purcell-viscous").write_text('name = "impostor"\n')
    model = undulate.Model.preset("purcell-viscous")
    assert model.name == "purcell-viscous"
    assert np.array_equal(model.connection([0.3, -0.2]),
                          undulate.Model.from_toml(undulate.presets()[0].toml)
                          .connection([0.3, -0.2]))
    with pytest.raises(ValueError, match="no-such: no such preset"):
        undulate.Model.preset("no-such")
