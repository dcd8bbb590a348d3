"""Run a vehicle scenario: excitation → compiled solve → xarray Dataset with every channel."""

from __future__ import annotations

import json
import math
import time as _time
from collections.abc import Callable

import numpy as np
import xarray as xr

from railregen import __version__
from railregen.config.damper import to_params
from railregen.config.scenario import Scenario
from railregen.damper import layout as L
from railregen.damper.kernel import initial_state, n_states, state_scales
from railregen.errors import RailregenInputError
from railregen.solver.explicit import integrate_explicit
from railregen.solver.integrators import integrate_blocks
from railregen.track.excitation import wheel_excitation
from railregen.track.irregularity import synthesise_irregularity
from railregen.track.measured import (
    MeasuredIrregularity,
    read_irregularity_csv,
    resample_irregularity,
)
from railregen.track.speed import SpeedProfile
from railregen.vehicle.track_layer import (
    TRACK_ELEMENTS,
    lump_spectral_radius,
    static_deflection,
)
from railregen.vehicle.vertical import (
    DOF_NAMES,
    N_POW,
    NDOF,
    build_geometry,
    kernel_args,
    output_layout,
    stored_energy_series,
    vertical_eval,
    vertical_jacobian,
)

STANDARD_DAMPER_OUTPUTS = ("force", "p_cap", "p_rod", "p_line", "p_accumulator", "omega",
                           "current", "voltage_load", "power_in", "power_out")
"""Damper output channels (``layout.OUTPUTS`` names) kept by ``Scenario.outputs="standard"``:
those the summary, plots and report use. ``"full"`` keeps all of ``layout.OUTPUTS``."""

STANDARD_DAMPER_ENERGIES = ("power_in", "power_out")
"""Integrated damper powers kept as ``damper_energy_<name>`` by ``outputs="standard"`` (the
summary's mean powers and energy balance); ``"full"`` also keeps each loss term's energy."""


def _excitation(sc: Scenario, geom, rate: float):
    """Rail vertical irregularity under each of the 8 contacts on a uniform time grid.

    A spectrum name is synthesised with ``sc.seed``. A measured CSV (``sc.measured_track()``)
    is used as measured, without band-pass: the rearmost wheel starts on its first sample, and
    it must cover ``run_in + length + wheel span``. It is cut to that length and interpolated
    linearly onto a uniform grid whose step is the file's finest step, at least 0.1 m, shrunk
    so the grid ends on a sample (finer files get the anti-alias low-pass of
    ``resample_irregularity``); the wheel inputs then follow by cubic spline as for a
    synthesised track.
    """
    profile = sc.resolved_speed_profile()
    span = float(geom.wheelset_offsets.max() - geom.wheelset_offsets.min())
    total = sc.run_in + sc.length
    if sc.length <= span:
        raise RailregenInputError(
            f"length = {sc.length:g} m: the evaluated track must be longer than the vehicle's "
            f"wheel span (allowed range ({span:g}, 200000] m)")
    path = sc.measured_track()
    if path is None:
        irr = synthesise_irregularity(sc.track, total + span + 10.0, seed=sc.seed)
    else:
        irr = measured_irregularity(sc, span)
    duration = profile_time(sc, profile, total)
    exc = wheel_excitation(irr, profile, geom.wheelset_offsets, rate, duration=duration)
    r = np.empty((8, exc.time.size))
    rd = np.empty_like(r)
    for j in range(4):
        r[2 * j] = exc.displacement["left_vertical"][j]
        r[2 * j + 1] = exc.displacement["right_vertical"][j]
        rd[2 * j] = exc.velocity["left_vertical"][j]
        rd[2 * j + 1] = exc.velocity["right_vertical"][j]
    return r, rd, 1.0 / rate, duration, profile


def profile_time(sc: Scenario, profile: SpeedProfile, distance: float) -> float:
    """Time [s] at which the run has travelled ``distance`` [m] along its speed profile.

    At constant speed V this is ``distance / V`` (the constant-speed runs' own formula, so a
    constant profile gives the same samples); otherwise
    :meth:`~railregen.track.speed.SpeedProfile.time_at`. A profile that stops first is an
    input error naming ``speed_profile``.
    """
    _, _, v0, a = profile.breakpoints
    if v0.size == 1 and a[0] == 0.0:
        return distance / float(v0[0])
    t = float(profile.time_at(distance))
    if not np.isfinite(t):
        stop = float(profile.distance(profile.breakpoints[0][-1]))
        raise RailregenInputError(
            f"speed_profile = {sc.speed_profile!r}: the train stops after {stop:g} m; allowed: "
            f"a profile that covers run_in + length = {sc.run_in + sc.length:g} m")
    return t


