"""Wheel–rail contact force element of one wheelset for the 3-D vehicle (issue #5).

Given the wheelset's motion relative to the track-following frame and the rails' irregularity,
:func:`wheelset_contact` (compiled) returns the total force and moment the two rails exert on
the wheelset and, per contact point, the normal force, creepages, creep forces, contact angle,
contact ellipse and Tγ. :func:`wheel_rail_args` builds, once, everything it needs. The model,
its derivation and its validation are in ``docs/wheel_rail.md``; the equations are summarised
here.

Frame (as :mod:`railregen.vehicle.vertical`): x forward, **y to the left**, z up; roll φ
positive left side up, yaw ψ positive nose left. σ = +1 for the left wheel, −1 for the right.

Geometry (per wheel, referred to its own rail). The contact search of
:mod:`railregen.contact.geometry` (minimum vertical distance, 2-D) is run for ONE wheel against
its rail, with the axle centre at the height ``h_c`` of the centred, rigidly touching wheelset,
on a grid of the wheel's lateral displacement towards its rail ``u`` and of its roll φ_s
(positive lifting it, :data:`ROLL_NODES`). The wheel profile is split into **branches** at the
humps between the contact points of the rigid wheelset's jumps onto the flange
(:func:`branch_splits`); the first is the **tread**, the others make the **flange** point. Per
branch, roll node and grid row the table holds the smallest vertical distance ``g`` on that part
of the wheel (continuous in u), its slope ``dg/du = −tan γ`` (envelope theorem), the contact
point (lateral arm from the axle centre, height z_c below it, rolling radius, contact angle γ,
wheel coordinate) and the Hertz data of its curvatures. The left wheel uses the same table (the
profiles are mirror images), unless the wheelset is not symmetric (different wheel profiles,
radii, rails or inclinations left and right, a :class:`~railregen.contact.geometry.
WheelsetPair`): then each side has its own branches, concatenated along the branch axis (left
first, ``ipar[5:9]`` their ranges), with the gaps of both referred to one axle height (the mean
of the two wheels' centred heights), so that at z = 0 a smaller wheel stands off its rail and
the roll of the loaded wheelset follows from the contact forces.

Normal contact (elastic; Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics*, ch. "Wheel–rail
contact", the penetration of the rigid-contact tables). With the wheelset at height z, roll φ,
the wheel's lateral position relative to its rail ``u_L = y − y_rail,L``,
``u_R = −(y − y_rail,R)``, its roll ``φ_L = φ``, ``φ_R = −φ`` and the rail's vertical
displacement ``z_r``, each of the two roll nodes φ_j around φ_s gives the gap with the rest of
the roll, ε = φ_s − φ_j, as a translation of the contact region, and the two are blended with
the smoothstep weight s = w²(3 − 2w), w = (φ_s − φ_j)/Δφ (C¹ in φ_s)::

    gap_j = g_j(u + arm·(cos ε − 1) − z_c·sin ε) + arm·sin ε + z_c·(cos ε − 1)
    gap = (1 − s)·gap_j + s·gap_j+1
    δ = −(gap + z − z_r)·cos γ  (approach along the normal),   N = (δ/G)^{3/2}, 0 if δ ≤ 0

(to first order the translation is the lever ``arm + tan γ·z_c`` of
:func:`railregen.contact.geometry.wheel_contacts`; Hertz, reference.md §3b, G from the tabulated
curvatures or the given ``contact_constant``). Look-ups in u are C¹: ``g`` by a cubic Hermite
with its exact slopes, the point data (arm, z_c, r, γ, G, a₁, b₁) by the quadratic B-spline of
the rows (variation diminishing: no overshoot at contact-point jumps), :func:`_bspline_nb`.
Each node's point data get the first-order roll correction ε·R (:func:`_roll_corrections`), so
the blend keeps the accuracy of a linear one; the forces are C¹ in y, roll and z (docs,
"Smoothness").

Kinematics (rigid wheelset, Garg & Dukkipati, *Dynamics of Railway Vehicle Systems* ch. 4; the
slip velocity of the wheel's material point at the contact relative to the rail, over V). With
Ω = V/r₀ + spin_dev (r₀: centred rolling radius), κ_c = κ·cos(cant), contact point at
(y_c, z_c) from the wheelset centre, rail rates ẏ_r, ż_r::

    v_x = V − V·κ_c·(y + y_c) − ψ̇·y_c − Ω·r·cos ψ
    v_y = ẏ − φ̇·z_c − Ω·r·sin ψ − ẏ_r,        v_z = ż + φ̇·y_c − ż_r
    ξ_x = v_x/V,   ξ_y = (v_y·cos γ + σ·v_z·sin γ)/V
    φ_spin = [(V·κ_c + ψ̇)·cos γ − σ·Ω·sin(γ − σ·φ_rel)]/V

Contact frame: e_x forward, e_t = (0, cos γ, σ sin γ), e_n = (0, −σ sin γ, cos γ) (into the
wheel). Creep forces on the wheel by :func:`railregen.contact.creep.creep_forces_nb`; force
``N·e_n + F_x·e_x + F_y·e_t`` at the contact point, moment ``p × F + M_z·e_n`` about the
wheelset centre. Tγ = |F_x ξ_x| + |F_y ξ_y| (+ |M_z φ|), as :func:`railregen.contact.wear.
wear_number`.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

from railregen.contact import geometry as geo
from railregen.contact._checks import check_choice, check_range
from railregen.contact.creep import LAW_CODES, LAWS, MAX_MESH, creep_forces_nb
from railregen.contact.fastsim import DEFAULT_MESH, PRESSURES
from railregen.contact.hertz import MAX_CURVATURE_RATIO, hertz_contact
from railregen.contact.kalker import MAX_AXIS_RATIO, MIN_AXIS_RATIO
from railregen.contact.profiles import standard_profile
from railregen.diskcache import cached_arrays
from railregen.errors import RailregenInputError

CONTACT_OUTPUTS = ("normal_force", "creepage_long", "creepage_lat", "creepage_spin",
                   "creep_force_long", "creep_force_lat", "spin_moment", "contact_angle",
                   "rolling_radius", "semi_axis_a", "semi_axis_b", "t_gamma", "t_gamma_spin",
                   "contact_y", "creep_power", "rail_power", "normal_power", "elastic_energy",
                   "force_y", "force_z")
"""Per-contact outputs (rows of ``out``); units in :data:`OUTPUT_UNITS`. ``force_y``,
``force_z``: the rail's force on the wheel at the point, N·e_n + F_y·e_t, in the track frame
(y left, z up; summed over the point's branches): what a moving rail (the track layer,
docs/full_model.md "Track layer") receives back, exactly the share of ``forces`` F_y, F_z of
that wheel. The four before them are the
contact's energy channels (summed over the point's branches; docs/full_model.md "Energy
balance"): ``creep_power`` = F_x·v_x + F_y·v_t + M_z·ω_n, the power of the creep forces and
spin moment on the wheel's slip against the rail (≤ 0: the frictional dissipation);
``rail_power`` = (N·e_n + F_y·e_t)·(0, ẏ_r, ż_r), the power the moving rail (irregularity
rate) delivers; ``normal_power`` = N·e_n·(0, ẏ − φ̇·z_c − ẏ_r, ż + φ̇·y_c − ż_r), the normal
force's power on the wheelset's own motion relative to the rail (≈ −dE/dt of the Hertz
contact; the rolling term −Ω·r·sin ψ is left out, it belongs to the prescribed motion);
``elastic_energy`` = (2/5)·N·δ, the Hertz contact's elastic energy ∫N dδ."""
N_CONTACT_OUT = len(CONTACT_OUTPUTS)
N_POINTS = 4
"""Contact points per wheelset, in this order: left tread, right tread, left flange, right
flange."""
POINT_NAMES = ("left_tread", "right_tread", "left_flange", "right_flange")
OUTPUT_UNITS = {"normal_force": "N", "creepage_long": "1", "creepage_lat": "1",
                "creepage_spin": "1/m", "creep_force_long": "N", "creep_force_lat": "N",
                "spin_moment": "N m", "contact_angle": "rad", "rolling_radius": "m",
                "semi_axis_a": "m", "semi_axis_b": "m", "t_gamma": "N", "t_gamma_spin": "N",
                "contact_y": "m", "creep_power": "W", "rail_power": "W", "normal_power": "W",
                "elastic_energy": "J", "force_y": "N", "force_z": "N"}
