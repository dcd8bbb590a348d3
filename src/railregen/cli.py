"""Command-line interface (thin layer over the Python API; design.md §1)."""

from __future__ import annotations

import gc
import os
import signal
import sys
from pathlib import Path

CONSOLE_SCRIPT = Path(sys.argv[0]).name == "railregen"
"""True in the ``railregen`` console script's process (False where the app is called in-process,
as by the tests' CliRunner): only there is the process's garbage collection tuned
(:func:`_gc_after_imports`)."""

if CONSOLE_SCRIPT:
    # the imports below (numpy, numba, scipy, xarray, matplotlib, typer: about 2 s) build
    # long-lived objects only; collection passes over them find nothing to free
    gc.disable()


def _gc_after_imports() -> None:
    """Collect normally from here on, but never again scan the modules imported so far.

    ``gc.freeze`` moves every tracked object into the permanent generation, so each later
    full collection traverses only what the command builds (its model, results, figures) and
    not the million objects of the imported libraries. Measured (warm ``railregen run``, 300 m):
    collections took 0.5–0.7 s of a 4.6 s process and the interpreter's teardown another
    0.5 s, nearly all of it ``gc_collect_main`` over the imported modules."""
    gc.freeze()
    gc.enable()


def _interrupted_at_start(signum, frame):  # pragma: no cover - exercised by a subprocess test
    os.write(2, b"interrupted; nothing written\n")
    os._exit(130)


# Ctrl-C while the console script imports numpy, numba and scipy (about 2 s): one line, no
# traceback. Only for the `railregen` script; RailregenTyper.__call__ restores the default.
if Path(sys.argv[0]).name == "railregen" and \
        signal.getsignal(signal.SIGINT) is signal.default_int_handler:
    signal.signal(signal.SIGINT, _interrupted_at_start)

from typing import Annotated  # noqa: E402

import numpy as np  # noqa: E402
import typer  # noqa: E402

from railregen import __version__  # noqa: E402
from railregen.clitools import (  # noqa: E402
    OverwriteOpt,
    guarded,
    install_quiet_unraisable_hook,
    record_sigint,
)
from railregen.errors import RailregenInputError  # noqa: E402


class RailregenTyper(typer.Typer):
    """The app; Ctrl-C from here on is a KeyboardInterrupt, handled by each command's
    :func:`~railregen.clitools.guarded` (one line, exit 130)."""

    def __call__(self, *args, **kwargs):
        if signal.getsignal(signal.SIGINT) is _interrupted_at_start:
            signal.signal(signal.SIGINT, record_sigint)
        install_quiet_unraisable_hook()
        if CONSOLE_SCRIPT:
            _gc_after_imports()
        try:
            return super().__call__(*args, **kwargs)
        except KeyboardInterrupt:
            # Ctrl-C while typer builds the commands (it evaluates every option's annotation
            # and default, about a second)
            os.write(2, b"interrupted; nothing written\n")
            sys.exit(130)
        except (SystemExit, typer.Exit) as exc:
            # Ctrl-C while click parses or in a command's imports, outside its guarded block:
            # typer turns it into a silent exit 130 (Exit(130) raised from the interrupt).
            # typer.Exit is click's Exit where typer uses click, its own where typer vendors
            # click (0.2x): click itself need not be installed
            exit_ = exc if isinstance(exc, typer.Exit) else exc.__context__
            if isinstance(exit_, typer.Exit) and exit_.exit_code == 130 and \
                    isinstance(exit_.__cause__, KeyboardInterrupt):
                os.write(2, b"interrupted; nothing written\n")
                sys.exit(130)
            raise
        finally:
            if CONSOLE_SCRIPT:
                # the interpreter's teardown collects several times over all that is left
                # (0.5 s measured): objects are still freed by their reference counts, and
                # railregen's files are closed by then (written atomically, closed explicitly)
                gc.freeze()


app = RailregenTyper(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                     help="railregen: regenerative railway suspensions.")


def _fail(exc: Exception) -> None:
    typer.echo(f"error: {exc}", err=True)
    raise typer.Exit(2)


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"railregen {__version__}")
        raise typer.Exit()


@app.callback()
def main(version: Annotated[bool, typer.Option(
        "--version", is_eager=True, callback=_print_version,
        help="print the railregen version and exit")] = False) -> None:
    """railregen: simulate hydraulic-electric regenerative dampers of railway vehicles."""


