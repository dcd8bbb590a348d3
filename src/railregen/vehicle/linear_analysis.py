"""Linear analysis of a vehicle on a rigid, vertically moving track: modes, FRF, response PSD.

The linear(ised) vertical vehicle–track equations about static equilibrium are

    M q̈ + C q̇ + K q = K_r r(t) + C_r ṙ(t)                                               (1)

with ``q`` the n degrees of freedom, ``r`` the m rail irregularities under the contact points
(wheels) [m], positive up, and outputs

    y = D_q q + D_v q̇ + D_a q̈ + E_r r + E_rv ṙ                                           (2)

Everything here is a small pure function of NumPy arrays in SI units, the frequency-domain path
of design.md §3: a fast estimate for sweeps and an independent check of the time-domain solver.
The equations, conventions and the validation table are in ``docs/frequency_domain.md``.

Conventions
    - Harmonic input ``r_i = e^{jωt}``, ω = 2πf [rad/s]; FRFs are complex amplitudes per unit
      amplitude of that input.
    - Contact i sits ``offset[i]`` [m] ahead of the vehicle reference point on rail
      ``side[i]`` (+1 left, −1 right). At constant speed V the rail under it is
      ``η_side(s0 + V t + offset_i)``: the leading contact meets a track feature first, so for a
      track harmonic ``e^{jΩx}`` (ω = ΩV) it carries the phase ``e^{+jω·offset_i/V}``.
    - Rails from the track components (docs/track.md §1): ``η_left = z + c/2`` and
      ``η_right = z − c/2``, z the vertical profile and c the cross-level (height difference
      left − right), independent random processes.
    - Track PSDs are one-sided in m²/(rad/m) of the spatial angular frequency Ω [rad/m]
      (``railregen.track.irregularity.SpectrumSet.psd``); response PSDs are one-sided per Hz.

Sources (textbook knowledge, no text copied): Newland, *An Introduction to Random Vibrations,
Spectral and Wavelet Analysis* (3rd ed., 1993), ch. 7 (transmission of random vibration through
linear systems, S_y = |H|² S_x), ch. 9 (multi-input systems) and ch. 14 (first-order form of the
damped eigenproblem); Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics* (2006), ch. on track
irregularities and ride (spatial→temporal conversion, wheelbase filtering); Bendat & Piersol,
*Random Data* (4th ed., 2010), ch. 8 (random error of mean-square estimates).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from railregen.errors import RailregenInputError

__all__ = [
    "ModalResult",
    "modal_analysis",
    "mode_name",
    "frequency_response",
    "rail_input_response",
    "spatial_to_temporal_psd",
    "response_psd",
    "response_rms",
    "mean_power_linear_damper",
    "mean_square_scatter",
    "frequency_grid",
]

_TWO_PI = 2.0 * math.pi

#: Relative tolerance below which the imaginary part of an eigenvalue counts as zero (a real,
#: non-oscillating mode): |Im λ| ≤ _REAL_TOL·|λ|.
_REAL_TOL = 1e-9

#: A DoF joins the name of a mode when its kinetic-energy share is at least this fraction of
#: the dominant DoF's share and it is the same motion of another body of the same kind
#: (e.g. the in-phase and anti-phase bounce of two identical bogies, 50 % each).
_GROUP_SHARE = 0.25

#: Frequencies solved per batch in :func:`frequency_response` (bounds the n_f×n×n memory).
_CHUNK = 2048

_DOF_PATTERN = re.compile(r"^(?P<kind>[A-Za-z]+?)(?P<index>\d*)_(?P<motion>.+)$")


# ----------------------------------------------------------------------------------------------
# Input checks (one-line messages naming the argument, its value or shape, and what is allowed)
# ----------------------------------------------------------------------------------------------


def _matrix(name, a, shape=None, allow_none=False):
    """2-D finite float array, optionally of a given shape (``None`` entries are free)."""
    if a is None:
        if allow_none:
            return None
        raise RailregenInputError(f"{name} is required; allowed: a 2-D finite array")
    try:
        arr = np.asarray(a, dtype=float)
    except (TypeError, ValueError) as exc:
        raise RailregenInputError(f"{name} must be a real numeric array; got {a!r}") from exc
    if arr.ndim != 2:
        raise RailregenInputError(f"{name} must be 2-D; got shape {arr.shape}")
    if shape is not None:
        want = tuple(arr.shape[i] if s is None else s for i, s in enumerate(shape))
        if arr.shape != want:
            dims = "×".join("?" if s is None else str(s) for s in shape)
            raise RailregenInputError(f"{name} must have shape ({dims}); got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise RailregenInputError(f"{name} must be finite; got non-finite entries")
    return arr


def _square(name, a):
    arr = _matrix(name, a)
    if arr.shape[0] != arr.shape[1] or arr.shape[0] == 0:
        raise RailregenInputError(f"{name} must be square (n×n, n ≥ 1); got shape {arr.shape}")
    return arr


def _symmetric(name, a):
    scale = max(float(np.max(np.abs(a))), np.finfo(float).tiny)
    if np.max(np.abs(a - a.T)) > 1e-10 * scale:
        raise RailregenInputError(f"{name} must be symmetric; got max |{name} − {name}ᵀ| = "
                                  f"{np.max(np.abs(a - a.T)):.3g}")


def _mass_matrix(M):
    M = _square("M", M)
    _symmetric("M", M)
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError as exc:
        raise RailregenInputError("M must be positive definite; it is not (Cholesky failed)"
                                  ) from exc
    return M


def _system(M, C, K):
    M = _mass_matrix(M)
    n = M.shape[0]
    C = np.zeros((n, n)) if C is None else _matrix("C", C, (n, n))
    K = _matrix("K", K, (n, n))
    return M, C, K


def _frequencies(f, name="f"):
    try:
        arr = np.asarray(f, dtype=float)
    except (TypeError, ValueError) as exc:
        raise RailregenInputError(f"{name} must be numeric frequencies [Hz]; got {f!r}") from exc
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim != 1 or arr.size == 0:
        raise RailregenInputError(f"{name} must be a 1-D array of frequencies [Hz]; "
                                  f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        bad = arr[~np.isfinite(arr) | (arr < 0)][0]
        raise RailregenInputError(f"{name} has a value {bad:g} Hz out of range; "
                                  "allowed: finite and ≥ 0")
    return arr


def _speed(speed):
    try:
        v = float(speed)
    except (TypeError, ValueError) as exc:
        raise RailregenInputError(f"speed must be a number [m/s]; got {speed!r}") from exc
    if not (math.isfinite(v) and v > 0):
        raise RailregenInputError(f"speed={speed!r} m/s is out of range; allowed: finite > 0")
    return v


def _band(f, f_min, f_max):
    lo = float(f[0]) if f_min is None else float(f_min)
    hi = float(f[-1]) if f_max is None else float(f_max)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
        raise RailregenInputError(f"frequency band f_min={f_min!r}, f_max={f_max!r} Hz is not "
                                  "valid; allowed: 0 ≤ f_min < f_max, finite")
    return lo, hi


def _increasing(f, name="f"):
    f = _frequencies(f, name)
    if f.size < 2 or np.any(np.diff(f) <= 0):
        raise RailregenInputError(f"{name} must hold ≥ 2 strictly increasing frequencies [Hz] "
                                  f"to integrate over; got {f.size} value(s)")
    return f


# ----------------------------------------------------------------------------------------------
# Modal analysis
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ModalResult:
    """Natural frequencies, damping ratios, mode shapes and names of a linear system.

    Modes are sorted by ``natural_frequency_hz``. An oscillating mode is one eigenvalue of a
    complex-conjugate pair (the one with Im λ > 0); a real eigenvalue (overdamped or
    first-order motion) is a mode of its own, with ``oscillatory`` False.

    Attributes
    ----------
    dof_names : tuple of str
        Names of the n degrees of freedom.
    eigenvalue : numpy.ndarray of complex
        λ [rad/s] per mode, ``(n_modes,)``.
    natural_frequency_hz : numpy.ndarray
        Undamped natural frequency ω_n/2π = |λ|/2π [Hz].
    damped_frequency_hz : numpy.ndarray
        Damped natural frequency Im λ/2π = f_n·√(1 − ζ²) [Hz]; 0 for a real mode.
    damping_ratio : numpy.ndarray
        ζ = −Re λ/|λ| [-]; 1 for a real (non-oscillating) mode, as in MATLAB/python-control
        ``damp``; NaN for λ = 0 (rigid-body mode).
    oscillatory : numpy.ndarray of bool
        True for a mode of a complex-conjugate pair.
    mode_shape : numpy.ndarray of complex
        Displacement part of each eigenvector, ``(n, n_modes)``, scaled so that the dominant
        DoF (largest kinetic-energy share) is exactly 1.
    participation : numpy.ndarray
        Kinetic-energy share of each DoF in each mode, ``(n_modes, n)``, rows summing to 1:
        ``Re(conj(φ_k)·(Mφ)_k) / φᴴMφ`` (= M_kk|φ_k|²/Σ for a diagonal M).
    names : tuple of str
        Readable mode names (:func:`mode_name`).
    dominant_dof : tuple of str
        DoF with the largest kinetic-energy share in each mode.
    undamped : bool
        True when C was ignored (``modal_analysis(..., undamped=True)``).
    """

    dof_names: tuple[str, ...]
    eigenvalue: np.ndarray = field(repr=False)
    natural_frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    oscillatory: np.ndarray = field(repr=False)
    mode_shape: np.ndarray = field(repr=False)
    participation: np.ndarray = field(repr=False)
    names: tuple[str, ...]
    dominant_dof: tuple[str, ...] = field(repr=False)
    undamped: bool = False

    def __len__(self):
        return len(self.names)

    def table(self):
        """One row (dict) per mode: number, name, frequencies [Hz], damping ratio, dominant DoF.

        Returns
        -------
        list of dict
            Keys ``mode``, ``name``, ``natural_frequency_hz``, ``damped_frequency_hz``,
            ``damping_ratio``, ``oscillatory``, ``dominant_dof``, ``dominant_share``.
        """
        rows = []
        for i in range(len(self)):
            k = self.dof_names.index(self.dominant_dof[i])
            rows.append({
                "mode": i + 1,
                "name": self.names[i],
                "natural_frequency_hz": float(self.natural_frequency_hz[i]),
                "damped_frequency_hz": float(self.damped_frequency_hz[i]),
                "damping_ratio": float(self.damping_ratio[i]),
                "oscillatory": bool(self.oscillatory[i]),
                "dominant_dof": self.dominant_dof[i],
                "dominant_share": float(self.participation[i, k]),
            })
        return rows

    def to_pandas(self):
        """The :meth:`table` rows as a ``pandas.DataFrame`` indexed by mode number.

        Needs pandas, which railregen does not depend on (imported here only).
        """
        import pandas as pd

        return pd.DataFrame(self.table()).set_index("mode")

    def to_text(self):
        """The table as fixed-width text (for the CLI)."""
        head = f"{'mode':>4}  {'name':<36} {'f_n [Hz]':>10} {'f_d [Hz]':>10} {'zeta [-]':>9}"
        lines = [head, "-" * len(head)]
        for r in self.table():
            lines.append(f"{r['mode']:>4}  {r['name']:<36} {r['natural_frequency_hz']:>10.4g} "
                         f"{r['damped_frequency_hz']:>10.4g} {r['damping_ratio']:>9.4f}")
        return "\n".join(lines)


def _parse_dof(name):
    m = _DOF_PATTERN.match(name)
    if m is None:
        return None, "", name
    return m["kind"], m["index"], m["motion"]


def _readable(name):
    kind, index, motion = _parse_dof(name)
    if kind is None:
        return name.replace("_", " ")
    body = f"{kind} {index}" if index else kind
    return f"{body} {motion.replace('_', ' ')}"


def mode_name(shape, participation, dof_names):
    """Readable name of one mode from its dominant DoF.

    The DoF with the largest kinetic-energy share names the mode: ``carbody_pitch`` →
    "carbody pitch", ``bogie1_bounce`` → "bogie 1 bounce". When the same motion of other bodies
    of the same kind carries at least a quarter of the dominant share, they join the name with
    their relative phase: "bogie 1+2 bounce (in phase)", "bogie 1+2 bounce (anti-phase)",
    "wheelset 1+2+3+4 bounce (+ − − +)". DoF names that do not follow
    ``<kind><index>_<motion>`` are used with underscores turned into spaces.

    Parameters
    ----------
    shape : numpy.ndarray of complex
        Mode shape ``(n,)``.
    participation : numpy.ndarray
        Kinetic-energy share of each DoF ``(n,)`` [-].
    dof_names : sequence of str
        DoF names ``(n,)``.

    Returns
    -------
    str
    """
    k = int(np.argmax(participation))
    kind, index, motion = _parse_dof(dof_names[k])
    if kind is None or not index:
        return _readable(dof_names[k])
    members = []
    for j, nm in enumerate(dof_names):
        kj, ij, mj = _parse_dof(nm)
        strong = participation[j] >= _GROUP_SHARE * participation[k]
        if kj == kind and mj == motion and ij and strong:
            members.append((int(ij), j))
    if len(members) == 1:
        return _readable(dof_names[k])
    members.sort()
    ref = shape[k]
    signs = [np.real(shape[j] * np.conj(ref)) >= 0 for _, j in members]
    if all(signs):
        phase = "in phase"
    elif len(members) == 2:
        phase = "anti-phase"
    else:
        phase = " ".join("+" if s else "−" for s in signs)
    indices = "+".join(str(i) for i, _ in members)
    return f"{kind} {indices} {motion.replace('_', ' ')} ({phase})"


def modal_analysis(M, C, K, dof_names, undamped=False):
    """Modes of ``M q̈ + C q̇ + K q = 0``: frequencies, damping ratios, shapes and names.

    Damped: the quadratic eigenproblem ``(λ²M + λC + K)φ = 0`` is solved in first-order form,
    ``A x = λ B x`` with ``x = [φ; λφ]``, ``A = [[0, I], [−K, −C]]``, ``B = [[I, 0], [0, M]]``
    (``scipy.linalg.eig``; Newland 1993, ch. 14). Per mode ``f_n = |λ|/2π``,
    ``ζ = −Re λ/|λ|`` and ``f_d = Im λ/2π``; for a single DoF these are √(k/m)/2π and
    c/(2√(km)). Undamped (``undamped=True``, C ignored): ``K φ = ω² M φ`` by
    ``scipy.linalg.eigh`` (K must then be symmetric), ζ = 0.

    Parameters
    ----------
    M : array_like
        Mass matrix ``(n, n)`` [kg, kg·m²], symmetric positive definite.
    C : array_like or None
        Damping matrix ``(n, n)`` [N·s/m, …]; ``None`` means zero.
    K : array_like
        Stiffness matrix ``(n, n)`` [N/m, …].
    dof_names : sequence of str
        Unique names of the n DoFs, e.g. ``"carbody_bounce"``, ``"bogie1_pitch"``,
        ``"wheelset3_roll"`` (they name the modes, :func:`mode_name`).
    undamped : bool, default False
        Ignore C and return the undamped modes (real shapes, ζ = 0).

    Returns
    -------
    ModalResult
        Sorted by natural frequency. With damping, an overdamped motion gives two real modes
        (non-oscillating, ζ reported as 1 and f_n = |λ|/2π, the corner frequency of the decay),
        so there may be more than n modes.

    Raises
    ------
    RailregenInputError
        Non-square or non-finite matrices, mismatched shapes, M not symmetric positive definite,
        K not symmetric with ``undamped=True``, or ``dof_names`` not n unique strings.
    """
    M, C, K = _system(M, C, K)
    n = M.shape[0]
    if isinstance(dof_names, str) or len(dof_names) != n:
        got = 1 if isinstance(dof_names, str) else len(dof_names)
        raise RailregenInputError(f"dof_names must hold n = {n} names (one per row of M); "
                                  f"got {got}")
    names = tuple(str(s) for s in dof_names)
    if len(set(names)) != n:
        raise RailregenInputError(f"dof_names must be unique; got {list(names)}")

    if undamped:
        _symmetric("K", K)
        w2, phi = scipy.linalg.eigh(K, M)
        w = np.sqrt(np.clip(w2, 0.0, None))
        lam = 1j * w
        shapes = phi.astype(complex)
    else:
        eye, zero = np.eye(n), np.zeros((n, n))
        A = np.block([[zero, eye], [-K, -C]])
        B = np.block([[eye, zero], [zero, M]])
        lam_all, vec = scipy.linalg.eig(A, B)
        mag = np.abs(lam_all)
        real = np.abs(lam_all.imag) <= _REAL_TOL * np.maximum(mag, np.finfo(float).tiny)
        keep = real | (lam_all.imag > 0)
        lam = np.where(real, lam_all.real + 0j, lam_all)[keep]
        shapes = vec[:n, keep]

    mag = np.abs(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(mag > 0, -lam.real / mag, np.nan)
    osc = lam.imag > 0
    f_n = mag / _TWO_PI
    f_d = np.where(osc, lam.imag, 0.0) / _TWO_PI
    if undamped:
        zeta = np.zeros_like(f_n)

    energy = np.real(np.conj(shapes) * (M @ shapes))  # (n, n_modes)
    part = (energy / np.sum(energy, axis=0)).T
    dom = np.argmax(part, axis=1)
    shapes = shapes / shapes[dom, np.arange(shapes.shape[1])]

    order = np.lexsort((f_d, f_n))
    lam, f_n, f_d, zeta, osc = lam[order], f_n[order], f_d[order], zeta[order], osc[order]
    shapes, part, dom = shapes[:, order], part[order], dom[order]
    mode_names = tuple(mode_name(shapes[:, i], part[i], names) for i in range(lam.size))
    return ModalResult(
        dof_names=names, eigenvalue=lam, natural_frequency_hz=f_n, damped_frequency_hz=f_d,
        damping_ratio=zeta, oscillatory=osc, mode_shape=shapes, participation=part,
        names=mode_names, dominant_dof=tuple(names[k] for k in dom), undamped=bool(undamped))


# ----------------------------------------------------------------------------------------------
# Frequency response
# ----------------------------------------------------------------------------------------------


def frequency_response(M, C, K, K_r, C_r, D_q, D_v, D_a, f, E_r=None, E_rv=None):
    """FRF of every output to a unit harmonic rail input at each contact alone.

    With ``r = e_i e^{jωt}`` (contact i alone) the steady state of eq. (1) is
    ``Q = Z(ω)⁻¹ (K_r + jω C_r) e_i`` with the dynamic stiffness ``Z = K − ω²M + jωC``, and by
    eq. (2) ``H = (D_q + jω D_v − ω² D_a) Q + E_r + jω E_rv`` (Newland 1993, ch. 7 and 9).
    Solved directly (no modal truncation), for all frequencies at once.

    Parameters
    ----------
    M, C, K : array_like
        Mass, damping and stiffness matrices ``(n, n)``; M symmetric positive definite,
        ``C=None`` means zero.
    K_r, C_r : array_like
        Rail-input stiffness and damping matrices ``(n, m)`` [N/m, N·s/m, …]; ``C_r=None`` means
        zero.
    D_q, D_v, D_a : array_like or None
        Output matrices ``(p, n)`` on q, q̇ and q̈; ``None`` means zero (at least one given).
    f : array_like
        Frequencies [Hz], ≥ 0.
    E_r, E_rv : array_like, optional
        Direct feed-through ``(p, m)`` of the rail displacement and velocity (e.g. a wheel–rail
        contact force ``k_H (r − z_w)`` or a damper velocity relative to the rail).

    Returns
    -------
    numpy.ndarray of complex
        ``H`` of shape ``(n_f, p, m)`` [output unit per m of rail at that contact].

    Raises
    ------
    RailregenInputError
        Bad shapes, non-finite values, M not symmetric positive definite, negative frequencies.
    """
    M, C, K = _system(M, C, K)
    n = M.shape[0]
    K_r = _matrix("K_r", K_r, (n, None))
    m = K_r.shape[1]
    C_r = np.zeros((n, m)) if C_r is None else _matrix("C_r", C_r, (n, m))
    ds = {"D_q": D_q, "D_v": D_v, "D_a": D_a}
    given = [nm for nm, d in ds.items() if d is not None]
    if not given:
        raise RailregenInputError("D_q, D_v and D_a are all None; allowed: at least one (p×n)")
    p = _matrix(given[0], ds[given[0]], (None, n)).shape[0]
    D = {nm: np.zeros((p, n)) if d is None else _matrix(nm, d, (p, n)) for nm, d in ds.items()}
    E_r = np.zeros((p, m)) if E_r is None else _matrix("E_r", E_r, (p, m))
    E_rv = np.zeros((p, m)) if E_rv is None else _matrix("E_rv", E_rv, (p, m))
    f = _frequencies(f)

    H = np.empty((f.size, p, m), dtype=complex)
    for start in range(0, f.size, _CHUNK):
        fc = f[start:start + _CHUNK]
        jw = (1j * _TWO_PI * fc)[:, None, None]
        Z = K[None] + jw * C[None] + jw**2 * M[None]
        try:
            Q = np.linalg.solve(Z, K_r[None] + jw * C_r[None])
        except np.linalg.LinAlgError as exc:
            raise RailregenInputError(
                "f hits a singular dynamic stiffness K − ω²M + jωC (an undamped mode at one of "
                "the frequencies, or a rigid-body mode at f = 0); allowed: frequencies off the "
                "undamped modes") from exc
        D_w = D["D_q"][None] + jw * D["D_v"][None] + jw**2 * D["D_a"][None]
        H[start:start + _CHUNK] = D_w @ Q + E_r[None] + jw * E_rv[None]
    return H


def rail_input_response(H, f, speed, offset, side):
    """Combine the per-contact FRFs into FRFs per unit vertical profile and cross-level.

    A track harmonic ``z(x) = e^{jΩx}`` at speed V (ω = ΩV) reaches contact i as
    ``r_i = e^{jω·offset_i/V} e^{jωt}`` (vehicle reference point at x = Vt): the leading contact
    (largest offset) meets a feature first and every contact behind it is delayed by
    Δoffset/V (Iwnicki 2006, wheelbase filtering). With ``η_left = z + c/2`` and
    ``η_right = z − c/2`` (docs/track.md §1)

        H_z = Σ_i H_i e^{jω·offset_i/V},   H_c = Σ_i (side_i/2) H_i e^{jω·offset_i/V}.

    Moving the reference point only multiplies both by a common phase, which no PSD sees.

    Parameters
    ----------
    H : array_like of complex
        Per-contact FRFs ``(n_f, p, m)`` from :func:`frequency_response`.
    f : array_like
        Frequencies [Hz] ``(n_f,)``, ≥ 0.
    speed : float
        Vehicle speed V [m/s], > 0.
    offset : array_like
        Longitudinal position of each contact ahead of the reference point ``(m,)`` [m].
    side : array_like of int
        Rail of each contact ``(m,)``: +1 left, −1 right.

    Returns
    -------
    H_z, H_c : numpy.ndarray of complex
        FRFs ``(n_f, p)`` per metre of vertical profile and per metre of cross-level.

    Raises
    ------
    RailregenInputError
        Shapes that do not match, speed ≤ 0, negative frequencies, side not ±1.
    """
    H = np.asarray(H)
    if H.ndim != 3:
        raise RailregenInputError(f"H must have shape (n_f, p, m); got shape {H.shape}")
    f = _frequencies(f)
    if f.shape[0] != H.shape[0]:
        raise RailregenInputError(f"f must have one value per row of H ({H.shape[0]}); "
                                  f"got {f.shape[0]}")
    v = _speed(speed)
    m = H.shape[2]
    off = np.asarray(offset, dtype=float).reshape(-1) if np.ndim(offset) <= 1 else None
    if off is None or off.shape != (m,) or not np.all(np.isfinite(off)):
        raise RailregenInputError(f"offset must hold m = {m} finite values [m] (one per contact, "
                                  f"last axis of H); got shape {np.shape(offset)}")
    sd = np.asarray(side, dtype=float).reshape(-1) if np.ndim(side) <= 1 else None
    if sd is None or sd.shape != (m,):
        raise RailregenInputError(f"side must hold m = {m} values (one per contact); got shape "
                                  f"{np.shape(side)}")
    if not np.all(np.isin(sd, (-1.0, 1.0))):
        raise RailregenInputError(f"side must be +1 (left) or −1 (right) per contact; got "
                                  f"{np.asarray(side).tolist()}")
    phase = np.exp(1j * _TWO_PI * f[:, None] * off[None, :] / v)  # (n_f, m)
    H_z = np.einsum("fpm,fm->fp", H, phase)
    H_c = np.einsum("fpm,fm->fp", H, phase * (0.5 * sd)[None, :])
    return H_z, H_c


# ----------------------------------------------------------------------------------------------
# Spectra
# ----------------------------------------------------------------------------------------------


def spatial_to_temporal_psd(S, f, speed, wavelength_min=None, wavelength_max=None):
    """Temporal one-sided PSD seen at speed V from a spatial one-sided PSD.

    With Ω = 2πf/V, equal variance in corresponding bands (S_t df = S dΩ) gives
    ``S_t(f) = S(2πf/V)·2π/V`` (Iwnicki 2006, track irregularities; Newland 1993, ch. 5).
    Outside the wavelength band [λ_min, λ_max] (Ω outside [2π/λ_max, 2π/λ_min]) and at f = 0
    the result is 0: the band the track synthesis fills, and no DC variance.

    Parameters
    ----------
    S : callable
        One-sided spatial PSD ``S(Ω)`` [m²/(rad/m)] of Ω [rad/m] (``SpectrumSet.psd[...]``).
    f : array_like
        Frequencies [Hz], ≥ 0.
    speed : float
        Speed V [m/s], > 0.
    wavelength_min, wavelength_max : float, optional
        Wavelength band [m]; ``None`` leaves that side open.

    Returns
    -------
    numpy.ndarray
        One-sided temporal PSD [m²/Hz] at ``f``.
    """
    f = _frequencies(f)
    v = _speed(speed)
    if not callable(S):
        raise RailregenInputError(f"spatial PSD must be a callable S(Ω) [m²/(rad/m)]; got {S!r}")
    lo = 0.0 if wavelength_max is None else _TWO_PI / float(wavelength_max)
    hi = math.inf if wavelength_min is None else _TWO_PI / float(wavelength_min)
    if not (0 <= lo < hi):
        raise RailregenInputError(f"wavelength band wavelength_min={wavelength_min!r}, "
                                  f"wavelength_max={wavelength_max!r} m is not valid; allowed: "
                                  "0 < wavelength_min < wavelength_max")
    omega = _TWO_PI * f / v
    # band edges inclusive, with room for the rounding of f = V/λ → Ω = 2πf/V at the edges
    use = (omega > 0) & (omega >= lo * (1 - 1e-12)) & (omega <= hi * (1 + 1e-12))
    out = np.zeros_like(f)
    if np.any(use):
        out[use] = np.asarray(S(omega[use]), dtype=float) * (_TWO_PI / v)
    if not np.all(np.isfinite(out)) or np.any(out < 0):
        raise RailregenInputError("spatial PSD returned negative or non-finite values in the "
                                  "band; allowed: finite ≥ 0 [m²/(rad/m)]")
    return out


def response_psd(H_z, H_c, f, speed, S_z, S_c=None, wavelength_min=None, wavelength_max=None):
    """One-sided PSD of each output from the track PSDs (FRF × PSD).

    Vertical profile and cross-level are independent, so their contributions add
    (Newland 1993, ch. 7 and 9):

        S_y(f) = |H_z(f)|² S_z,t(f) + |H_c(f)|² S_c,t(f),  S_·,t(f) = S_·(2πf/V)·2π/V.

    Parameters
    ----------
    H_z, H_c : array_like of complex
        FRFs per unit profile and cross-level ``(n_f, …)`` (:func:`rail_input_response`);
        ``H_c`` may be ``None`` when ``S_c`` is.
    f : array_like
        Frequencies [Hz] ``(n_f,)``, ≥ 0.
    speed : float
        Speed V [m/s], > 0.
    S_z, S_c : callable or None
        One-sided spatial PSDs of vertical profile and cross-level [m²/(rad/m)] of Ω [rad/m],
        e.g. ``spectrum_set("china-hsr").psd["vertical"]`` and ``.psd["cross_level"]``;
        ``None`` means that component is absent.
    wavelength_min, wavelength_max : float, optional
        Wavelength band of the track [m] (e.g. the spectrum set's default band); outside it the
        track PSD is 0.

    Returns
    -------
    numpy.ndarray
        One-sided response PSD [output unit²/Hz], shape of ``H_z``.
    """
    f = _frequencies(f)
    if S_z is None and S_c is None:
        raise RailregenInputError("S_z and S_c are both None; allowed: at least one PSD")
    out = None
    for name, H, S in (("H_z", H_z, S_z), ("H_c", H_c, S_c)):
        if S is None:
            continue
        if H is None:
            raise RailregenInputError(f"{name} is None but its PSD is given; allowed: an FRF "
                                      "(n_f, …)")
        H = np.asarray(H)
        if H.ndim == 0 or H.shape[0] != f.shape[0]:
            raise RailregenInputError(f"{name} must have one row per frequency ({f.shape[0]}); "
                                      f"got shape {H.shape}")
        s_t = spatial_to_temporal_psd(S, f, speed, wavelength_min, wavelength_max)
        term = np.abs(H) ** 2 * s_t.reshape((-1,) + (1,) * (H.ndim - 1))
        if out is not None and out.shape != term.shape:
            raise RailregenInputError(f"H_z and H_c must have the same shape; got "
                                      f"{out.shape} and {term.shape}")
        out = term if out is None else out + term
    return out


def _band_integral(S, f, f_min, f_max):
    """∫ S df over [f_min, f_max] along axis 0 (trapezoid, band edges linearly interpolated)."""
    f = _increasing(f)
    S = np.asarray(S, dtype=float)
    if S.ndim == 0 or S.shape[0] != f.shape[0]:
        raise RailregenInputError(f"PSD must have one row per frequency ({f.shape[0]}); got "
                                  f"shape {S.shape}")
    if not np.all(np.isfinite(S)) or np.any(S < 0):
        raise RailregenInputError("PSD must be finite and ≥ 0")
    lo, hi = _band(f, f_min, f_max)
    lo, hi = max(lo, f[0]), min(hi, f[-1])
    if lo >= hi:
        return np.zeros(S.shape[1:])
    flat = S.reshape(f.size, -1)
    inner = (f > lo) & (f < hi)
    fb = np.concatenate(([lo], f[inner], [hi]))
    cols = [np.interp(fb, f, flat[:, j]) for j in range(flat.shape[1])]
    sb = np.stack(cols, axis=1)
    total = np.sum(0.5 * (sb[1:] + sb[:-1]) * np.diff(fb)[:, None], axis=0)
    return total.reshape(S.shape[1:])


def response_rms(S_y, f, f_min=None, f_max=None):
    """RMS of each output from its one-sided PSD, ``sqrt(∫ S_y df)`` over a frequency band.

    Trapezoidal rule on the given grid (resolve every resonance: see :func:`frequency_grid`).

    Parameters
    ----------
    S_y : array_like
        One-sided PSD ``(n_f, …)`` [unit²/Hz] (:func:`response_psd`).
    f : array_like
        Strictly increasing frequencies [Hz] ``(n_f,)``, ≥ 0.
    f_min, f_max : float, optional
        Band [Hz]; default the whole grid.

    Returns
    -------
    numpy.ndarray or float
        RMS [unit], shape ``S_y.shape[1:]``.
    """
    out = np.sqrt(_band_integral(S_y, f, f_min, f_max))
    return float(out) if out.ndim == 0 else out


def mean_power_linear_damper(c, S_v, f, f_min=None, f_max=None):
    """Mean power dissipated by a linear damper, ``P = c·E[v²] = c·∫ S_v df``.

    Parameters
    ----------
    c : float or array_like
        Damping coefficient(s) [N·s/m], ≥ 0, broadcast against ``S_v.shape[1:]``.
    S_v : array_like
        One-sided PSD of the damper velocity ``(n_f, …)`` [(m/s)²/Hz].
    f : array_like
        Strictly increasing frequencies [Hz] ``(n_f,)``.
    f_min, f_max : float, optional
        Band [Hz]; default the whole grid.

    Returns
    -------
    numpy.ndarray or float
        Mean dissipated power [W].
    """
    c = np.asarray(c, dtype=float)
    if not np.all(np.isfinite(c)) or np.any(c < 0):
        raise RailregenInputError(f"c={c.tolist()!r} N·s/m is out of range; allowed: finite ≥ 0")
    ms = _band_integral(S_v, f, f_min, f_max)
    try:
        out = c * ms
    except ValueError as exc:
        raise RailregenInputError(f"c must broadcast against the outputs {ms.shape}; got shape "
                                  f"{c.shape}") from exc
    return float(out) if out.ndim == 0 else out


def mean_square_scatter(S_y, f, duration, f_min=None, f_max=None):
    """Expected relative standard deviation of a mean-square estimate from a finite record.

    For a stationary Gaussian process averaged over T seconds,
    ``Var(ŷ²)/σ⁴ = ∫ S_y² df / (T (∫ S_y df)²) = 1/(B_e T)`` with the statistical bandwidth
    ``B_e = (∫ S_y df)² / ∫ S_y² df`` (Bendat & Piersol 2010, ch. 8; B_e = B for band-limited
    white noise). The same relative scatter applies to the mean power of a linear damper
    (c·v̂²); the RMS scatters half as much, ε/2. Valid for T much longer than the correlation
    time (B_e T ≫ 1).

    Parameters
    ----------
    S_y : array_like
        One-sided PSD ``(n_f, …)`` [unit²/Hz].
    f : array_like
        Strictly increasing frequencies [Hz].
    duration : float
        Record length T [s], > 0.
    f_min, f_max : float, optional
        Band [Hz].

    Returns
    -------
    numpy.ndarray or float
        Relative standard deviation ε of the mean square [-].
    """
    try:
        t = float(duration)
    except (TypeError, ValueError) as exc:
        raise RailregenInputError(f"duration must be a number [s]; got {duration!r}") from exc
    if not (math.isfinite(t) and t > 0):
        raise RailregenInputError(f"duration={duration!r} s is out of range; allowed: > 0")
    S_y = np.asarray(S_y, dtype=float)
    var = _band_integral(S_y, f, f_min, f_max)
    var2 = _band_integral(S_y**2, f, f_min, f_max)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.sqrt(var2 / t) / var
    return float(out) if out.ndim == 0 else out


def frequency_grid(speed, wavelength_min, wavelength_max, n=2000, modes=None,
                   points_per_mode=41):
    """Frequency grid [Hz] covering a track wavelength band at a speed, for FRF × PSD.

    Log-spaced from V/λ_max to V/λ_min; with ``modes``, each oscillating mode inside the band
    adds ``points_per_mode`` points uniformly over f_n(1 ± 5ζ) (± 5 half-power half-widths),
    so lightly damped peaks are resolved by the trapezoidal rule of :func:`response_rms`.

    Parameters
    ----------
    speed : float
        Speed V [m/s], > 0.
    wavelength_min, wavelength_max : float
        Wavelength band [m], 0 < λ_min < λ_max.
    n : int, default 2000
        Log-spaced points, ≥ 2.
    modes : ModalResult, optional
        Modes whose peaks are refined.
    points_per_mode : int, default 41
        Extra points per mode.

    Returns
    -------
    numpy.ndarray
        Strictly increasing frequencies [Hz].
    """
    v = _speed(speed)
    lmin, lmax = float(wavelength_min), float(wavelength_max)
    if not (math.isfinite(lmin) and math.isfinite(lmax) and 0 < lmin < lmax):
        raise RailregenInputError(f"wavelength band wavelength_min={wavelength_min!r}, "
                                  f"wavelength_max={wavelength_max!r} m is not valid; allowed: "
                                  "0 < wavelength_min < wavelength_max")
    if int(n) < 2:
        raise RailregenInputError(f"n={n!r} is out of range; allowed: integer ≥ 2")
    f_lo, f_hi = v / lmax, v / lmin
    parts = [np.geomspace(f_lo, f_hi, int(n))]
    if modes is not None:
        for fn, z, osc in zip(modes.natural_frequency_hz, modes.damping_ratio,
                              modes.oscillatory, strict=True):
            if osc and f_lo < fn < f_hi:
                half = 5.0 * max(float(z), 1e-4) * fn
                pts = np.linspace(fn - half, fn + half, int(points_per_mode))
                parts.append(pts[(pts > f_lo) & (pts < f_hi)])
    return np.unique(np.concatenate(parts))
