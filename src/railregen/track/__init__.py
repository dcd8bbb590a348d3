"""Track excitation: irregularity spectra and synthesis, measured data, designed geometry,
speed profiles, and the per-wheel excitation the vehicle model consumes (docs/track.md)."""

from railregen.track.excitation import WheelExcitation, wheel_excitation
from railregen.track.geometry import (
    CURVE_PRESETS,
    Curve,
    DesignedTrack,
    Straight,
    TrackGeometry,
    Transition,
    preset_track,
)
from railregen.track.irregularity import (
    COMPONENTS,
    RAIL_SIGNALS,
    SPECTRUM_NAMES,
    RailIrregularity,
    SpectrumSet,
    spectrum_set,
    synthesise_irregularity,
    theoretical_rms,
)
from railregen.track.measured import load_measured_irregularity, read_irregularity_csv
from railregen.track.speed import SpeedProfile

__all__ = [
    "COMPONENTS",
    "CURVE_PRESETS",
    "RAIL_SIGNALS",
    "SPECTRUM_NAMES",
    "Curve",
    "DesignedTrack",
    "RailIrregularity",
    "SpectrumSet",
    "SpeedProfile",
    "Straight",
    "TrackGeometry",
    "Transition",
    "WheelExcitation",
    "load_measured_irregularity",
    "preset_track",
    "read_irregularity_csv",
    "spectrum_set",
    "synthesise_irregularity",
    "theoretical_rms",
    "wheel_excitation",
]
