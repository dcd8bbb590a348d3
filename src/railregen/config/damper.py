"""Damper configuration: pydantic models, YAML presets, and packing into the kernel layout."""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import ConfigDict, Field, model_validator

from railregen.config.errors import validate
from railregen.config.strict import StrictNumbers
from railregen.damper import layout as L
from railregen.damper.hydraulics import laminar_pipe_resistance
from railregen.errors import RailregenInputError
from railregen.textfiles import load_yaml, safe_load


def _q(unit: str, **bounds) -> Field:
    return Field(json_schema_extra={"unit": unit}, **bounds)


class _Model(StrictNumbers):
    model_config = ConfigDict(extra="forbid", frozen=True)


class LinearDamper(_Model):
    """Linear viscous damper ``F = c·v`` (seed 001 Table 4: 19.6 kN·s/m primary)."""

    type: Literal["linear"] = "linear"
    name: str = "linear"
    description: str = ""
    damping: Annotated[float, _q("N*s/m", gt=0, le=1e7)]
    stroke: Annotated[float, _q("m", gt=0, le=2.0)] = 0.15
    provenance: dict[str, str] = {}


class BilinearDamper(_Model):
    """Bilinear viscous damper with optional series joint stiffness (Maxwell, EN 13802)."""

    type: Literal["bilinear"] = "bilinear"
    name: str = "bilinear"
    description: str = ""
    damping_low: Annotated[float, _q("N*s/m", gt=0, le=1e7)]
    damping_high: Annotated[float, _q("N*s/m", gt=0, le=1e7)]
    knee_velocity: Annotated[float, _q("m/s", gt=0, le=10)]
    series_stiffness: Annotated[float, _q("N/m", ge=0, le=1e10)] = 0.0
    stroke: Annotated[float, _q("m", gt=0, le=2.0)] = 0.15
    provenance: dict[str, str] = {}


class Cylinder(_Model):
    piston_area: Annotated[float, _q("m^2", gt=0, le=0.1)]
    rod_side_area: Annotated[float, _q("m^2", gt=0, le=0.1)]
    stroke: Annotated[float, _q("m", gt=0, le=2.0)] = 0.15
    seal_friction: Annotated[float, _q("N", ge=0, le=1e5)] = 0.0
    seal_friction_velocity: Annotated[float, _q("m/s", gt=0, le=1.0)] = 1e-3
    compressible: bool = False
    bulk_modulus: Annotated[float, _q("Pa", gt=1e7, le=1e11)] = 1.5e9
    dead_volume: Annotated[float, _q("m^3", gt=0, le=0.1)] = 5e-5

    @model_validator(mode="after")
    def _annulus_smaller(self) -> Cylinder:
        if self.rod_side_area >= self.piston_area:
            raise ValueError(
                f"rod_side_area = {self.rod_side_area} must be smaller than piston_area = "
                f"{self.piston_area} (annulus = piston area minus rod area)")
        return self


class Fluid(_Model):
    density: Annotated[float, _q("kg/m^3", gt=500, le=1500)] = 870.0
    viscosity: Annotated[float, _q("Pa*s", gt=1e-4, le=10)] = 0.04


class Lines(_Model):
    length: Annotated[float, _q("m", ge=0, le=50)] = 1.0
    diameter: Annotated[float, _q("m", gt=1e-3, le=0.2)] = 0.012
    high_pressure_volume: Annotated[float, _q("m^3", gt=1e-7, le=0.1)] = 1e-4
    high_pressure_bulk_modulus: Annotated[float, _q("Pa", gt=1e7, le=1e11)] = 1.0e9


class CheckValves(_Model):
    flow_coefficient: Annotated[float, _q("m^3/(s*Pa^0.5)", gt=0, le=1.0)]
    cracking_pressure: Annotated[float, _q("Pa", ge=0, le=1e7)] = 3e4
    transition_pressure: Annotated[float, _q("Pa", gt=0, le=1e6)] = 1e3
    leakage_conductance: Annotated[float, _q("m^3/(s*Pa)", gt=0, le=1e-8)] = 1e-13


class Accumulator(_Model):
    kind: Literal["gas", "spring", "none"] = "gas"
    capacity: Annotated[float, _q("m^3", gt=0, le=0.1)] = 5e-4
    preload: Annotated[float, _q("Pa", ge=0, le=5e7)] = 2e6
    polytropic_exponent: Annotated[float, _q("1", ge=1.0, le=1.67)] = 1.4
    compliance: Annotated[float, _q("m^3/Pa", gt=0, le=1e-6)] = 2.964e-11
    port_constant: Annotated[float, _q("m^3/(s*Pa^0.5)", gt=0, le=10)] = 0.0038
    port_transition_pressure: Annotated[float, _q("Pa", gt=0, le=1e6)] = 1e3