@app.command()
def version() -> None:
    """Print the railregen version."""
    typer.echo(__version__)


@app.command()
def presets(name: Annotated[str | None, typer.Argument(help="preset to print")] = None) -> None:
    """List the shipped damper presets, or print one (with the provenance of every value)."""
    from railregen.config.damper import PRESETS, preset_yaml

    try:
        if name is None:
            typer.echo("\n".join(PRESETS))
        else:
            typer.echo(preset_yaml(name))
    except RailregenInputError as exc:
        _fail(exc)


def parse_sweep(text: str) -> np.ndarray:
    """``START:STOP:N`` → N values from START to STOP inclusive (linear)."""
    parts = text.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise RailregenInputError(
            f"--sweep-load = {text!r}: expected START:STOP:N, e.g. 5:80:16") from None
    if not (0 < lo < hi) or not (2 <= n <= 1000):
        raise RailregenInputError(
            f"--sweep-load = {text!r}: need 0 < START < STOP and 2 <= N <= 1000")
    return np.linspace(lo, hi, n)


def parse_multisine(text: str) -> list[dict]:
    """``A:f[:phase],...`` (metres, hertz, radians) → component mappings."""
    comps = []
    for item in text.split(","):
        bits = item.split(":")
        try:
            if len(bits) not in (2, 3):
                raise ValueError
            vals = [float(b) for b in bits]
        except ValueError:
            raise RailregenInputError(
                f"--multisine = {text!r}: expected AMPLITUDE_M:FREQUENCY_HZ[:PHASE_RAD],...") \
                from None
        comps.append({"amplitude": vals[0], "frequency": vals[1],
                      "phase": vals[2] if len(vals) == 3 else 0.0})
    return comps


def build_rig_config(damper: str, config: Path | None, frequency: float, amplitude: float,
                     cycles: int, load_resistance: float | None, multisine: str | None,
                     duration: float, displacement_file: Path | None, transient: float | None,
                     compressible: bool, method: str, rtol: float, sample_rate: float | None):
    """Validated :class:`~railregen.config.rig.RigConfig` from CLI options."""
    from railregen.config.damper import RegenerativeDamper, load_damper
    from railregen.config.rig import rig_config_from_dict

    d = load_damper(config if config is not None else damper)
    data = d.model_dump()
    if load_resistance is not None:
        if not isinstance(d, RegenerativeDamper):
            raise RailregenInputError(
                f"--load-resistance: damper '{d.name}' is not regenerative (no load resistor)")
        data["generator"]["load_resistance"] = load_resistance
    if compressible:
        if not isinstance(d, RegenerativeDamper):
            raise RailregenInputError(f"--compressible: damper '{d.name}' is not regenerative")
        data["cylinder"]["compressible"] = True
    if displacement_file is not None:
        excitation = {"kind": "file", "path": str(displacement_file)}
    elif multisine is not None:
        excitation = {"kind": "multisine", "components": parse_multisine(multisine),
                      "duration": duration}
    else:
        excitation = {"kind": "sine", "frequency": frequency, "amplitude": amplitude,
                      "cycles": cycles}
    cfg = {"damper": data, "excitation": excitation,
           "solver": {"method": method, "rtol": rtol, "sample_rate": sample_rate}}
    if transient is not None:
        cfg["transient"] = transient
    return rig_config_from_dict(cfg)


def run_rig_to_dir(cfg, out: Path, quiet: bool = False, shown: Path | None = None) -> dict:
    """:func:`railregen.rig_runs.rig_to_dir` and its console line; returns the summary.

    ``shown`` is the folder named in the printed line (default ``out``; the command writes into
    a staging folder that is renamed to ``shown`` afterwards)."""
    from railregen.rig_runs import rig_line, rig_to_dir

    summary = rig_to_dir(cfg, out)
    if not quiet:
        typer.echo(f"{rig_line(cfg.damper.name, summary)}  -> {shown or out}")
    return summary


