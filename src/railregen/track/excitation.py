"""Track excitation at every wheel on a fixed time grid — what the vehicle model consumes.

Wheel i sits ``wheel_offsets[i]`` ahead of the vehicle reference point (rear wheels have smaller
offsets), so at time t it is at track distance ``s_i(t) = s_start + s(t) + offset_i`` with s(t)
the travelled distance of the speed profile: a rear wheel meets the same track later by
``Δoffset / v`` at constant speed.

Each rail signal η(x) is interpolated with a cubic spline (``scipy.interpolate.CubicSpline``;
η, η' and η'' continuous) and differentiated along the path:

``dη/dt = η'(s)·v``,  ``d²η/dt² = η''(s)·v² + η'(s)·a``,

with v and a the vehicle speed and acceleration. Designed curvature and cant, if a geometry is
given, follow the same way (piecewise linear in distance, so their second derivatives are
zero between breakpoints and are not returned).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from railregen.errors import RailregenInputError
from railregen.track.irregularity import RAIL_SIGNALS


@dataclass(frozen=True, eq=False)
class WheelExcitation:
    """Excitation at every wheel on a fixed time grid.

    Attributes
    ----------
    time : numpy.ndarray, shape (n_time,)
        Time grid [s], ``k / sample_rate``.
    wheel_offsets : numpy.ndarray, shape (n_wheels,)
        Wheel positions ahead of the reference point [m].
    distance : numpy.ndarray, shape (n_wheels, n_time)
        Track distance of each wheel [m].
    vehicle_speed, vehicle_acceleration : numpy.ndarray, shape (n_time,)
        Speed [m/s] and longitudinal acceleration [m/s²].
    displacement, velocity, acceleration : dict of numpy.ndarray, shape (n_wheels, n_time)
        Per rail signal (``left_vertical``, ``right_vertical``, ``left_lateral``,
        ``right_lateral``): irregularity [m], its time derivative [m/s] and second time
        derivative [m/s²] at each wheel.
    geometry : dict of numpy.ndarray, shape (n_wheels, n_time)
        ``curvature`` [1/m], ``curvature_rate`` dκ/dt [1/(m·s)], ``cant`` [m] and ``cant_rate``
        dh/dt [m/s] at each wheel; zeros on straight track or without a geometry.
    """

    time: np.ndarray
    wheel_offsets: np.ndarray
    distance: np.ndarray
    vehicle_speed: np.ndarray
    vehicle_acceleration: np.ndarray
    displacement: dict[str, np.ndarray]
    velocity: dict[str, np.ndarray]
    acceleration: dict[str, np.ndarray]
    geometry: dict[str, np.ndarray]

    def stacked(self, kind="displacement"):
        """One array of shape (4, n_wheels, n_time) in the order of ``RAIL_SIGNALS``."""
        d = getattr(self, kind)
        return np.stack([d[n] for n in RAIL_SIGNALS])


def wheel_excitation(irregularity, speed_profile, wheel_offsets, sample_rate, duration=None,
                     start_distance=None, geometry=None):
    """Rail irregularity (and designed geometry) at every wheel versus time.

    Parameters
    ----------
    irregularity : RailIrregularity
        Rail signals on a distance grid.
    speed_profile : SpeedProfile
        Vehicle speed against time.
    wheel_offsets : array_like
        Positions of the wheels (wheelsets) ahead of the vehicle reference point [m], e.g.
        ``[+10.0, +7.5, −7.5, −10.0]`` for a CRH380A-like car (±8.75 m bogie pivots, 2.5 m
        wheelbase).
    sample_rate : float
        Output sampling rate [Hz], > 0.
    duration : float, optional
        Length of the time grid [s]; default until the leading wheel reaches the end of the
        irregularity data.
    start_distance : float, optional
        Track distance of the reference point at t = 0 [m]; default puts the rearmost wheel on
        the first irregularity sample.
    geometry : TrackGeometry, optional
        Designed curvature and cant.

    Returns
    -------
    WheelExcitation
    """
    offsets = np.atleast_1d(np.asarray(wheel_offsets, float))
    if offsets.ndim != 1 or offsets.size == 0 or not np.all(np.isfinite(offsets)):
        raise RailregenInputError(
            f"wheel_offsets={wheel_offsets!r}; allowed: a non-empty list of finite numbers (m)")
    if not (isinstance(sample_rate, int | float) and math.isfinite(sample_rate)
            and 0 < sample_rate <= 1e5):
        raise RailregenInputError(
            f"sample_rate={sample_rate!r} Hz is out of range; allowed: (0, 100000] Hz")
    x_first, x_last = irregularity.start, irregularity.end
    s_start = x_first - offsets.min() if start_distance is None else float(start_distance)
    if s_start + offsets.min() < x_first - 1e-9:
        raise RailregenInputError(
            f"start_distance={s_start:g} m puts a wheel before the track data; allowed: ≥ "
            f"{x_first - offsets.min():g} m")
    room = x_last - (s_start + offsets.max())
    if room <= 0:
        raise RailregenInputError(
            f"track length={irregularity.end - irregularity.start:g} m is shorter than the "
            f"wheel span; allowed: > {offsets.max() - offsets.min():g} m")
    t_max = float(speed_profile.time_at(room))
    if duration is None:
        if not math.isfinite(t_max):
            raise RailregenInputError(
                "duration=None but the train stops before the end of the track; allowed: an "
                "explicit duration (s)")
        duration = t_max
    elif not (isinstance(duration, int | float) and 0 < duration <= t_max * (1 + 1e-12)):
        raise RailregenInputError(
            f"duration={duration!r} s is out of range; allowed: (0, {t_max:g}] s (leading wheel "
            f"stays on the track data)")
    n_time = int(math.floor(duration * sample_rate + 1e-9)) + 1
    time = np.arange(n_time) / sample_rate
    travelled = speed_profile.distance(time)
    v = speed_profile.speed(time)
    acc = speed_profile.acceleration(time)
    dist = s_start + travelled[None, :] + offsets[:, None]
    x = irregularity.distance
    disp, vel, accel = {}, {}, {}
    for name, y in irregularity.signals().items():
        spline = CubicSpline(x, y)
        eta = spline(dist)
        d1 = spline(dist, 1)
        d2 = spline(dist, 2)
        disp[name] = eta
        vel[name] = d1 * v
        accel[name] = d2 * v**2 + d1 * acc
    if geometry is None:
        zero = np.zeros_like(dist)
        geo = {"curvature": zero, "curvature_rate": zero.copy(), "cant": zero.copy(),
               "cant_rate": zero.copy()}
    else:
        g = geometry.evaluate(dist)
        geo = {"curvature": g["curvature"], "curvature_rate": g["curvature_rate"] * v,
               "cant": g["cant"], "cant_rate": g["cant_rate"] * v}
    return WheelExcitation(time=time, wheel_offsets=offsets, distance=dist, vehicle_speed=v,
                           vehicle_acceleration=acc, displacement=disp, velocity=vel,
                           acceleration=accel, geometry=geo)