FORCE_NAMES = ("F_x", "F_y", "F_z", "M_x", "M_y", "M_z")

(O_N, O_XI_X, O_XI_Y, O_SPIN, O_FX, O_FY, O_MZ, O_ANGLE, O_RADIUS, O_A, O_B, O_TG, O_TGS,
 O_Y, O_P_CREEP, O_P_RAIL, O_P_NORMAL, O_E_ELASTIC, O_F_Y, O_F_Z) = range(N_CONTACT_OUT)

# table columns, tab[roll node, branch, column, row] (the element reads it as
# tab[roll node, branch, row, column], :func:`kernel_table`); branch 0 tread, then the flange
(C_GAP, C_SLOPE, C_ARM, C_ZREL, C_RADIUS, C_ANGLE, C_G, C_A1, C_B1, C_YWHEEL,
 C_VALID) = range(11)
R_OFF = 9
"""Column of the roll correction of point column c (C_ARM … C_YWHEEL): its rate with the roll
at fixed u beyond what the translation of the contact region gives [unit/rad], ``c + R_OFF``."""
N_COLS = C_YWHEEL + R_OFF + 1
NO_CONTACT_GAP = 1.0
"""Gap stored where a branch has no point on the rail [m] (never active)."""
CLEAR_GAP = 2e-3
"""Gap at one roll node beyond which a branch is not evaluated at the other [m]: neighbouring
nodes (0.5 mrad apart) differ by less than |lever|·0.5 mrad < 1 mm."""

# scalar parameters, par[...]
(P_U0, P_DU, P_R0, P_MU, P_GS, P_NU, P_KA, P_KS, P_VMIN, P_HALF_SPAN, P_PHI0,
 P_DPHI) = range(12)
N_PAR = 12
MIN_SPEED = 0.5
"""Speed below which the creepages are divided by this value instead of V [m/s]."""


# --- table (Python side) ----------------------------------------------------------------------

MIN_HUMP = 10e-6
"""Least rise of the vertical distance between the two points of a contact jump for them to
be separate contact branches [m]; below it the profiles are conformal there (S1002's flange
root on the 60E1 gauge corner: 10⁻¹² m) and the contact slides across in one branch."""


def _hump(pair, jump):
    """``(s, height)`` of the highest local maximum of the vertical distance between the two
    contact points of a jump of the right wheel (rigid roll at the jump)."""
    lo, hi = sorted((jump["s_before"], jump["s_after"]))
    phi = geo.solve_wheelset(pair, jump["y_w"]).roll
    yt, zt = geo._rolled(pair, jump["y_w"], phi, pair.s, pair.zw)
    idx = np.nonzero((pair.s > lo) & (pair.s < hi))[0]
    d = zt[idx] - geo._rail_z(pair, yt[idx])
    peaks = np.nonzero((d[1:-1] >= d[:-2]) & (d[1:-1] >= d[2:]))[0] + 1
    if peaks.size == 0:
        return float(pair.s[idx[0]]), 0.0
    k = peaks[np.argmax(d[peaks])]
    return float(pair.s[idx[k]]), float(d[k] - min(d[0], d[-1]))


def branch_splits(pair, table=None):
    """Wheel coordinates that split the wheel profile into contact branches [m], descending.

    One split per contact-point jump of the rigid wheelset onto the flange side
    (:func:`railregen.contact.geometry.contact_jumps` with the angle after the jump at least
    ``geometry.FLANGE_ANGLE``) whose hump is at least :data:`MIN_HUMP`: the hump of the
    vertical distance between the two points at the jump. The first branch (s above the first
    split) is the tread, the others the flange (S1002 on 60E1 1:40: one split, at −25.1 mm,
    hump 42 µm; the flank jump at 6.28 mm is conformal, hump 10⁻¹² m). Without such a jump,
    one split where the wheel slope first reaches ``FLANGE_ANGLE``.
    """
    if table is None:
        table = geo.contact_table(pair, 0.012, 1e-4)
    splits = []
    for j in geo.contact_jumps(pair, table, "right"):
        if j["y_w"] > 0 and j["angle_after"] >= geo.FLANGE_ANGLE:
            s_hump, height = _hump(pair, j)
            if height >= MIN_HUMP:
                splits.append(s_hump)
    if not splits:
        slope = np.arctan(-pair.dzw)     # positive on the flange side (s < 0) of the wheel
        idx = np.nonzero((pair.s < 0) & (slope >= geo.FLANGE_ANGLE))[0]
        if idx.size == 0:
            raise RailregenInputError(
                f"wheel profile {pair.wheel.name!r}: no flange found (no slope above "
                f"{math.degrees(geo.FLANGE_ANGLE):g} deg on the flange side)")
        splits = [float(pair.s[idx[-1]])]
    return sorted(splits, reverse=True)