class Motor(_Model):
    displacement: Annotated[float, _q("m^3/rev", gt=1e-8, le=1e-2)]
    mechanical_efficiency: Annotated[float, _q("1", gt=0, le=1)] = 0.95
    volumetric_efficiency: Annotated[float, _q("1", gt=0, le=1)] = 0.95
    flow_resistance: Annotated[float, _q("Pa*s/m^3", ge=0, le=1e12)] = 0.0
    friction_torque: Annotated[float, _q("N*m", ge=0, le=100)] = 0.0
    friction_speed: Annotated[float, _q("rad/s", gt=0, le=100)] = 1.0
    viscous_friction: Annotated[float, _q("N*m*s", ge=0, le=10)] = 0.0
    leakage_pressure_scale: Annotated[float, _q("Pa", gt=0, le=1e6)] = 1e4


class Generator(_Model):
    shaft_inertia: Annotated[float, _q("kg*m^2", ge=0, le=10)]
    torque_constant: Annotated[float, _q("N*m/A", gt=0, le=100)]
    emf_constant: Annotated[float, _q("V*s/rad", gt=0, le=100)]
    inductance: Annotated[float, _q("H", ge=0, le=10)]
    internal_resistance: Annotated[float, _q("ohm", gt=0, le=1e5)]
    load_resistance: Annotated[float, _q("ohm", gt=0, le=1e6)]

    @model_validator(mode="after")
    def _consistent(self) -> Generator:
        if self.torque_constant < self.emf_constant * (1 - 1e-12):
            raise ValueError(
                f"torque_constant = {self.torque_constant} < emf_constant = {self.emf_constant}: "
                "in SI units K_T >= K_E (K_T < K_E would create energy)")
        if self.shaft_inertia == 0.0 and self.inductance > 0.0:
            raise ValueError(
                "shaft_inertia = 0 requires inductance = 0 (massless-shaft quasi-static limit); "
                "give shaft_inertia > 0 to model the inductance")
        return self


class RegenerativeDamper(_Model):
    """Hydraulic–electric regenerative damper (PSRD of seed 001, HERD of seed 002)."""

    type: Literal["regenerative"] = "regenerative"
    name: str = "regenerative"
    description: str = ""
    cylinder: Cylinder
    fluid: Fluid = Fluid()
    lines: Lines = Lines()
    check_valves: CheckValves
    accumulator: Accumulator = Accumulator()
    motor: Motor
    generator: Generator
    provenance: dict[str, str] = {}

    @property
    def stroke(self) -> float:
        return self.cylinder.stroke


DamperConfig = Annotated[LinearDamper | BilinearDamper | RegenerativeDamper,
                         Field(discriminator="type")]


class _DamperHolder(_Model):
    damper: DamperConfig


PRESETS = ("linear", "linear-secondary", "bilinear", "psrd", "herd", "herd-secondary")


def _preset_dir():
    return resources.files("railregen.config") / "presets" / "dampers"


def damper_from_dict(data: dict, source: str = "damper") -> LinearDamper | BilinearDamper | \
        RegenerativeDamper:
    """Validate a damper mapping; bad input raises a one-line :class:`RailregenInputError`."""
    if not isinstance(data, dict):
        raise RailregenInputError(f"{source}: expected a mapping of damper fields, got {data!r}")
    if "type" not in data:
        raise RailregenInputError(
            f"{source}.type: missing (allowed: linear, bilinear, regenerative)")
    return validate(_DamperHolder, {"damper": data}).damper


def load_damper(name_or_path: str | Path) -> LinearDamper | BilinearDamper | RegenerativeDamper:
    """Load a damper preset by name (see :data:`PRESETS`) or from a YAML file."""
    if isinstance(name_or_path, str) and name_or_path in PRESETS:
        data = safe_load((_preset_dir() / f"{name_or_path}.yaml").read_text())
    else:
        path = Path(name_or_path)
        if path.suffix.lower() not in (".yaml", ".yml"):
            raise RailregenInputError(
                f"damper = {str(name_or_path)!r}: unknown damper preset or file (allowed "
                f"presets: {', '.join(PRESETS)}; or a path to a .yaml file)")
        data = load_yaml(path, "damper file")
    return damper_from_dict(data, "damper")


def preset_yaml(name: str) -> str:
    """Text of a shipped damper preset (with its provenance comments)."""
    if name not in PRESETS:
        raise RailregenInputError(
            f"damper = {name!r}: unknown preset (allowed: {', '.join(PRESETS)})")
    return (_preset_dir() / f"{name}.yaml").read_text()


def with_load_resistance(damper: RegenerativeDamper, r_load: float) -> RegenerativeDamper:
    """Copy of a regenerative damper with another external load resistance (validated)."""
    data = damper.model_dump()
    data["generator"]["load_resistance"] = r_load
    return damper_from_dict(data, "damper")