@app.command()
def rig(
    damper: Annotated[str, typer.Option(help="preset: linear, bilinear, psrd, herd, "
                                              "herd-secondary")] = "herd",
    config: Annotated[Path | None, typer.Option(
        help="custom damper YAML file", show_default="none: the --damper preset")] = None,
    frequency: Annotated[float, typer.Option(help="sine frequency (Hz)")] = 1.0,
    amplitude: Annotated[float, typer.Option(help="sine amplitude (m), at most half the "
                                                  "stroke")] = 0.02,
    cycles: Annotated[int, typer.Option(help="number of sine cycles")] = 10,
    load_resistance: Annotated[float | None, typer.Option(
        help="external load (ohm)", show_default="the preset's")] = None,
    multisine: Annotated[str | None, typer.Option(
        help="sum of sines A_M:F_HZ[:PHASE_RAD],... (seed 001 X(t))",
        show_default="none: a sine")] = None,
    duration: Annotated[float, typer.Option(help="duration of a multisine run (s)")] = 10.0,
    displacement_file: Annotated[Path | None, typer.Option(
        help="CSV with time_s and displacement_m (or displacement_mm)",
        show_default="none")] = None,
    transient: Annotated[float | None, typer.Option(
        help="start-up excluded from statistics: cycles (sine) or seconds",
        show_default="the excitation's")] = None,
    compressible: Annotated[bool, typer.Option(help="oil compressibility in the chambers")] =
        False,
    method: Annotated[str, typer.Option(help="fast (compiled TR-BDF2) or reference "
                                             "(scipy Radau)")] = "fast",
    rtol: Annotated[float, typer.Option(help="relative tolerance")] = 1e-4,
    sample_rate: Annotated[float | None, typer.Option(
        help="output sampling (Hz)", show_default="from the excitation")] = None,
    sweep_load: Annotated[str | None, typer.Option(
        help="sweep the load resistance START:STOP:N (ohm)", show_default="none")] = None,
    out: Annotated[Path, typer.Option(help="output directory")] = Path("rig-output"),
    overwrite: OverwriteOpt = False,
) -> None:
    """Drive one damper on a virtual test rig; write summary.json, rig.nc and plots."""
    from railregen.io import check_output_folder, staged_output
    from railregen.rig import _motion, check_load_sweep

    with guarded():
        cfg = build_rig_config(damper, config, frequency, amplitude, cycles, load_resistance,
                               multisine, duration, displacement_file, transient, compressible,
                               method, rtol, sample_rate)
        resistances = parse_sweep(sweep_load) if sweep_load is not None else None
        if resistances is not None:
            check_load_sweep(cfg, resistances)
        _motion(cfg)  # the motion's checks (stroke, transient): inputs before the output path
        check_output_folder(out, overwrite=overwrite)
        with staged_output(out) as stage:
            if resistances is None:
                run_rig_to_dir(cfg, stage, shown=out)
            else:
                run_load_sweep(cfg, resistances, stage, shown=out)


def run_load_sweep(cfg, resistances, out: Path, progress: bool = True,
                   shown: Path | None = None):
    """:func:`railregen.rig_runs.load_sweep_to_dir` with a progress bar and its console line.

    ``shown``: the folder named in the printed line (default ``out``)."""
    from rich.progress import Progress

    from railregen.rig_runs import load_sweep_to_dir

    with Progress(transient=True, disable=not (progress and sys.stderr.isatty())) as bar:
        task = bar.add_task("load sweep", total=len(resistances))
        sweep, best = load_sweep_to_dir(cfg, resistances, out,
                                        progress=lambda i, n: bar.update(task, completed=i))
    if progress:
        power = sweep["mean_output_power_W"].values[best]
        r = sweep["load_resistance"].values[best]
        typer.echo(f"{cfg.damper.name}: most power {power:.2f} W at {r:.3g} ohm  -> "
                   f"{shown or out}")
    return sweep


SCENARIO_DEFAULTS = {
    "vehicle": "crh380a", "primary_damper": "linear", "secondary_damper": "linear-secondary",
    "speed_kmh": 350.0, "track": "china-hsr", "length": 2000.0, "seed": 1, "load": None,
    "outputs": "standard", "track_model": "rigid", "model": "vertical", "curve": "straight",
    "creep_law": "shen-hedrick-elkins", "friction": 0.3, "speed_profile": None,
    "wheel_profile": "s1002", "rail_profile": "60e1", "rail_inclination": "1/40",
}
"""Defaults of the :class:`~railregen.config.scenario.Scenario` fields behind the options of
``run`` and ``predict``, for ``--help`` (the options default to None so that a scenario file's
values hold; a test checks this table against the model)."""


def _shown(field: str) -> str:
    """``--help`` default of an option that overrides a scenario field."""
    value = SCENARIO_DEFAULTS[field]
    return ("none" if value is None else f"{value:g}" if isinstance(value, float)
            else str(value)) + ", or the scenario file's"