def _branch_points(pair, u, phi, s_lo, s_hi):
    """Lowest point of the vertical distance on the wheel part s_lo < s < s_hi, per row.

    The wheel (axle centre at height 0) is shifted by each ``u`` towards its rail and rolled
    by ``phi`` (positive lifting it), as :func:`railregen.contact.geometry.wheel_contacts`.

    Returns
    -------
    list
        Per row ``(WheelContact, interior)``, or ``None`` where that part does not face the
        rail; ``interior`` is False where the lowest point is the part's end.
    """
    ns = pair.s.size
    yt, zt = geo._rolled(pair, u[:, None], phi, pair.s[None, :], pair.zw[None, :])
    zt = np.broadcast_to(zt, yt.shape)
    yr = yt - pair.rail_offset
    ok = ((yr > pair.rail.y[0]) & (yr < pair.rail.y[-1])
          & (pair.s > s_lo)[None, :] & (pair.s < s_hi)[None, :])
    d = np.full(yt.shape, np.inf)
    d[ok] = zt[ok] - geo._rail_z(pair, yt[ok])
    k = np.argmin(d, axis=1)
    rows = np.arange(u.size)
    km, kp = np.clip(k - 1, 0, ns - 1), np.clip(k + 1, 0, ns - 1)
    has = ok.sum(axis=1) >= 3
    interior = has & (k > 0) & (k < ns - 1) & ok[rows, km] & ok[rows, kp]
    s = pair.s[k].astype(float)
    if np.any(interior):
        s_ref, good = geo._refine(pair, u[interior], phi, pair.s[km[interior]],
                                  pair.s[kp[interior]])
        s[interior] = np.where(good, s_ref, s[interior])
    ytr, ztr = geo._rolled(pair, u, phi, s, pair.wheel.spline(s))
    ztr = np.broadcast_to(ztr, ytr.shape)
    zrail = geo._rail_z(pair, ytr)
    lever = (ytr - u) + geo._rail_z(pair, ytr, 1) * ztr
    out = []
    for i in range(u.size):
        if not has[i]:
            out.append(None)
            continue
        c = geo.WheelContact(float(ztr[i] - zrail[i]), float(s[i]), float(ytr[i]),
                             float(zrail[i]), float(ytr[i] - pair.rail_offset), float(lever[i]))
        out.append((c, bool(interior[i])))
    return out


ROLL_NODES = np.round(np.arange(-24, 25) * 0.5e-3, 12)
"""Roll angles of each wheel (positive lifting it) at which the branch tables are built [rad]."""


def branch_table(pair, u_max, step, splits, young_modulus, poisson_ratio, rolls=ROLL_NODES,
                 h_ref=None):
    """Per-branch contact tables of one wheel against its rail (module docstring).

    Parameters
    ----------
    pair : railregen.contact.geometry.ContactPair
    u_max, step : float
        Grid −u_max … u_max of the wheel's lateral displacement towards its rail, spacing [m].
    splits : sequence of float
        Wheel coordinates separating the branches, descending (:func:`branch_splits`) [m].
    young_modulus, poisson_ratio : float
        Of wheel and rail (same steel) [Pa], [-].
    rolls : numpy.ndarray
        Uniform grid of the wheel's roll angle (positive lifting it), containing 0 [rad].
    h_ref : float, optional
        Height of the axle centre [m] at which the gaps are zero-referenced (the wheelset's
        z = 0); default this wheel's own centred height ``h_c`` (tread gap 0 at u = 0, zero
        roll). A wheelset with different wheels gives both sides one reference
        (:func:`wheel_rail_args`), so that a smaller wheel stands off its rail at z = 0.

    Returns
    -------
    tab : numpy.ndarray
        ``(len(rolls), len(splits) + 1, N_COLS, n)``: per roll and branch (tread first) the
        columns ``C_*`` and the roll corrections of the point columns (``c + R_OFF``); gaps
        relative to the axle height ``h_ref``.
    u : numpy.ndarray
        The grid [m].
    h_c : float
        This wheel's own centred axle height [m] (the tread touches at u = 0, zero roll).
    """
    n = int(math.floor(u_max / step + 1e-9))
    u = np.arange(-n, n + 1) * step
    edges = [np.inf, *splits, -np.inf]
    limits = [(edges[k + 1], edges[k]) for k in range(len(edges) - 1)]
    tab = np.zeros((len(rolls), len(limits), N_COLS, u.size))
    h_c = -_branch_points(pair, np.zeros(1), 0.0, *limits[0])[0][0].gap
    h_ref = h_c if h_ref is None else float(h_ref)
    for j, phi in enumerate(rolls):
        for k, (lo, hi) in enumerate(limits):
            tb = tab[j, k]
            for i, res in enumerate(_branch_points(pair, u, float(phi), lo, hi)):
                if res is None:
                    tb[C_GAP, i] = NO_CONTACT_GAP
                    tb[C_VALID, i] = -1.0
                    tb[C_RADIUS, i] = pair.setup.nominal_radius
                    tb[C_ZREL, i] = -pair.setup.nominal_radius
                    tb[C_A1, i] = tb[C_B1, i] = 1e-4
                    tb[C_G, i] = 1e-7
                    continue
                c, interior = res
                q = geo.point_quantities(pair, c, float(phi))
                tb[C_GAP, i] = c.gap + h_ref
                tb[C_SLOPE, i] = -math.tan(q["contact_angle"])
                tb[C_ARM, i] = c.y_track - u[i]
                tb[C_ZREL, i] = c.z_track + c.gap   # wheel point height rel. to the axle
                tb[C_RADIUS, i] = q["rolling_radius"]
                tb[C_ANGLE, i] = q["contact_angle"]
                tb[C_YWHEEL, i] = c.s
                tb[C_VALID, i] = 1.0 if interior else 0.0
                big_a = 0.5 * q["wheel_curvature_rolling"]
                big_b = 0.5 * (q["wheel_curvature_lateral"] + q["rail_curvature_lateral"])
                tb[C_A1, i] = big_a          # curvature sums for now, Hertz below
                tb[C_B1, i] = min(max(big_b, big_a / (0.5 * MAX_CURVATURE_RATIO)),
                                  0.5 * MAX_CURVATURE_RATIO * big_a)
            sel = tb[C_VALID] > -0.5
            if np.any(sel):
                hz = hertz_contact(tb[C_A1, sel], tb[C_B1, sel], 1.0, young_modulus,
                                   poisson_ratio)
                tb[C_G, sel] = hz.contact_constant
                tb[C_A1, sel] = hz.a
                tb[C_B1, sel] = hz.b
            _fill_boundary_rows(tb)
            _fill_rows_off_rail(tb)
    _roll_corrections(tab, rolls[1] - rolls[0], step)
    for j in range(tab.shape[0]):
        for k in range(tab.shape[1]):
            _fill_rows_off_rail(tab[j, k])      # their roll corrections
    return tab, u, h_c


_POINT_COLS = (C_ARM, C_ZREL, C_RADIUS, C_ANGLE, C_G, C_A1, C_B1, C_YWHEEL)


def _fill_boundary_rows(tb):
    """Rows whose lowest point is the branch's end (not a contact point): keep their gap and
    its slope (the rail slope there), take the point data of the nearest interior row."""
    good = np.nonzero(tb[C_VALID] > 0.5)[0]
    if good.size == 0:
        return
    for i in np.nonzero(tb[C_VALID] < 0.5)[0]:
        j = good[np.argmin(np.abs(good - i))]
        for c in _POINT_COLS:
            tb[c, i] = tb[c, j]