# stop stiffness of an empty (or full) accumulator: the piston/bladder end stop takes up 1e-5 of
# the capacity per preload pressure (a very stiff but finite compliance)
_STOP_FRACTION = 1e-5


def to_params(damper) -> np.ndarray:
    """Pack a validated damper into the flat parameter vector of :mod:`railregen.damper.layout`."""
    p = np.zeros(L.NP)
    p[L.STROKE] = damper.stroke
    if isinstance(damper, LinearDamper):
        p[L.KIND] = L.LINEAR
        p[L.C_LOW] = p[L.C_HIGH] = damper.damping
        p[L.V_KNEE] = 1e9
        return p
    if isinstance(damper, BilinearDamper):
        p[L.KIND] = L.BILINEAR
        p[L.C_LOW] = damper.damping_low
        p[L.C_HIGH] = damper.damping_high
        p[L.V_KNEE] = damper.knee_velocity
        p[L.K_SERIES] = damper.series_stiffness
        return p
    c, f, ln, cv, acc, m, g = (damper.cylinder, damper.fluid, damper.lines, damper.check_valves,
                               damper.accumulator, damper.motor, damper.generator)
    p[L.KIND] = L.REGENERATIVE
    p[L.A_CAP] = c.piston_area
    p[L.A_ROD] = c.rod_side_area
    p[L.F_SEAL] = c.seal_friction
    p[L.V_SEAL] = c.seal_friction_velocity
    p[L.COMPRESSIBLE] = 1.0 if c.compressible else 0.0
    p[L.BULK_MODULUS] = c.bulk_modulus
    p[L.V_DEAD] = c.dead_volume
    p[L.DENSITY] = f.density
    p[L.VISCOSITY] = f.viscosity
    p[L.R_PIPE] = laminar_pipe_resistance(ln.length, ln.diameter, f.viscosity)
    p[L.PIPE_D] = ln.diameter if ln.length > 0 else 0.0
    p[L.CV_COEFF] = cv.flow_coefficient
    p[L.CV_CRACK] = cv.cracking_pressure
    p[L.CV_PTRANS] = cv.transition_pressure
    p[L.CV_LEAK] = cv.leakage_conductance
    p[L.V_LINE] = ln.high_pressure_volume
    p[L.BULK_LINE] = ln.high_pressure_bulk_modulus
    p[L.ACC_KIND] = {"none": L.ACC_NONE, "gas": L.ACC_GAS, "spring": L.ACC_SPRING}[acc.kind]
    p[L.ACC_PORT] = acc.port_constant
    p[L.ACC_PTRANS] = acc.port_transition_pressure
    p[L.ACC_CAPACITY] = acc.capacity
    p[L.ACC_PRELOAD] = acc.preload
    p[L.ACC_EXPONENT] = acc.polytropic_exponent
    p[L.ACC_COMPLIANCE] = acc.compliance
    p[L.ACC_STOP] = max(acc.preload, 1e5) / (_STOP_FRACTION * acc.capacity)
    p[L.P_ATM] = 101325.0
    p[L.DISPLACEMENT] = m.displacement
    p[L.ETA_MECH] = m.mechanical_efficiency
    p[L.ETA_VOL] = m.volumetric_efficiency
    p[L.F_HM] = m.flow_resistance
    p[L.T_FRICTION] = m.friction_torque
    p[L.W_FRICTION] = m.friction_speed
    p[L.B_VISCOUS] = m.viscous_friction
    p[L.P_LEAK_SCALE] = m.leakage_pressure_scale
    p[L.INERTIA] = g.shaft_inertia
    p[L.K_TORQUE] = g.torque_constant
    p[L.K_EMF] = g.emf_constant
    p[L.INDUCTANCE] = g.inductance
    p[L.R_INTERNAL] = g.internal_resistance
    p[L.R_LOAD] = g.load_resistance
    return L.derive(p)


def quasi_static_damping(damper: RegenerativeDamper) -> tuple[float, float]:
    """Equivalent damping [N·s/m] in compression and extension from seed 002 eq. 12 with A².

    ``c_i = 4π²·η_V·K_T·K_E·A_i²/(D_M²·η_M·(R_in + R_B))`` for ``i = A`` (compression, the rod-free
    chamber delivers) and ``i = B`` (extension). Valve, line and friction losses add to this.
    """
    m, g = damper.motor, damper.generator
    k = (4 * np.pi**2 * m.volumetric_efficiency * g.torque_constant * g.emf_constant
         / (m.displacement**2 * m.mechanical_efficiency
            * (g.internal_resistance + g.load_resistance)))
    return k * damper.cylinder.piston_area**2, k * damper.cylinder.rod_side_area**2