def _opt(field: str, help: str, **kw):
    return typer.Option(help=help, show_default=_shown(field), **kw)


ScenarioArg = Annotated[Path | None, typer.Argument(help="scenario YAML (optional)",
                                                    show_default=False)]
VehicleOpt = Annotated[str | None, _opt("vehicle", "vehicle preset or YAML")]
DamperOpt = Annotated[str | None, _opt("primary_damper", "primary damper preset or YAML")]
SecondaryOpt = Annotated[str | None, _opt("secondary_damper", "secondary damper")]
SpeedOpt = Annotated[float | None, _opt("speed_kmh", "speed (km/h)")]
TrackOpt = Annotated[str | None, _opt(
    "track", "irregularity spectrum name (china-hsr, fra-1..fra-6, german-low, german-high) or "
    "a measured irregularity CSV (distance and left/right_vertical columns with units, "
    "e.g. distance_m,left_vertical_mm,right_vertical_mm)")]
LoadOpt = Annotated[str | None, _opt("load", "tare, seated, laden or crush")]


def scenario_from_options(scenario: Path | None, **options):
    """Validated :class:`~railregen.config.scenario.Scenario` from a YAML file and CLI options.

    ``options`` are scenario fields (``vehicle``, ``primary_damper``, ``speed_kmh``, ...);
    those not None override the file's values.
    """
    from railregen.config.scenario import load_scenario, scenario_from_dict

    data = load_scenario(scenario).model_dump() if scenario is not None else {}
    method = options.pop("solver_method", None)
    weighting_z = options.pop("weighting_z", None)
    data.update({k: v for k, v in options.items() if v is not None})
    if method is not None:
        data["solver"] = {**data.get("solver", {}), "method": method}
    if weighting_z is not None:
        data["comfort"] = {**data.get("comfort", {}), "weighting_z": weighting_z}
    return scenario_from_dict(data)


