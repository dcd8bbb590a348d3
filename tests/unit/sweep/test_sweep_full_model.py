"""Sweeps of the full 3-D model: the configuration hash resolves the 3-D vehicle (a custom
full-vehicle YAML too), the full-model KPI columns, NaN for the vertical model, the report."""

import html as htmllib
import json
import math

import numpy as np
import pytest
import xarray as xr
import yaml

from railregen.config.scenario import scenario_from_dict
from railregen.sweep import run_sweep
from railregen.sweep.report import write_sweep_report
from railregen.sweep.spec import config_hash, sweep_from_dict
from railregen.sweep.store import FULL_MODEL_COLUMNS, KPI_COLUMNS, kpi_values


def _vehicle_yaml(tmp_path, name, **changes):
    from importlib import resources

    data = yaml.safe_load((resources.files("railregen.config") / "presets" / "vehicles"
                           / "crh380a-full.yaml").read_text())
    data.update(name=name, **changes)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_config_hash_of_a_custom_full_vehicle(tmp_path):
    base = {"model": "full", "length": 300, "run_in": 20, "irregularity_scale": 0.2}
    preset = scenario_from_dict({**base, "vehicle": "crh380a"})
    same = _vehicle_yaml(tmp_path, "crh380a-full")
    heavier = _vehicle_yaml(tmp_path, "heavier", carbody_mass=40000.0)
    h_preset = config_hash(preset)
    # the preset's content in a file: the same vehicle, the same run (the file's name aside)
    h_same = config_hash(scenario_from_dict({**base, "vehicle": str(same)}))
    h_heavy = config_hash(scenario_from_dict({**base, "vehicle": str(heavier)}))
    assert len({h_preset, h_heavy}) == 2 and len(h_same) == len(h_preset)
    # an edited file is a new run
    heavier2 = _vehicle_yaml(tmp_path, "heavier", carbody_mass=41000.0)
    assert config_hash(scenario_from_dict({**base, "vehicle": str(heavier2)})) != h_heavy


def test_config_hash_of_a_curve_file(tmp_path):
    curve = tmp_path / "curve.yaml"
    seg = [{"type": "straight", "length": 500}, {"type": "transition", "length": 380},
           {"type": "curve", "length": 1000, "radius": 3000, "cant": 0.15,
            "direction": "left"}]
    curve.write_text(yaml.safe_dump({"segments": seg}))
    sc = scenario_from_dict({"model": "full", "curve": str(curve)})
    h1 = config_hash(sc)
    seg[2]["radius"] = 4000
    curve.write_text(yaml.safe_dump({"segments": seg}))
    assert config_hash(sc) != h1


@pytest.fixture(scope="module")
def full_sweep(tmp_path_factory):
    """Two points of the full model: the preset and a custom full-vehicle YAML beside the
    sweep (relative path), 300 km/h, 430 m after 20 m (one 5 s N_MV window)."""
    tmp = tmp_path_factory.mktemp("full_sweep")
    _vehicle_yaml(tmp, "heavier", carbody_mass=40000.0)
    spec = sweep_from_dict({
        "name": "full model, two vehicles",
        "base": {"model": "full", "speed_kmh": 300, "length": 430, "run_in": 20,
                 "irregularity_scale": 0.3, "seed": 4, "curve": "straight"},
        "axes": {"vehicle": ["crh380a", "heavier.yaml"]}}, base_dir=tmp)
    out = tmp / "sweep"
    result = run_sweep(spec, out, workers=0, progress=False)
    return out, result


def test_full_model_kpi_columns(full_sweep):
    out, result = full_sweep
    t = result.table
    assert list(t.columns[-len(FULL_MODEL_COLUMNS):]) == list(FULL_MODEL_COLUMNS)
    assert (t["status"] == "ok").all() and len(t) == 2
    assert t["vehicle"].tolist() == ["crh380a", str(out.parent / "heavier.yaml")]
    for _, row in t.iterrows():
        s = json.loads((out / "runs" / f"{row['run']}.json").read_text())
        assert s["model"] == "full"
        # from the Dataset with numpy (second method)
        with xr.open_dataset(out / "runs" / f"{row['run']}.nc", engine="h5netcdf") as ds:
            w = ds["time"].values >= ds.attrs["evaluation_start_s"] - 1e-12
            tg = ds["wheel_t_gamma"].values[w]
            yq = np.abs(ds["wheel_lateral_force"].values[w] / ds["wheel_load"].values[w])
            ay = ds["carbody_acceleration_y_centre"].values[w]
        assert row["t_gamma_rms_N"] == pytest.approx(np.sqrt((tg**2).mean(axis=0)).mean(),
                                                     rel=1e-12)
        assert row["max_Y_over_Q"] == pytest.approx(yq.max(), rel=1e-9)
        assert row["carbody_rms_acceleration_y_m_s2"] == pytest.approx(ay.std(), rel=1e-12)
        assert row["nmv"] == pytest.approx(s["comfort"]["positions"]["centre"]["nmv"])
        # the secondary columns are the 4 vertical secondary dampers, not the 3-D model's
        # secondary_lateral.* ones: from the NetCDF's integrated energies (second method)
        with xr.open_dataset(out / "runs" / f"{row['run']}.nc", engine="h5netcdf") as ds:
            names = [str(n) for n in ds["damper"].values]
            ev = ds.sel(time=ds["time"] >= ds.attrs["evaluation_start_s"] - 1e-12)
            e_in = ev["damper_energy_power_in"].values
            dt = float(ev["time"][-1] - ev["time"][0])
        vert = [i for i, n in enumerate(names) if n.startswith("secondary.")]
        assert len(vert) == 4 and any(n.startswith("secondary_lateral.") for n in names)
        assert row["secondary_mean_input_power_W"] == pytest.approx(
            np.mean((e_in[-1, vert] - e_in[0, vert]) / dt), rel=1e-6)
        # EN 12299 scale: a smooth ride on a lightly irregular straight
        assert 0.05 < row["nmv"] < 2.5 and 0 < row["max_Y_over_Q"] < 0.8
    # the heavier carbody (same suspension) is a different run with a different response
    assert t["run"].nunique() == 2
    assert t["carbody_rms_acceleration_z_m_s2"].iloc[0] != \
        t["carbody_rms_acceleration_z_m_s2"].iloc[1]