def _fill_rows_off_rail(tb):
    """Rows where the branch does not face the rail (gap NO_CONTACT_GAP, never loaded): point
    data and roll corrections of the nearest row that faces it, so that the B-spline look-up
    of a loaded row next to them reads no placeholder."""
    good = np.nonzero(tb[C_VALID] > -0.5)[0]
    if good.size == 0:
        return
    for i in np.nonzero(tb[C_VALID] < -0.5)[0]:
        j = good[np.argmin(np.abs(good - i))]
        for c in _POINT_COLS:
            tb[c, i] = tb[c, j]
            tb[c + R_OFF, i] = tb[c + R_OFF, j]


def _node_slopes(v):
    """Central differences per grid step along the last axis (one-sided at the ends): the
    slope at the nodes of the quadratic B-spline with control values v."""
    return np.gradient(v, axis=-1)


def _roll_corrections(tab, dphi, du):
    """Roll-correction columns (``c + R_OFF``).

    Node j looked up at the roll φ_j + ε by a translation of the contact region by
    ``Δu ≈ −z_c·ε`` changes a point column v by ``(dv/du)·(−z_c)·ε``, while the table's own
    rate at fixed u is ``∂v/∂φ`` (central differences across the roll nodes and along u,
    :func:`_node_slopes`). The correction ``R = ∂v/∂φ + (dv/du)·z_c`` added as ``ε·R`` makes
    each node's look-up exact to first order in ε (as the gap is by the envelope theorem), so
    the C¹ smoothstep blend of two nodes is as accurate as a linear one. Zero where the branch
    does not face the rail at this or a neighbouring node."""
    ok = tab[:, :, C_VALID, :] > -0.5                      # (roll, branch, row)
    near = ok.copy()
    near[1:] &= ok[:-1]
    near[:-1] &= ok[1:]
    for c in _POINT_COLS:
        v = tab[:, :, c, :]
        m_phi = np.gradient(v, axis=0) / dphi
        r = m_phi + _node_slopes(v) / du * tab[:, :, C_ZREL, :]
        tab[:, :, c + R_OFF, :] = np.where(near, r, 0.0)


def roll_nodes(roll_max=12e-3, roll_step=0.5e-3):
    """Uniform roll grid −roll_max … roll_max (spacing roll_step, through 0) [rad]."""
    n = int(round(roll_max / roll_step))
    return np.round(np.arange(-n, n + 1) * roll_step, 12)


def _pair_tables(pair, y_max, step, e, nu, rolls=ROLL_NODES):
    """Branch tables of a symmetric pair, or of both sides of a :class:`~railregen.contact.
    geometry.WheelsetPair` concatenated along the branch axis (left branches first) with one
    gap reference, the mean of the two wheels' centred axle heights; also the first and
    last + 1 branch of each side ``(kl0, kl1, kr0, kr1)``."""
    if not isinstance(pair, geo.WheelsetPair):
        splits = branch_splits(pair)
        tab, u, _ = branch_table(pair, y_max, step, splits, e, nu, rolls)
        n = tab.shape[1]
        return tab, u, tuple(splits), (0, n, 0, n)
    parts = {}
    for side in geo.SIDES:
        p = geo.side_pair(pair, side)
        splits = branch_splits(p)
        h_c = -_branch_points(p, np.zeros(1), 0.0, splits[0], np.inf)[0][0].gap
        parts[side] = (p, splits, h_c)
    h_ref = 0.5 * (parts["left"][2] + parts["right"][2])
    tabs, all_splits = [], []
    for side in geo.SIDES:
        p, splits, _ = parts[side]
        tab, u, _ = branch_table(p, y_max, step, splits, e, nu, rolls, h_ref=h_ref)
        tabs.append(tab)
        all_splits.extend(splits)
    nl = tabs[0].shape[1]
    return (np.concatenate(tabs, axis=1), u, tuple(all_splits),
            (0, nl, nl, nl + tabs[1].shape[1]))


@functools.lru_cache(maxsize=16)
def _standard_tables(wheel, rail, inclination, gauge, flange_back, radius, e, nu, y_max, step,
                     roll_max=12e-3, roll_step=0.5e-3):
    """Branch tables of standard profiles, cached in the process (a sweep builds the same ones
    every run) and on disk (:func:`railregen.diskcache.cached_arrays`: every 3-D run of a new
    process would otherwise spend about 3.5 s on them)."""
    key = (wheel, rail, inclination, gauge, flange_back, radius, e, nu, y_max, step,
           roll_max, roll_step)

    def build():
        setup = {"gauge": gauge, "flange_back": flange_back, "nominal_radius": radius,
                 "inclination": inclination}
        pair = geo.prepare_pair(standard_profile(wheel, "wheel"),
                                standard_profile(rail, "rail"), setup)
        tab, u, splits, ranges = _pair_tables(pair, y_max, step, e, nu,
                                              roll_nodes(roll_max, roll_step))
        return {"tab": tab, "u": u, "splits": np.asarray(splits, float),
                "ranges": np.asarray(ranges, np.int64)}

    arrays = cached_arrays("wheel-rail-tables", tuple(float(v) if isinstance(v, np.floating)
                                                      else v for v in key), build)
    tab = arrays["tab"]
    tab.flags.writeable = False
    return (tab, arrays["u"], tuple(float(v) for v in arrays["splits"]),
            tuple(int(v) for v in arrays["ranges"]))


def _law_options(law, mesh, pressure):
    code = LAW_CODES[check_choice("law", law, LAWS)]
    try:
        nx, ny = (int(v) for v in mesh)
        ok = (nx, ny) == tuple(mesh) and 2 <= nx <= MAX_MESH and 2 <= ny <= MAX_MESH
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise RailregenInputError(
            f"mesh = {mesh!r}: expected two integers (nx, ny) in [2, {MAX_MESH}]")
    pcode = PRESSURES[check_choice("pressure", pressure, tuple(PRESSURES))]
    return code, nx, ny, pcode