def profile_channels(profile: SpeedProfile, t: np.ndarray):
    """Travelled distance [m], speed [m/s] and acceleration [m/s²] on the output grid
    (closed forms of :class:`~railregen.track.speed.SpeedProfile`)."""
    return (np.asarray(profile.distance(t), float), np.asarray(profile.speed(t), float),
            np.asarray(profile.acceleration(t), float))


def profile_attrs(sc: Scenario, profile: SpeedProfile) -> dict:
    """Dataset attributes recording the speed profile (segment breakpoints, source)."""
    t0, s0, v0, a = profile.breakpoints
    return {"speed_profile": "constant" if sc.speed_profile is None
            else (sc.speed_profile if isinstance(sc.speed_profile, str)
                  else json.dumps(sc.speed_profile)),
            "speed_profile_t0_s": t0.tolist(), "speed_profile_s0_m": s0.tolist(),
            "speed_profile_v0_m_s": v0.tolist(), "speed_profile_a_m_s2": a.tolist()}


def measured_irregularity(sc: Scenario, span: float):
    """The scenario's measured irregularity CSV cut to ``run_in + length + span`` and resampled
    onto a uniform grid (:func:`_excitation`); all four rail signals (a missing one is zero)."""
    path = sc.measured_track()
    total = sc.run_in + sc.length
    try:
        m = read_irregularity_csv(path)
    except RailregenInputError as exc:
        raise RailregenInputError(f"track: {exc}") from None
    if not {"left_vertical", "right_vertical"} & set(m.measured):
        raise RailregenInputError(
            f"track = {str(path)!r}: no vertical column; allowed: left_vertical and/or "
            f"right_vertical (a missing rail is zero)")
    need = total + span
    covered = float(m.distance[-1] - m.distance[0])
    if covered < need * (1 - 1e-12):
        raise RailregenInputError(
            f"track = {str(path)!r}: the measured irregularity covers {covered:g} m; "
            f"allowed: at least {need:g} m (run_in {sc.run_in:g} + length {sc.length:g} + "
            f"wheel span {span:g} m)")
    k = min(int(np.searchsorted(m.distance, m.distance[0] + need * (1 - 1e-12))),
            m.distance.size - 1)
    cut = MeasuredIrregularity(m.distance[:k + 1],
                               {n: a[:k + 1] for n, a in m.signals.items()},
                               m.measured, m.source)
    extent = float(cut.distance[-1] - cut.distance[0])
    step = max(float(np.min(np.diff(cut.distance))), 0.1)
    spacing = extent / math.ceil(extent / step - 1e-9)
    return resample_irregularity(cut, spacing=spacing)


def build_system(sc: Scenario):
    """Everything the compiled right-hand side needs, plus bookkeeping for the results.

    State ``z = [q (n_q), q̇ (n_q), damper states...]``: the vehicle's 17 DoFs, then with the
    track layer the 8 rails and 8 sleepers; the mechanical head block is ``2·n_q`` long.
    """
    v = sc.resolved_vehicle()
    primary, secondary = sc.resolved_dampers()
    track = sc.resolved_track_layer()
    geom = build_geometry(v, track)
    nq = geom.n_q
    n_t = nq - NDOF
    configs = [primary] * 8 + [secondary] * 4
    dP = np.array([to_params(c) for c in configs])
    nz = np.array([n_states(p) for p in dP], dtype=np.int64)
    off = (2 * nq + np.concatenate([[0], np.cumsum(nz)[:-1]])).astype(np.int64)
    z0 = np.zeros(2 * nq + int(nz.sum()))
    scales = [np.full(NDOF, 1e-3), np.full(n_t, 1e-3), np.full(NDOF, 1e-2), np.full(n_t, 1e-2)]
    for d, p in enumerate(dP):
        z0[off[d]:off[d] + nz[d]] = initial_state(p, 0.0)
        scales.append(state_scales(p))
    r, rd, dt, duration, profile = _excitation(sc, geom, sc.solver.excitation_rate)
    ramp = profile_time(sc, profile, sc.run_in)
    speed = float(v_mean(profile, duration))
    args = kernel_args(geom, v.contact_constant, dP, off, nz, r, rd, dt, ramp)
    return {"vehicle": v, "geometry": geom, "configs": configs, "args": args, "z0": z0,
            "atol_scale": np.concatenate(scales), "duration": duration, "speed": speed,
            "run_in_time": ramp, "damper_params": dP, "damper_offsets": off, "damper_sizes": nz,
            "track_layer": track, "n_head": 2 * nq, "profile": profile}


