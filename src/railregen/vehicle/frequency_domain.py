"""Frequency-domain fast path of the vertical vehicle: FRF × track PSD (design.md §3).

For linear(ised) dampers, the response PSDs of carbody acceleration and of each damper's
velocity follow from the FRF of :func:`railregen.vehicle.vertical.linearise` and the track
spectrum (:mod:`railregen.vehicle.linear_analysis`), giving RMS values and the expected mean
damper power ``c·∫S_v df`` in milliseconds. It is also the independent check of the time domain.
"""

from __future__ import annotations

import numpy as np

from railregen.config.scenario import Scenario
from railregen.track.irregularity import spectrum_set
from railregen.vehicle.linear_analysis import (
    frequency_grid,
    frequency_response,
    mean_power_linear_damper,
    mean_square_scatter,
    modal_analysis,
    rail_input_response,
    response_psd,
    response_rms,
)
from railregen.vehicle.vertical import (
    DOF_NAMES,
    NDOF,
    build_geometry,
    equivalent_damping,
    linearise,
)


def linear_prediction(sc: Scenario, duration: float | None = None) -> dict:
    """RMS damper velocities, mean damper powers and carbody RMS acceleration from FRF × PSD.

    ``duration`` [s], if given, adds the expected relative scatter of each mean square measured
    over that time (``linear_analysis.mean_square_scatter``) — what a time-domain run of that
    length should agree within.
    """
    v = sc.resolved_vehicle()
    primary, secondary = sc.resolved_dampers()
    geom = build_geometry(v)
    c = np.array([equivalent_damping(primary)] * 8 + [equivalent_damping(secondary)] * 4)
    M, C, K, K_r, C_r, _ = linearise(geom, v.contact_constant, c)
    spec = spectrum_set(sc.track)
    speed = sc.speed_kmh / 3.6
    modes = modal_analysis(M, C, K, list(DOF_NAMES))
    f = frequency_grid(speed, spec.wavelength_min, spec.wavelength_max, modes=modes)
    n_d = geom.damper_G.shape[0]
    D_q = np.zeros((n_d + 1, NDOF))
    D_v = np.zeros((n_d + 1, NDOF))
    D_a = np.zeros((n_d + 1, NDOF))
    D_v[:n_d] = geom.damper_G
    D_a[n_d, 0] = 1.0
    H = frequency_response(M, C, K, K_r, C_r, D_q, D_v, D_a, f)
    H_z, H_c = rail_input_response(H, f, speed, geom.contact_offsets, geom.contact_sides)
    S = response_psd(H_z, H_c, f, speed, spec.psd["vertical"], spec.psd["cross_level"],
                     spec.wavelength_min, spec.wavelength_max)
    out = {
        "damper_rms_velocity_m_s": [response_rms(S[:, i], f) for i in range(n_d)],
        "damper_mean_power_W": [mean_power_linear_damper(c[i], S[:, i], f) for i in range(n_d)],
        "carbody_rms_acceleration_z_m_s2": response_rms(S[:, n_d], f),
        "frequency_Hz": f,
    }
    if duration is not None:
        out["mean_square_scatter"] = [mean_square_scatter(S[:, i], f, duration)
                                      for i in range(n_d + 1)]
    return out