def test_second_sweep_skips_both(full_sweep):
    out, first = full_sweep
    spec = json.loads((out / "sweep.json").read_text())
    again = run_sweep(sweep_from_dict({"name": spec["name"], "base": spec["base"],
                                       "axes": spec["axis_values"]}), out, workers=0,
                      progress=False)
    assert len(again.executed) == 0 and len(again.skipped) == 2


def test_vertical_runs_have_nan_full_model_kpis(full_sweep):
    out, result = full_sweep
    s = json.loads((out / "runs" / f"{result.table['run'].iloc[0]}.json").read_text())
    vertical = {**s, "model": None}
    vertical.pop("model")
    k = kpi_values(vertical)
    assert all(math.isnan(k[c]) for c in FULL_MODEL_COLUMNS)
    assert set(FULL_MODEL_COLUMNS) <= set(KPI_COLUMNS)


def test_report_shows_the_full_model_columns(full_sweep):
    out, _ = full_sweep
    text = write_sweep_report(out).read_text()
    comfort = text.split("<h2>Ride comfort</h2>")[1].split("<h2>")[0]
    for header in ("N_MV (x, y, z)", "Tγ RMS, mean of wheels (N)", "max |Y/Q|",
                   "carbody RMS a_y (m/s²)"):
        assert f"<th>{htmllib.escape(header)}</th>" in comfort


def test_vehicle_axis_of_the_full_model():
    """A ``vehicle.<field>`` axis of a full-model sweep expands the 3-D preset (crh380a ->
    crh380a-full), so 3-D-only fields are axes; the point's scenario keeps every field of the
    3-D vehicle through its JSON (the configuration the results carry)."""
    from railregen.config.full_vehicle import FullVehicleConfig, load_full_vehicle
    from railregen.sweep.spec import expand

    preset = load_full_vehicle("crh380a")
    spec = sweep_from_dict({
        "base": {"model": "full", "length": 300, "run_in": 20},
        "axes": {"vehicle.yaw_damping": [preset.yaw_damping, 0.5 * preset.yaw_damping],
                 "vehicle.carbody_mass": [preset.carbody_mass, 40000.0]},
        "zip": [["vehicle.yaw_damping", "vehicle.carbody_mass"]]})
    points = expand(spec)
    assert all(p.valid for p in points) and len(points) == 2
    first, second = (p.scenario.resolved_full_vehicle() for p in points)
    assert isinstance(first, FullVehicleConfig)
    # the unchanged point is the preset (its hash differs from naming it, as for an expanded
    # damper preset: the scenario's own fields are part of the hash)
    assert first == preset
    assert second.yaw_damping == 0.5 * preset.yaw_damping and second.carbody_mass == 40000.0
    assert second.secondary_lateral_damping == preset.secondary_lateral_damping
    assert points[0].run_hash != points[1].run_hash
    again = scenario_from_dict(json.loads(points[1].config_json))
    assert again.resolved_full_vehicle() == second


def test_vehicle_mapping_errors_name_the_field():
    from railregen.config.full_vehicle import load_full_vehicle
    from railregen.errors import RailregenInputError

    data = load_full_vehicle("crh380a").model_dump()
    with pytest.raises(RailregenInputError, match=r"vehicle\.yaw_damping = -1"):
        scenario_from_dict({"model": "full", "vehicle": {**data, "yaw_damping": -1.0}})
    with pytest.raises(RailregenInputError, match=r"sweep\.axes\.vehicle\.yaw_dampng"):
        sweep_from_dict({"base": {"model": "full"}, "axes": {"vehicle.yaw_dampng": [1.0]}})
    # the vertical model's vehicle has no 3-D fields
    with pytest.raises(RailregenInputError, match="vehicle"):
        scenario_from_dict({"vehicle": data})
    # an unknown preset name, for either model: one line naming the field and the presets
    with pytest.raises(RailregenInputError,
                       match=r"vehicle = 'crh400': unknown vehicle preset .*crh380a;"):
        scenario_from_dict({"vehicle": "crh400"})
    with pytest.raises(RailregenInputError, match=r"vehicle = 'crh400': unknown full-model "
                                                  r"vehicle preset .*crh380a, crh380a-full;"):
        scenario_from_dict({"model": "full", "vehicle": "crh400"})