def v_mean(profile: SpeedProfile, duration: float) -> float:
    """Mean speed over ``[0, duration]`` [m/s]: the constant speed, or distance / time."""
    _, _, v0, a = profile.breakpoints
    if v0.size == 1 and a[0] == 0.0:
        return float(v0[0])
    return float(profile.distance(duration)) / duration


CHUNK_S = 1.0
"""Simulated time per call of the compiled integrator [s]; progress is reported in between."""

EXPLICIT_TRACK_LIMIT = 2.0e4
"""Largest track-lump eigenvalue |λ| [rad/s] for which ``solver.method = "auto"`` keeps the
explicit method. Measured on 200 m at 350 km/h, linear dampers: Dormand–Prince takes ~7 100
steps at 2.8x less work per step than TR-BDF2's ~6 600 on the ballasted preset (|λ| ≈ 4 000
rad/s); its stable step 3.3/|λ| falls below TR-BDF2's accuracy-limited step / 2.8 near 2.5e4."""


def solver_method(sc: Scenario, sysd: dict) -> str:
    """``"dopri5"`` or ``"tr-bdf2"``: the scenario's choice, or by the dampers for ``"auto"``.

    Conventional dampers leave the vehicle non-stiff (fastest modes: wheelsets on the contact,
    about 1 100–1 500 rad/s), where the explicit fifth-order method is cheaper; any regenerative
    damper makes it stiff.
    """
    if sc.solver.method != "auto":
        return sc.solver.method
    kinds = {int(p[L.KIND]) for p in sysd["damper_params"]}
    if L.REGENERATIVE in kinds:
        return "tr-bdf2"
    track = sysd.get("track_layer")
    if track is not None:
        # a track layer's rail on pad and contact (presets: 4 000-4 200 rad/s) still suits the
        # explicit method; a much stiffer or lighter one (e.g. the rigid-limit test's 1e12 N/m,
        # 1 kg) would force its step far below the implicit method's
        geom = sysd["geometry"]
        k_c = 1.5 * float(geom.contact_static[0]) ** (1 / 3) / sysd["vehicle"].contact_constant
        if lump_spectral_radius(track, k_c) > EXPLICIT_TRACK_LIMIT:
            return "tr-bdf2"
    return "dopri5"


def integrate_in_chunks(sc: Scenario, sysd: dict, t_out: np.ndarray, *, method: str, rhs,
                        jacobian, ny: int, last_power: int, explicit_max_step: float,
                        z0: np.ndarray | None = None,
                        progress: Callable[[float, float], None] | None = None,
                        model: str = "vehicle"):
    """Run a compiled integrator over ``t_out`` in chunks of :data:`CHUNK_S` simulated seconds
    (either model: ``rhs`` / ``jacobian`` its compiled right-hand side and Jacobian).

    ``method``: ``"dopri5"``, Dormand–Prince 5(4) with steps up to ``explicit_max_step``,
    or ``"tr-bdf2"``, the block-structured TR-BDF2 (the model's ``solver_method``). Outputs
    ``0 … last_power`` are integrated in time (the damper energies). Each chunk restarts from
    the previous chunk's final state (which the integrator lands on exactly), energies are
    carried over, and the solver counters are summed. Between chunks
    ``progress(simulated_s, total_s)`` is called.

    Returns ``Z, Y, E, stats`` (states, outputs, integrated outputs, solver counters).
    """
    per = max(int(round(CHUNK_S * sc.solver.sample_rate)), 1)
    z = sysd["z0"] if z0 is None else np.asarray(z0, float)
    atol = sysd["atol_scale"] * sc.solver.rtol
    parts_z, parts_y, parts_e = [], [], []
    stats = np.zeros(6, dtype=np.int64)
    e0 = np.zeros(last_power + 1)
    k = 0
    while k < t_out.size - 1:
        chunk = t_out[k:min(k + per, t_out.size - 1) + 1]
        if method == "dopri5":
            Z, Y, E, st = integrate_explicit(rhs, sysd["args"], z, chunk, ny, 0, last_power,
                                             sc.solver.rtol, atol, explicit_max_step,
                                             50_000_000)
        else:
            # block-structured iteration matrix: vehicle states, then each damper's own states
            Z, Y, E, st = integrate_blocks(
                rhs, jacobian, sysd["args"], z, chunk, ny, 0, last_power, sc.solver.rtol,
                atol, sc.solver.max_step, 0, 50_000_000, sysd["n_head"],
                sysd["damper_offsets"], sysd["damper_sizes"])
        stats[:5] += st[:5]
        if st[5]:
            raise RuntimeError(f"{model} integration gave up after {stats[0]} steps "
                               f"at t = {chunk[Z.shape[0] - 1]:.4f} s")
        first = 0 if k == 0 else 1
        parts_z.append(Z[first:])
        parts_y.append(Y[first:])
        parts_e.append(E[first:] + e0)
        e0 = e0 + E[-1]
        z = Z[-1].copy()
        k += chunk.size - 1
        if progress is not None:
            progress(float(t_out[k]), float(t_out[-1]))
    return np.concatenate(parts_z), np.concatenate(parts_y), np.concatenate(parts_e), stats