def wheel_rail_args(wheel="s1002", rail="60e1", inclination="1/40", gauge=1.435,
                    law="shen-hedrick-elkins", mu=0.3, wheel_radius=0.43, young_modulus=2.1e11,
                    poisson_ratio=0.28, y_max=0.012, step=2e-4, contact_constant=None, *,
                    flange_back=1.360, mesh=DEFAULT_MESH, pressure="parabolic", k_a=1.0,
                    k_s=1.0, spin=True, min_speed=MIN_SPEED, pair=None, roll_max=12e-3,
                    roll_step=0.5e-3) -> tuple:
    """Build the arguments of :func:`wheelset_contact` (geometry tables, material, creep law).

    Parameters
    ----------
    wheel, rail : str
        Standard profile names (``'s1002'``, ``'60e1'``), see
        :func:`railregen.contact.profiles.standard_profile`; ignored when ``pair`` is given.
    inclination : str or float
        Rail inclination, ``'1/40'``, ``'1:40'`` or a tangent (0 … 0.1).
    gauge : float
        Track gauge [m] (1.0 … 1.7), measured 14 mm below the top of rail.
    law : str
        Creep law, one of ``railregen.contact.creep.LAWS``: "kalker-linear",
        "shen-hedrick-elkins", "fastsim", "polach".
    mu : float
        Friction coefficient [-], (0, 2].
    wheel_radius : float
        Wheel radius at the tape circle [m] (0.2 … 0.7).
    young_modulus, poisson_ratio : float
        Steel of wheel and rail [Pa], [-]; shear modulus ``E/(2(1 + ν))``.
    y_max, step : float
        Table range ±y_max of each wheel's lateral displacement relative to its rail and its
        spacing [m]; beyond the range the gap is extrapolated with the end slope.
    contact_constant : float, optional
        Use this Hertz constant G [m/N^{2/3}] at every contact instead of the one from the
        local curvatures (to compare with :mod:`railregen.vehicle.vertical`).
    flange_back : float
        Back-to-back spacing [m].
    mesh, pressure : FASTSIM options (see :func:`railregen.contact.creep.creep_forces`).
    k_a, k_s, spin : Polach options (idem).
    min_speed : float
        Creepages are divided by max(V, min_speed) [m/s] (> 0).
    pair : railregen.contact.geometry.ContactPair or WheelsetPair, optional
        Placed profiles (e.g. from profile files, or different left and right:
        :func:`railregen.contact.geometry.prepare_pair`); overrides wheel, rail, gauge,
        inclination, wheel_radius and flange_back.
    roll_max, roll_step : float
        Roll nodes of the tables, −roll_max … roll_max every roll_step [rad] (default
        :data:`ROLL_NODES`; roll_max in (0, 0.05], roll_step in [1e-5, roll_max]).

    Returns
    -------
    tuple
        ``(tab, par, ipar, gpar)``: the tables of :func:`branch_table` in the element's
        layout ``(len(ROLL_NODES), n_branches, n, N_COLS)`` (:func:`kernel_table`), the float
        parameters ``P_*`` (``P_R0``, ``P_HALF_SPAN``: the mean of the two wheels), the
        integer options (law code, nx, ny, pressure code, spin, then the first and last + 1
        branch of the left and of the right wheel) and ``[contact_constant or 0, *splits]``.
    """
    code, nx, ny, pcode = _law_options(law, mesh, pressure)
    mu = float(check_range("mu", mu, 0.0, 2.0, lo_open=True))
    e = float(check_range("young_modulus", young_modulus, 1e9, 1e13, unit="Pa"))
    nu = float(check_range("poisson_ratio", poisson_ratio, 0.0, 0.5, hi_open=True))
    k_a = float(check_range("k_a", k_a, 0.0, 1.0, lo_open=True))
    k_s = float(check_range("k_s", k_s, 0.0, 1.0, lo_open=True))
    min_speed = float(check_range("min_speed", min_speed, 0.0, 100.0, lo_open=True,
                                  unit="m/s"))
    y_max = float(check_range("y_max", y_max, 0.0, 0.03, lo_open=True, unit="m"))
    step = float(check_range("step", step, 1e-6, y_max, unit="m"))
    roll_max = float(check_range("roll_max", roll_max, 0.0, 0.05, lo_open=True, unit="rad"))
    roll_step = float(check_range("roll_step", roll_step, 1e-5, roll_max, unit="rad"))
    rolls = roll_nodes(roll_max, roll_step)
    g_const = 0.0
    if contact_constant is not None:
        g_const = float(check_range("contact_constant", contact_constant, 1e-9, 1e-6,
                                    unit="m/N^(2/3)"))
    if pair is None:
        key = (str(wheel).lower(), str(rail).lower(), geo.parse_inclination(inclination),
               float(check_range("gauge", gauge, 1.0, 1.7, unit="m")),
               float(check_range("flange_back", flange_back, 0.9, 1.65, unit="m")),
               float(check_range("wheel_radius", wheel_radius, 0.2, 0.7, unit="m")),
               e, nu, y_max, step, roll_max, roll_step)
        tab, u, splits, ranges = _standard_tables(*key)
        tab = tab.copy()
    else:
        tab, u, splits, ranges = _pair_tables(pair, y_max, step, e, nu, rolls)
    kl, kr = ranges[0], ranges[2]
    par = np.zeros(N_PAR)
    par[P_U0] = u[0]
    par[P_DU] = step
    par[P_PHI0] = rolls[0]
    par[P_DPHI] = rolls[1] - rolls[0]
    par[P_R0] = 0.5 * (_centred(tab, C_RADIUS, kl) + _centred(tab, C_RADIUS, kr))
    par[P_MU] = mu
    par[P_GS] = e / (2.0 * (1.0 + nu))
    par[P_NU] = nu
    par[P_KA] = k_a
    par[P_KS] = k_s
    par[P_VMIN] = min_speed
    par[P_HALF_SPAN] = 0.5 * (_centred(tab, C_ARM, kl) + _centred(tab, C_ARM, kr))
    ipar = np.array([code, nx, ny, pcode, int(bool(spin)), *ranges], dtype=np.int64)
    gpar = np.array([g_const, *splits])
    return (kernel_table(tab), par, ipar, gpar)


def kernel_table(tab):
    """The branch tables in the element's layout ``(roll node, branch, row, column)``: the
    columns of neighbouring rows, which one look-up reads together, lie in a few cache lines
    (:func:`branch_table` builds them column by column)."""
    return np.ascontiguousarray(np.swapaxes(tab, 2, 3))


def _centred(tab, c, k=0):
    """Column c of branch k (a tread) as the element reads it at u = 0, zero roll (B-spline of
    the rows −1, 0, +1: (v₋₁ + 6v₀ + v₁)/8); ``tab`` in :func:`branch_table`'s layout."""
    j0, i0 = tab.shape[0] // 2, tab.shape[3] // 2
    v = tab[j0, k, c]
    return float((v[i0 - 1] + 6.0 * v[i0] + v[i0 + 1]) / 8.0)


def nominal_rolling_radius(args):
    """Rolling radius r₀ of the centred wheelset [m]: the nominal spin speed is V/r₀."""
    return float(args[1][P_R0])


def contact_half_span(args):
    """Lateral distance of a centred wheelset's tread contact from its centre [m]."""
    return float(args[1][P_HALF_SPAN])


def static_deflection(args, wheel_load):
    """Wheelset height z [m] (negative) at which a centred wheelset carries ``wheel_load`` [N]
    vertically on each tread: ``z = −G·(Q/cos γ)^{2/3}/cos γ`` (tread G and γ at u = 0)."""
    q = float(check_range("wheel_load", wheel_load, 0.0, unit="N"))
    tab, par, _, gpar = args
    tab = np.swapaxes(tab, 2, 3)
    g = gpar[0] if gpar[0] > 0.0 else _centred(tab, C_G)
    c = math.cos(_centred(tab, C_ANGLE))
    return -g * (q / c) ** (2.0 / 3.0) / c