@app.command()
def run(
    scenario: ScenarioArg = None,
    vehicle: VehicleOpt = None,
    damper: DamperOpt = None,
    secondary_damper: SecondaryOpt = None,
    speed: SpeedOpt = None,
    track: TrackOpt = None,
    length: Annotated[float | None, _opt("length", "evaluated track length (m)")] = None,
    seed: Annotated[int | None, _opt("seed", "irregularity seed")] = None,
    load: LoadOpt = None,
    compare: Annotated[str | None, typer.Option(
        help="also run this primary damper on the same track (e.g. linear)",
        show_default="none")] = None,
    outputs: Annotated[str | None, _opt(
        "outputs", "damper channels kept in results.nc: standard (those the summary and report "
        "use) or full (all 28 and every loss energy)")] = None,
    track_model: Annotated[str | None, _opt(
        "track_model", "rigid, a lumped track layer under each wheel (ballasted, slab) or a "
        "track-layer YAML; both models (the full model also moves the rails laterally: "
        "the YAML then needs rail_lateral_mass, _stiffness, _damping)")] = None,
    model: Annotated[str | None, _opt(
        "model", "vertical (17 DoF) or full (3-D with wheel-rail contact)")] = None,
    curve: Annotated[str | None, _opt(
        "curve", "full model: designed track c1..c6 (seed 001 Table 5), straight or a "
        "track-geometry YAML of segments")] = None,
    creep_law: Annotated[str | None, _opt(
        "creep_law", "full model: kalker-linear, shen-hedrick-elkins, fastsim or polach")
    ] = None,
    friction: Annotated[float | None, _opt(
        "friction", "full model: wheel-rail friction coefficient")] = None,
    speed_profile: Annotated[str | None, _opt(
        "speed_profile", "speed profile instead of the constant --speed: seed002 (25 -> 350 "
        "km/h over 5 km), seed002-300-350, or a CSV 'distance [m], speed [km/h]'")] = None,
    wheel_profile: Annotated[str | None, _opt(
        "wheel_profile", "full model: s1002 or a wheel profile file (two columns y z in mm, "
        "or SIMPACK-like .prw)")] = None,
    rail_profile: Annotated[str | None, _opt(
        "rail_profile", "full model: 60e1 or a rail profile file (two columns, or .prr)")
    ] = None,
    rail_inclination: Annotated[str | None, _opt(
        "rail_inclination", "full model: rail inclination 1/40, 1/20, 0 or a tangent")] = None,
    solver: Annotated[str | None, typer.Option(
        help="auto: the IMEX integrator with regenerative dampers, Dormand-Prince without; "
             "imex; reference (adaptive TR-BDF2, the judge); dopri5",
        show_default="auto")] = None,
    weighting_z: Annotated[str | None, typer.Option(
        help="vertical comfort weighting Wb (comfort.weighting_z): en12299 (Q 0.63/0.8/0.8) "
             "or iso2631-4 / bs6841 (Q 0.55/0.9/0.95)", show_default="en12299")] = None,
    out: Annotated[Path, typer.Option(help="output directory")] = Path("run-output"),
    overwrite: OverwriteOpt = False,
) -> None:
    """Run the vehicle (vertical, or --model full) on a track; write summary.json, results.nc,
    spectra.nc, plots, report."""
    from railregen.config.damper import load_damper
    from railregen.io import check_output_folder, staged_output
    from railregen.vehicle.report import run_to_dir

    with guarded():
        sc = scenario_from_options(scenario, vehicle=vehicle, primary_damper=damper,
                                   secondary_damper=secondary_damper, speed_kmh=speed,
                                   track=track, length=length, seed=seed, load=load,
                                   outputs=outputs, track_model=track_model, model=model,
                                   curve=curve, creep_law=creep_law, friction=friction,
                                   speed_profile=speed_profile, wheel_profile=wheel_profile,
                                   rail_profile=rail_profile,
                                   rail_inclination=rail_inclination, solver_method=solver,
                                   weighting_z=weighting_z)
        if compare is not None:
            load_damper(compare)
        check_output_folder(out, overwrite=overwrite)
        with staged_output(out) as stage:
            s = run_to_dir(sc, stage, compare)
    prim = s["dampers"][0]
    typer.echo(f"carbody RMS {s['carbody_rms_acceleration_z_m_s2']:.3f} m/s2, primary damper "
               f"{prim['mean_input_power_W']:.2f} W in / {prim['mean_output_power_W']:.2f} W out,"
               f" real-time factor {s['real_time_factor']:.2f} ({s['solver']['method']}; "
               f"compile {s['compile_time_s']:.1f} s)  -> {out}")
    for w in s.get("warnings", []):
        typer.echo(f"warning: {w}", err=True)
    if s.get("model") == "full":
        tg = s["wear"].get("t_gamma", {}).get("mean_N", [float("nan")])
        typer.echo(f"full model: N_MV centre {s['comfort']['nmv']:.2f}, max |Y/Q| "
                   f"{max(s['safety']['max_abs_Y_over_Q']):.3f}, mean T-gamma leading wheel "
                   f"{tg[0]:.1f} N")
        pct = s["comfort"]["pct"]
        typer.echo(f"comfort (Wb {s['comfort']['weighting_z']['name']}): N_VA "
                   f"{s['comfort']['nva']:.2f}, N_VD {s['comfort']['nvd']:.2f}, P_CT "
                   + (f"standing {pct['standing']:.1f} %, seated {pct['seated']:.1f} % over "
                      f"{len(pct['transitions'])} transition(s)" if pct["transitions"]
                      else "n/a (no curve transition evaluated)"))