def _integrate(sc: Scenario, sysd: dict, t_out: np.ndarray, ny: int, n_power: int,
               progress: Callable[[float, float], None] | None):
    """The vertical model over ``t_out`` (:func:`integrate_in_chunks`; outputs
    ``0 … n_power`` integrated)."""
    return integrate_in_chunks(sc, sysd, t_out, method=solver_method(sc, sysd),
                               rhs=vertical_eval, jacobian=vertical_jacobian, ny=ny,
                               last_power=n_power, explicit_max_step=sc.solver.max_step,
                               progress=progress)


def simulate(sc: Scenario, progress: Callable[[float, float], None] | None = None
             ) -> xr.Dataset:
    """Simulate a scenario; return all channels on the output grid (design.md §5).

    ``progress(simulated_s, total_s)``, if given, is called about once per simulated second.
    ``sc.model = "full"`` runs the 3-D model (:func:`railregen.vehicle.full_run.simulate_full`).
    """
    if sc.model == "full":
        from railregen.vehicle.full_run import simulate_full

        return simulate_full(sc, progress)
    sysd = build_system(sc)
    geom = sysd["geometry"]
    nd = len(sysd["configs"])
    nq = geom.n_q
    n_l = geom.n_track_lumps
    lay = output_layout(nd, n_l)
    ny = lay["_total"][1]
    fs = sc.solver.sample_rate
    t_out = np.arange(int(np.floor(sysd["duration"] * fs)) + 1) / fs
    start = _time.perf_counter()
    # quadrature block: damper powers, rail power, then the track elements' dissipation
    Z, Y, E, stats = _integrate(sc, sysd, t_out, ny, nd * N_POW + 2 * n_l, progress)
    wall = _time.perf_counter() - start
    stored = stored_energy_series(np.ascontiguousarray(Z), sysd["args"], t_out)
    names = geom.damper_names
    dist, vel, accel = profile_channels(sysd["profile"], t_out)
    ds = xr.Dataset(coords={"time": ("time", t_out, {"units": "s"}),
                            "distance": ("time", dist, {"units": "m"}),
                            "dof": ("dof", list(DOF_NAMES)),
                            "damper": ("damper", list(names)),
                            "contact": ("contact", list(geom.contact_names))})
    # every variable gets its own copy: a view would keep the whole solver output (Y holds all
    # 28 channels of every damper) alive however few channels are kept
    ds["speed"] = ("time", vel, {"units": "m/s", "long_name": "vehicle speed (profile)"})
    ds["longitudinal_acceleration"] = ("time", accel, {
        "units": "m/s2", "long_name": "vehicle acceleration along the track (profile)"})
    ds["q"] = (("time", "dof"), Z[:, :NDOF].copy(), {"long_name": "displacement (m or rad)"})
    ds["qdot"] = (("time", "dof"), Z[:, nq:nq + NDOF].copy(), {"long_name": "velocity"})
    a0, _ = lay["acceleration"]
    acc = Y[:, a0:a0 + NDOF].copy()
    ds["qddot"] = (("time", "dof"), acc, {"long_name": "acceleration"})
    lc = geom.bogie_offsets[0]
    for label, x in (("centre", 0.0), ("pivot1", lc), ("pivot2", -lc)):
        ds[f"carbody_acceleration_{label}"] = ("time", acc[:, 0] + x * acc[:, 2],
                                               {"units": "m/s2"})
    c0, nc = lay["contact_force"]
    ds["wheel_load"] = (("time", "contact"), Y[:, c0:c0 + nc].copy(), {"units": "N"})
    ds["wheel_load_static"] = ("contact", geom.contact_static, {"units": "N"})
    damper_variables(ds, Y, E, lay, nd, sc.outputs)
    ds["rail_work"] = ("time", E[:, nd * N_POW].copy(), {"units": "J"})
    ds["stored_energy"] = ("time", stored, {"units": "J"})
    track = sysd["track_layer"]
    if track is not None:
        _track_variables(ds, Z, Y, E, lay, geom, nd)
    ds.attrs.update({
        "railregen_version": __version__,
        "config": sc.model_dump_json(),
        "evaluation_start_s": float(sysd["run_in_time"]),
        "speed_m_s": sysd["speed"],
        "damper_types": [c.name for c in sysd["configs"]],
        "solver_method": solver_method(sc, sysd), "solver_steps": int(stats[0]),
        "solver_rejected_steps": int(stats[1]),
        "solver_rhs_evaluations": int(stats[2]), "solver_jacobians": int(stats[3]),
        "solver_newton_failures": int(stats[4]), "wall_time_s": wall,
        "simulated_time_s": float(t_out[-1]), "n_states": int(sysd["z0"].size),
        "outputs": sc.outputs,
        "track_model": "rigid" if track is None else track.name,
        **profile_attrs(sc, sysd["profile"]),
    })
    return ds


