"""Modal analysis of the linearised vertical vehicle (``railregen modes``)."""

from __future__ import annotations

from railregen.config.scenario import Scenario
from railregen.vehicle.linear_analysis import modal_analysis
from railregen.vehicle.vertical import DOF_NAMES, build_geometry, equivalent_damping, linearise


def vehicle_modes(sc: Scenario, undamped: bool = False):
    """Natural frequencies, damping ratios and names of the linearised vehicle's modes.

    Regenerative dampers enter with their equivalent linear coefficient
    (:func:`railregen.vehicle.vertical.equivalent_damping`).
    """
    v = sc.resolved_vehicle()
    primary, secondary = sc.resolved_dampers()
    geom = build_geometry(v)
    c = [equivalent_damping(primary)] * 8 + [equivalent_damping(secondary)] * 4
    M, C, K, _, _, _ = linearise(geom, v.contact_constant, c)
    if undamped:
        C = 0 * C
    return modal_analysis(M, C, K, list(DOF_NAMES))
