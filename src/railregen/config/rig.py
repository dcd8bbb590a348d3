"""Test-rig configuration: the damper, the prescribed motion and the solver options."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from railregen.config.damper import DamperConfig, _Model, _q
from railregen.config.errors import validate
from railregen.errors import RailregenInputError


class SineExcitation(_Model):
    """``x(t) = A·sin(2πf·t + φ)`` for a whole number of cycles."""

    kind: Literal["sine"] = "sine"
    frequency: Annotated[float, _q("Hz", gt=0, le=200)] = 1.0
    amplitude: Annotated[float, _q("m", gt=0, le=1.0)] = 0.02
    phase: Annotated[float, _q("rad", ge=-10, le=10)] = 0.0
    cycles: Annotated[int, _q("1", ge=1, le=100000)] = 10


class SineComponent(_Model):
    amplitude: Annotated[float, _q("m", gt=0, le=1.0)]
    frequency: Annotated[float, _q("Hz", gt=0, le=200)]
    phase: Annotated[float, _q("rad", ge=-10, le=10)] = 0.0


class MultisineExcitation(_Model):
    """``X(t) = Σ A_i·sin(ω_i·t + φ_i)`` (seed 001 §2.1(1))."""

    kind: Literal["multisine"] = "multisine"
    components: Annotated[list[SineComponent], Field(min_length=1, max_length=100)]
    duration: Annotated[float, _q("s", gt=0, le=36000)] = 10.0


class FileExcitation(_Model):
    """Measured displacement vs time from a CSV file (header ``time_s,displacement_m`` or
    ``displacement_mm``)."""

    kind: Literal["file"] = "file"
    path: Path


Excitation = Annotated[SineExcitation | MultisineExcitation | FileExcitation,
                       Field(discriminator="kind")]


class SolverOptions(_Model):
    method: Literal["fast", "reference"] = "fast"
    rtol: Annotated[float, _q("1", gt=1e-10, le=1e-3)] = 1e-4
    max_step: Annotated[float, _q("s", gt=1e-7, le=1.0)] = 4e-3
    substeps: Annotated[int, _q("1", ge=0, le=100000)] = 0
    sample_rate: Annotated[float, _q("Hz", gt=10, le=1e6)] | None = None


class RigConfig(_Model):
    """A damper on a displacement-controlled test rig."""

    damper: DamperConfig
    excitation: Excitation = SineExcitation()
    transient: Annotated[float, _q("cycles or s", ge=0, le=1e5)] = 2.0
    solver: SolverOptions = SolverOptions()


def rig_config_from_dict(data: dict) -> RigConfig:
    """Validate a rig configuration mapping (one-line error naming the field on bad input)."""
    return validate(RigConfig, data)


def check_against_stroke(cfg: RigConfig, peak_displacement: float) -> None:
    """Reject motion beyond half the stroke (the rig starts at mid-stroke)."""
    half = 0.5 * cfg.damper.stroke
    if peak_displacement > half * (1 + 1e-12):
        field = "excitation.amplitude" if cfg.excitation.kind != "file" else "excitation.path"
        raise RailregenInputError(
            f"{field}: peak displacement {peak_displacement:.4g} m exceeds half the stroke of "
            f"damper '{cfg.damper.name}' ({half:.4g} m; allowed range (0, {half:.4g}] m)")