# --- compiled kernel --------------------------------------------------------------------------
# The kernel reads the tables in the layout of :func:`kernel_table`, tab[node, branch, row,
# column], indexed in place: views of it would cost reference counting in the compiled code.
# The helpers are inlined (inline="always") into :func:`wheelset_contact` for the same reason.

@njit(cache=True, inline="always")
def sincos_nb(x):
    """``(sin x, cos x)``: below 0.01 rad by their Taylor polynomials to x⁷ and x⁸ (Abramowitz
    & Stegun 4.3.65–66; the first omitted terms, x⁹/9! and x¹⁰/10!, are below 3·10⁻²² of the
    result, so the polynomials are exact in double precision), libm above. The roll offsets
    from a table node (≤ 0.5 mrad), the wheelset's yaw and its roll relative to the rails are
    that small; two libm calls cost several times more."""
    if abs(x) < 1e-2:
        x2 = x * x
        return (x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0))),
                1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0))))
    return math.sin(x), math.cos(x)


@njit(cache=True, inline="always")
def _gap_nb(tab, j, k, i, t, du):
    """Gap of branch k at roll node j, grid interval i, fraction t (Hermite, slopes −tan γ;
    linear outside)."""
    g0 = tab[j, k, i, C_GAP]
    g1 = tab[j, k, i + 1, C_GAP]
    if g0 >= 0.5 * NO_CONTACT_GAP or g1 >= 0.5 * NO_CONTACT_GAP:
        return NO_CONTACT_GAP
    m0 = tab[j, k, i, C_SLOPE] * du
    m1 = tab[j, k, i + 1, C_SLOPE] * du
    if t < 0.0:
        return g0 + t * m0
    if t > 1.0:
        return g1 + (t - 1.0) * m1
    t2 = t * t
    t3 = t2 * t
    return ((2.0 * t3 - 3.0 * t2 + 1.0) * g0 + (t3 - 2.0 * t2 + t) * m0
            + (3.0 * t2 - 2.0 * t3) * g1 + (t3 - t2) * m1)


@njit(cache=True, inline="always")
def _bspline_nb(x, n):
    """Nearest node m (1 … n − 2) of the fractional row index x and the weights of rows m − 1,
    m, m + 1 of the uniform quadratic B-spline whose control values are the rows (de Boor,
    *A Practical Guide to Splines*, ch. IX): ``(½ − t)²/2, ¾ − t², (½ + t)²/2``, t = x − m
    (held in [−½, ½] beyond the table). C¹, variation diminishing (no overshoot, slope at
    most the largest secant), exact for linear data, error h²·v''/8 elsewhere."""
    m = min(max(int(math.floor(x + 0.5)), 1), n - 2)
    t = min(max(x - m, -0.5), 0.5)
    return m, 0.5 * (0.5 - t) ** 2, 0.75 - t * t, 0.5 * (0.5 + t) ** 2


@njit(cache=True, inline="always")
def _spl_nb(tab, j, k, c, bw):
    """Column c of branch k at roll node j by the B-spline weights ``bw`` of
    :func:`_bspline_nb`."""
    m = bw[0]
    return bw[1] * tab[j, k, m - 1, c] + bw[2] * tab[j, k, m, c] + bw[3] * tab[j, k, m + 1, c]


@njit(cache=True, inline="always")
def _col_nb(tab, j, k, c, bw, eps):
    """Point column c of branch k at roll node j, ε from it: B-spline value plus the roll
    correction ε·R (:func:`_roll_corrections`)."""
    v = _spl_nb(tab, j, k, c, bw)
    if eps != 0.0:
        v += eps * _spl_nb(tab, j, k, c + R_OFF, bw)
    return v


@njit(cache=True, inline="always")
def _branch_gap_nb(tab, j, k, u, dphi, sp, cp, u0, du):
    """Gap of branch k of one wheel from its table at roll node j, the remaining roll
    ``dphi`` (sine ``sp``, cosine ``cp``) applied as a translation of the contact region
    (module docstring).

    Returns the gap, the cell i and the fraction t of the look-up (for the point data).
    """
    n = tab.shape[2]
    x = (u - u0) / du
    i = min(max(int(math.floor(x)), 0), n - 2)
    lift = 0.0
    if dphi != 0.0:
        bw = _bspline_nb(x, n)
        arm0 = _spl_nb(tab, j, k, C_ARM, bw)
        zrel0 = _spl_nb(tab, j, k, C_ZREL, bw)
        u = u + arm0 * (cp - 1.0) - zrel0 * sp
        lift = arm0 * sp + zrel0 * (cp - 1.0)
        x = (u - u0) / du
        i = min(max(int(math.floor(x)), 0), n - 2)
    t = x - i
    return _gap_nb(tab, j, k, i, t, du) + lift, i, t


@njit(cache=True, inline="always")
def _blend_nb(tab, j, k, ba, da, bb, db, w, c):
    """Point column c of branch k blended between roll nodes j and j + 1,
    ``(1 − s)·v_j + s·v_j+1`` (:func:`roll_weight`), each node's value as :func:`_col_nb`
    (written out: one inlined function instead of six keeps the compilation short)."""
    m, r = ba[0], c + R_OFF
    va = ba[1] * tab[j, k, m - 1, c] + ba[2] * tab[j, k, m, c] + ba[3] * tab[j, k, m + 1, c]
    if da != 0.0:
        va += da * (ba[1] * tab[j, k, m - 1, r] + ba[2] * tab[j, k, m, r]
                    + ba[3] * tab[j, k, m + 1, r])
    m = bb[0]
    vb = (bb[1] * tab[j + 1, k, m - 1, c] + bb[2] * tab[j + 1, k, m, c]
          + bb[3] * tab[j + 1, k, m + 1, c])
    if db != 0.0:
        vb += db * (bb[1] * tab[j + 1, k, m - 1, r] + bb[2] * tab[j + 1, k, m, r]
                    + bb[3] * tab[j + 1, k, m + 1, r])
    return va + w * (vb - va)