@app.command()
def predict(
    scenario: ScenarioArg = None,
    vehicle: VehicleOpt = None,
    damper: DamperOpt = None,
    secondary_damper: SecondaryOpt = None,
    speed: SpeedOpt = None,
    track: Annotated[str | None, _opt(
        "track", "irregularity spectrum name (china-hsr, fra-1..fra-6, german-low, "
        "german-high); a measured file has no PSD and is refused")] = None,
    load: LoadOpt = None,
    out: Annotated[Path | None, typer.Option(
        help="also write DIR/prediction.json and DIR/prediction_psd.png (the spectra)",
        show_default="none")] = None,
    overwrite: OverwriteOpt = False,
) -> None:
    """Frequency-domain prediction (FRF x track PSD, about a second): per-damper RMS velocity and
    mean power, carbody and bogie RMS accelerations. Regenerative dampers enter via their
    equivalent linear coefficient."""
    from railregen.io import check_output_folder, staged_output, write_json
    from railregen.track.irregularity import SPECTRUM_NAMES
    from railregen.vehicle.frequency_domain import (
        check_prediction_scenario,
        linear_prediction,
        prediction_figure,
        prediction_summary,
    )

    with guarded():
        if track is not None and track not in SPECTRUM_NAMES and Path(track).is_file():
            # before the measured file's own checks: this route takes no measured track
            check_prediction_scenario(scenario_from_options(None, track=None).model_copy(
                update={"track": track}))
        sc = scenario_from_options(scenario, vehicle=vehicle, primary_damper=damper,
                                   secondary_damper=secondary_damper, speed_kmh=speed,
                                   track=track, load=load)
        check_prediction_scenario(sc)
        if out is not None:
            check_output_folder(out, overwrite=overwrite)
        spectra = linear_prediction(sc)
        p = prediction_summary(sc, spectra)
    lines = [f"{sc.speed_kmh:g} km/h on {sc.track}, frequency domain", "",
             f"{'damper':30s} {'c_eq (N s/m)':>13s} {'RMS v (m/s)':>12s} {'mean P (W)':>11s}"]
    lines += [f"{d['name']:30s} {d['equivalent_damping_N_s_m']:13.0f} "
              f"{d['rms_velocity_m_s']:12.4f} {d['mean_power_W']:11.2f}" for d in p["dampers"]]
    lines += ["", "RMS vertical acceleration (m/s2): " + ", ".join(
        f"{k} {v:.4f}" for k, v in p["rms_acceleration_z_m_s2"].items()), "", p["note"]]
    if out is not None:
        with guarded(), staged_output(out) as stage:
            write_json({**p, "figure": "prediction_psd.png"}, stage / "prediction.json")
            prediction_figure(sc, spectra, stage / "prediction_psd.png")
        lines.append(f"-> {Path(out) / 'prediction.json'}, {Path(out) / 'prediction_psd.png'}")
    typer.echo("\n".join(lines))


@app.command()
def modes(
    vehicle: Annotated[str, typer.Option(help="vehicle preset or YAML")] = "crh380a",
    damper: Annotated[str, typer.Option(help="primary damper")] = "linear",
    secondary_damper: Annotated[str, typer.Option(help="secondary damper")] = "linear-secondary",
    load: Annotated[str | None, typer.Option(help="tare, seated, laden or crush",
                                             show_default="none (the vehicle's own)")] = None,
) -> None:
    """Natural frequencies, damping ratios and names of the linearised vehicle's modes."""
    from railregen.config.scenario import scenario_from_dict
    from railregen.vehicle.modes import vehicle_modes

    with guarded():
        sc = scenario_from_dict({"vehicle": vehicle, "primary_damper": damper,
                                 "secondary_damper": secondary_damper, "load": load})
        typer.echo(vehicle_modes(sc).to_text())


@app.command()
def demo(out: Annotated[Path, typer.Option(help="output directory")] = Path("demo-output"),
         length: Annotated[float, typer.Option(help="evaluated track length [m]")] = 2000.0,
         ) -> None:
    """The main job: CRH380A at 350 km/h, PSRD vs linear primary dampers, plus the damper rig.

    An earlier demo in --out is replaced (only a folder of railregen output files)."""
    from railregen.demo import demo_scenario, run_demo
    from railregen.io import check_output_folder, staged_output

    with guarded():
        demo_scenario(length)
        check_output_folder(out, overwrite=True)
        with staged_output(out) as stage:
            run_demo(stage, length=length)
    typer.echo(f"report: {Path(out) / 'report.html'}")


def _register_optional() -> None:
    """Commands of other modules (kept in their own packages)."""
    try:
        from railregen.sweep.cli import report, sweep
    except ImportError:  # pragma: no cover
        pass
    else:
        app.command("sweep")(sweep)
        app.command("report")(report)
    try:
        from railregen.studies.cli import study
    except ImportError:  # pragma: no cover
        pass
    else:
        app.command("study")(study)
    try:
        from railregen.contact.cli import contact
    except ImportError:  # pragma: no cover
        pass
    else:
        app.command("contact")(contact)
    try:
        from railregen.vehicle.stability import stability
    except ImportError:  # pragma: no cover
        pass
    else:
        app.command("stability")(stability)
    try:
        from railregen.cosim.cli import fmu
    except ImportError:  # pragma: no cover
        pass
    else:
        app.command("fmu")(fmu)
    try:
        from railregen.track.cli import track
    except ImportError:  # pragma: no cover
        return
    app.command("track")(track)


_register_optional()