def damper_variables(ds: xr.Dataset, Y, E, lay: dict, nd: int, outputs: str) -> None:
    """Every damper's displacement, velocity, output channels and integrated powers.

    ``lay`` is the model's output layout (``damper_x``, ``damper_v``, ``damper_outputs``; the
    damper powers first in ``E``); ``outputs`` is ``Scenario.outputs``: ``"standard"`` keeps
    :data:`STANDARD_DAMPER_OUTPUTS` and :data:`STANDARD_DAMPER_ENERGIES`, ``"full"`` all.
    Shared by the vertical and the 3-D model.
    """
    x0, _ = lay["damper_x"]
    v0, _ = lay["damper_v"]
    ds["damper_displacement"] = (("time", "damper"), Y[:, x0:x0 + nd].copy(), {"units": "m"})
    ds["damper_velocity"] = (("time", "damper"), Y[:, v0:v0 + nd].copy(), {"units": "m/s"})
    o0, _ = lay["damper_outputs"]
    dout = Y[:, o0:o0 + nd * L.NY].reshape(-1, nd, L.NY)
    full = outputs == "full"
    for i, (name, unit, desc) in enumerate(L.OUTPUTS):
        if full or name in STANDARD_DAMPER_OUTPUTS:
            ds[f"damper_{name}"] = (("time", "damper"), dout[:, :, i].copy(),
                                    {"units": unit, "long_name": desc})
    epow = E[:, :nd * N_POW].reshape(-1, nd, N_POW)
    for j in range(N_POW):
        name = L.OUTPUTS[L.POWER_FIRST + j][0]
        if full or name in STANDARD_DAMPER_ENERGIES:
            ds[f"damper_energy_{name}"] = (("time", "damper"),
                                           epow[:, :, j].copy(), {"units": "J"})


def _track_variables(ds: xr.Dataset, Z, Y, E, lay, geom, nd: int) -> None:
    """Rail and sleeper motion, and the pads' and ballast's dissipation, per contact.

    Displacements are from static equilibrium (z up); the track's static deflection under the
    static wheel load (``track_static_deflection_*`` attributes) is on top of them.
    """
    nq, n_l = geom.n_q, geom.n_track_lumps
    rail = slice(NDOF, NDOF + n_l)
    sleeper = slice(NDOF + n_l, NDOF + 2 * n_l)
    ds.coords["track_element"] = ("track_element", list(TRACK_ELEMENTS))
    ds["rail_displacement"] = (("time", "contact"), Z[:, rail].copy(), {"units": "m"})
    ds["sleeper_displacement"] = (("time", "contact"), Z[:, sleeper].copy(), {"units": "m"})
    ds["rail_velocity"] = (("time", "contact"), Z[:, nq + NDOF:nq + NDOF + n_l].copy(),
                           {"units": "m/s"})
    a0, _ = lay["acceleration"]
    ds["rail_acceleration"] = (("time", "contact"), Y[:, a0 + NDOF:a0 + NDOF + n_l].copy(),
                               {"units": "m/s2"})
    p0, npw = lay["track_power"]
    power = Y[:, p0:p0 + npw].reshape(-1, 2, n_l).transpose(0, 2, 1).copy()
    ds["track_power"] = (("time", "contact", "track_element"), power,
                         {"units": "W", "long_name": "power dissipated by rail pad / ballast"})
    e0 = nd * N_POW + 1
    energy = E[:, e0:e0 + npw].reshape(-1, 2, n_l).transpose(0, 2, 1).copy()
    ds["track_energy"] = (("time", "contact", "track_element"), energy,
                          {"units": "J", "long_name": "energy dissipated by rail pad / ballast"})
    static = static_deflection(geom.track_layer, float(geom.contact_static[0]))
    ds.attrs.update({f"track_static_deflection_{k}_m": v for k, v in static.items()})