@njit(cache=True, inline="always")
def _point_nb(tab, j, k, xa, da, xb, db, w, g_const):
    """Point data of branch k blended between roll nodes j and j + 1 (fractional row indices
    xa, xb, roll offsets da, db from the nodes): γ, G, a₁, b₁, r, arm, z_c, wheel
    coordinate."""
    ba = _bspline_nb(xa, tab.shape[2])
    bb = _bspline_nb(xb, tab.shape[2])
    gh = g_const if g_const > 0.0 else _blend_nb(tab, j, k, ba, da, bb, db, w, C_G)
    ya = _spl_nb(tab, j, k, C_YWHEEL, ba)
    return (_blend_nb(tab, j, k, ba, da, bb, db, w, C_ANGLE), gh,
            _blend_nb(tab, j, k, ba, da, bb, db, w, C_A1),
            _blend_nb(tab, j, k, ba, da, bb, db, w, C_B1),
            _blend_nb(tab, j, k, ba, da, bb, db, w, C_RADIUS),
            _blend_nb(tab, j, k, ba, da, bb, db, w, C_ARM),
            _blend_nb(tab, j, k, ba, da, bb, db, w, C_ZREL),
            ya + w * (_spl_nb(tab, j + 1, k, C_YWHEEL, bb) - ya))


@njit(cache=True, inline="always")
def roll_weight(xp, n_phi):
    """Roll cell j and the C¹ smoothstep weight ``s = w²(3 − 2w)`` of its upper node at the
    fractional node index ``xp`` (w = xp − j, clipped to [0, 1] beyond the outer nodes).

    ds/dw = 0 at the nodes, so the blend ``(1 − s)·f_j + s·f_{j+1}`` has the slope of the
    nearer node's own look-up there, continuous in the roll; with each node's look-up exact
    to first order in its distance ε (translation of the contact region for the gap, envelope
    theorem; the roll corrections for the point data) the blend is second-order accurate.
    """
    j = min(max(int(math.floor(xp)), 0), n_phi - 2)
    w = min(max(xp - j, 0.0), 1.0)
    return j, w * w * (3.0 - 2.0 * w)


@njit(cache=True, inline="always")
def _side_nb(tab, par, ipar, gpar, sigma, speed, y, z, roll, yd, zd, rolld, s_yaw, c_yaw,
             yawd, omega, rail_lat, rail_vert, rail_lat_rate, rail_vert_rate, kappa_c, s_rel,
             c_rel, forces, out, side):
    """All contact branches of one wheel; adds to ``forces``, fills the tread row ``side`` and
    the flange row ``side + 2`` of ``out`` (the flange branches summed, see the docs). The
    wheel's branches are ``ipar[5 + 2·side]`` … ``ipar[6 + 2·side] − 1`` of the table (the
    same for both wheels of a symmetric wheelset; :func:`wheel_rail_args`), its tread first.

    ``s_yaw, c_yaw``: sine and cosine of the wheelset's yaw; ``s_rel, c_rel``: of its roll
    relative to the rails."""
    u = sigma * (y - rail_lat)
    phi_side = sigma * roll
    v_ref = max(speed, par[P_VMIN])
    u0, du, g_const = par[P_U0], par[P_DU], gpar[0]
    # roll: each of the two table nodes around φ_side takes the rest of the roll ε as a
    # translation of the contact region (plus ε·R on the point data), then the two are
    # blended with the C¹ smoothstep weight (:func:`roll_weight`)
    j, w = roll_weight((phi_side - par[P_PHI0]) / par[P_DPHI], tab.shape[0])
    d0 = phi_side - (par[P_PHI0] + j * par[P_DPHI])
    d1 = d0 - par[P_DPHI]
    s0, c0 = sincos_nb(d0)
    s1, c1 = sincos_nb(d1)
    for jj in range(N_CONTACT_OUT):
        out[side, jj] = 0.0
        out[side + 2, jj] = 0.0
    k_tread = ipar[5 + 2 * side]
    for k in range(k_tread, ipar[6 + 2 * side]):
        g0, i0, t0 = _branch_gap_nb(tab, j, k, u, d0, s0, c0, u0, du)
        if g0 + z - rail_vert > CLEAR_GAP:
            continue              # far from contact at both nodes (they differ by < 1 mm)
        g1, i1, t1 = _branch_gap_nb(tab, j + 1, k, u, d1, s1, c1, u0, du)
        if g0 >= 0.5 * NO_CONTACT_GAP or g1 >= 0.5 * NO_CONTACT_GAP:
            continue
        gap = g0 + w * (g1 - g0) + z - rail_vert
        if gap >= 0.0:
            continue
        gam, gh, a1, b1, r, arm, zc, y_wheel = _point_nb(tab, j, k, i0 + t0, d0, i1 + t1, d1,
                                                         w, g_const)
        yc = sigma * arm
        sg = math.sin(gam)
        cg = math.cos(gam)
        delta = -gap * cg
        # N = (δ/G)^{3/2} and the semi-axes a₁·N^{1/3}, b₁·N^{1/3}: N^{1/3} = √(δ/G)
        c3 = math.sqrt(delta / gh)
        nf = c3 * c3 * c3
        a = a1 * c3
        b = b1 * c3
        # slip velocity of the wheel's material point at the contact (module docstring)
        vx = speed - speed * kappa_c * (y + yc) - yawd * yc - omega * r * c_yaw
        vy = yd - rolld * zc - omega * r * s_yaw - rail_lat_rate
        vz = zd + rolld * yc - rail_vert_rate
        xi_x = vx / v_ref
        xi_y = (vy * cg + sigma * vz * sg) / v_ref
        # sin(γ − σ·φ_rel) = sin γ·cos φ_rel − σ·cos γ·sin φ_rel
        spin = ((speed * kappa_c + yawd) * cg
                - sigma * omega * (sg * c_rel - sigma * cg * s_rel)) / v_ref
        # Kalker's table covers 0.1 <= a/b <= 10: keep the area, clip the ratio there
        ac, bc = a, b
        ratio = a / b
        if ratio < MIN_AXIS_RATIO:
            ac = math.sqrt(a * b * MIN_AXIS_RATIO)
            bc = math.sqrt(a * b / MIN_AXIS_RATIO)
        elif ratio > MAX_AXIS_RATIO:
            ac = math.sqrt(a * b * MAX_AXIS_RATIO)
            bc = math.sqrt(a * b / MAX_AXIS_RATIO)
        fx, fy, mz, _ = creep_forces_nb(ipar[0], xi_x, xi_y, spin, ac, bc, nf, par[P_MU],
                                        par[P_GS], par[P_NU], ipar[1], ipar[2], ipar[3],
                                        par[P_KA], par[P_KS], ipar[4] != 0)
        ny_ = -sigma * sg
        f_y = nf * ny_ + fy * cg
        f_z = nf * cg + fy * sigma * sg
        forces[0] += fx
        forces[1] += f_y
        forces[2] += f_z
        forces[3] += yc * f_z - zc * f_y
        forces[4] += zc * fx + mz * ny_
        forces[5] += -yc * fx + mz * cg
        tg = abs(fx * xi_x) + abs(fy * xi_y)
        p = side if k == k_tread else side + 2
        if nf > out[p, O_N]:      # the point's own quantities: of its most loaded branch
            out[p, O_XI_X] = xi_x
            out[p, O_XI_Y] = xi_y
            out[p, O_SPIN] = spin
            out[p, O_ANGLE] = gam
            out[p, O_RADIUS] = r
            out[p, O_A] = a
            out[p, O_B] = b
            out[p, O_Y] = y_wheel
        out[p, O_N] += nf
        out[p, O_FX] += fx
        out[p, O_FY] += fy
        out[p, O_MZ] += mz
        out[p, O_TG] += tg
        out[p, O_TGS] += tg + abs(mz * spin)
        # energy channels: slip power of the creep forces (ξ·v_ref is the slip velocity),
        # the moving rail's power, the normal force on the normal velocity of the wheelset's
        # own motion relative to the rail (the rolling term excluded), Hertz energy
        out[p, O_P_CREEP] += v_ref * (fx * xi_x + fy * xi_y + mz * spin)
        out[p, O_P_RAIL] += f_y * rail_lat_rate + f_z * rail_vert_rate
        out[p, O_P_NORMAL] += nf * (cg * vz - sigma * sg * (vy + omega * r * s_yaw))
        out[p, O_E_ELASTIC] += 0.4 * nf * delta
        out[p, O_F_Y] += f_y
        out[p, O_F_Z] += f_z


@njit(cache=True)
def wheelset_contact(args, speed, y, z, roll, yaw, yd, zd, rolld, yawd, spin_dev, rail_lat_l,
                     rail_lat_r, rail_vert_l, rail_vert_r, rail_lat_rate_l, rail_lat_rate_r,
                     rail_vert_rate_l, rail_vert_rate_r, curvature, cant, forces, out):
    """Forces of both rails on one wheelset and the per-contact outputs (compiled).

    All in the track-following frame of the wheelset's station: x forward, y left, z up;
    roll positive left side up, yaw positive nose left.

    Parameters
    ----------
    args : tuple
        From :func:`wheel_rail_args`.
    speed : float
        Vehicle speed V [m/s].
    y, z, roll, yaw : float
        Wheelset displacement from the centred position on nominal rails [m, m, rad, rad];
        z = 0: centred wheelset just touching the nominal rails (no load).
    yd, zd, rolld, yawd : float
        Their rates [m/s, m/s, rad/s, rad/s].
    spin_dev : float
        Spin speed minus V/r₀ [rad/s] (r₀: :func:`nominal_rolling_radius`); positive: faster,
        traction.
    rail_lat_l, rail_lat_r, rail_vert_l, rail_vert_r : float
        Rail displacements (irregularity), lateral positive left, vertical positive up [m].
    rail_lat_rate_l, rail_lat_rate_r, rail_vert_rate_l, rail_vert_rate_r : float
        Their rates at the wheelset's station [m/s].
    curvature : float
        Track curvature κ [1/m] (positive curving left).
    cant : float
        Cant angle [rad] (only cos(cant) enters, in the frame's yaw rate).
    forces : numpy.ndarray
        Out, length 6: [F_x, F_y, F_z, M_x, M_y, M_z] on the wheelset about its centre [N, N·m].
    out : numpy.ndarray
        Out, (N_POINTS, N_CONTACT_OUT): CONTACT_OUTPUTS per point (zeros where inactive).
    """
    for j in range(6):
        forces[j] = 0.0
    tab, par, ipar, gpar = args
    omega = speed / par[P_R0] + spin_dev
    kappa_c = curvature * math.cos(cant)
    roll_rel = roll - (rail_vert_l - rail_vert_r) / (2.0 * par[P_HALF_SPAN])
    s_yaw, c_yaw = sincos_nb(yaw)
    s_rel, c_rel = sincos_nb(roll_rel)
    _side_nb(tab, par, ipar, gpar, 1.0, speed, y, z, roll, yd, zd, rolld, s_yaw, c_yaw,
             yawd, omega, rail_lat_l, rail_vert_l, rail_lat_rate_l, rail_vert_rate_l,
             kappa_c, s_rel, c_rel, forces, out, 0)
    _side_nb(tab, par, ipar, gpar, -1.0, speed, y, z, roll, yd, zd, rolld, s_yaw, c_yaw,
             yawd, omega, rail_lat_r, rail_vert_r, rail_lat_rate_r, rail_vert_rate_r,
             kappa_c, s_rel, c_rel, forces, out, 1)


# --- Python convenience -----------------------------------------------------------------------

_STATE = ("y", "z", "roll", "yaw", "yd", "zd", "rolld", "yawd", "spin_dev", "rail_lat_l",
          "rail_lat_r", "rail_vert_l", "rail_vert_r", "rail_lat_rate_l", "rail_lat_rate_r",
          "rail_vert_rate_l", "rail_vert_rate_r", "curvature", "cant")


def contact_forces(args, speed, **state):
    """Checked Python wrapper of :func:`wheelset_contact` (arrays in, dict out).

    Parameters
    ----------
    args : tuple
        From :func:`wheel_rail_args`.
    speed : float or array_like
        V [m/s], ≥ 0.
    **state : float or array_like
        Any of the kernel's state arguments by name (``y``, ``z``, ``roll``, ``yaw``, ``yd``,
        ``zd``, ``rolld``, ``yawd``, ``spin_dev``, ``rail_lat_l`` … ``cant``), default 0;
        all broadcast together.

    Returns
    -------
    dict
        ``"forces"`` (shape + (6,)), and per output name of :data:`CONTACT_OUTPUTS` an array of
        shape + (N_POINTS,) (points in :data:`POINT_NAMES` order).
    """
    unknown = sorted(set(state) - set(_STATE))
    if unknown:
        raise RailregenInputError(
            f"{unknown[0]} is not a state argument; allowed: {', '.join(_STATE)}")
    v = check_range("speed", speed, 0.0, 200.0, unit="m/s")
    vals = [check_range(k, state.get(k, 0.0)) for k in _STATE]
    arrays = np.broadcast_arrays(v, *vals)
    shp = arrays[0].shape
    flat = [np.ascontiguousarray(a, dtype=float).ravel() for a in arrays]
    m = flat[0].size
    forces = np.empty((m, 6))
    out = np.empty((m, N_POINTS, N_CONTACT_OUT))
    _many(args, *flat, forces, out)
    res = {"forces": forces.reshape(shp + (6,))}
    for j, name in enumerate(CONTACT_OUTPUTS):
        res[name] = out[:, :, j].reshape(shp + (N_POINTS,))
    return res


@njit(cache=True)
def _many(args, v, y, z, roll, yaw, yd, zd, rolld, yawd, sd, yll, ylr, zvl, zvr, yrl, yrr, zrl,
          zrr, kap, cant, forces, out):
    for j in range(v.shape[0]):
        wheelset_contact(args, v[j], y[j], z[j], roll[j], yaw[j], yd[j], zd[j], rolld[j],
                         yawd[j], sd[j], yll[j], ylr[j], zvl[j], zvr[j], yrl[j], yrr[j], zrl[j],
                         zrr[j], kap[j], cant[j], forces[j], out[j])
