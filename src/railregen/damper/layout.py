"""Flat-array layout shared by the compiled damper kernels.

A damper is handed to compiled code as one float64 parameter vector ``p`` (indices below), a slice
of the global state vector ``z`` and an output vector ``y`` of fixed length :data:`NY`. The same
layout serves the test rig and the vehicle model, so both run exactly the same physics.
"""

# damper kinds (p[KIND])
LINEAR = 0
BILINEAR = 1
REGENERATIVE = 2
KIND_NAMES = ("linear", "bilinear", "regenerative")

# accumulator kinds (p[ACC_KIND])
ACC_NONE = 0
ACC_GAS = 1
ACC_SPRING = 2

# --- parameter vector -------------------------------------------------------------------------
KIND = 0
STROKE = 1
# linear / bilinear (Maxwell) conventional damper
C_LOW = 2          # damping below knee velocity [N·s/m]
C_HIGH = 3         # damping above knee velocity [N·s/m]
V_KNEE = 4         # knee velocity [m/s]
K_SERIES = 5       # series (joint) stiffness [N/m]; 0 = rigid
# regenerative damper: cylinder
A_CAP = 10         # piston (rod-free, cap side) area A_A [m²]
A_ROD = 11         # annulus (rod side) area A_B [m²]
F_SEAL = 12        # seal + wall friction F_sf + F_wf [N]
V_SEAL = 13        # velocity scale of the friction regularisation [m/s]
COMPRESSIBLE = 14  # 1: chamber pressures are states (bulk modulus), 0: incompressible
BULK_MODULUS = 15  # effective bulk modulus of oil in the chambers [Pa]
V_DEAD = 16        # dead volume of each chamber at the end of stroke [m³]
# fluid and pipes
DENSITY = 17
VISCOSITY = 18     # dynamic viscosity [Pa·s]
R_PIPE = 19        # laminar resistance of each chamber line [Pa·s/m³]
PIPE_D = 20        # line diameter [m] (for the Reynolds number output)
# check valves (rectifier bridge, four identical valves)
CV_COEFF = 21
CV_CRACK = 22
CV_PTRANS = 23
CV_LEAK = 24
# high-pressure line (bridge outlet, motor inlet, accumulator port)
V_LINE = 25
BULK_LINE = 26
# accumulator
ACC_KIND = 27
ACC_PORT = 28      # port constant C_ac [m³/(s·Pa^0.5)]
ACC_PTRANS = 29
ACC_CAPACITY = 30  # V_ac [m³]
ACC_PRELOAD = 31   # gauge [Pa]
ACC_EXPONENT = 32  # k_ac
ACC_COMPLIANCE = 33  # spring accumulator C_s [m³/Pa]
ACC_STOP = 34      # end-stop stiffness [Pa/m³]
P_ATM = 35
# hydraulic motor
DISPLACEMENT = 36  # D_M [m³/rev]
ETA_MECH = 37
ETA_VOL = 38
F_HM = 39          # internal hydraulic resistance f_hm [Pa·s/m³] (seed 001 P_hm)
T_FRICTION = 40    # Coulomb friction torque T_rf [N·m]
W_FRICTION = 41    # regularisation speed of the friction torque [rad/s]
B_VISCOUS = 42     # viscous shaft friction [N·m·s]
P_LEAK_SCALE = 43  # pressure scale that turns leakage direction with pressure [Pa]
# shaft and generator
INERTIA = 44       # J_t [kg·m²]
K_TORQUE = 45      # K_T [N·m/A]
K_EMF = 46         # K_E [V·s/rad]
INDUCTANCE = 47    # L_G [H]
R_INTERNAL = 48    # R_in [Ω]
R_LOAD = 49        # R_B / R_ex [Ω]
# high-pressure line formulation (see regenerative.py): LINE_AUTO (0, what to_params leaves) takes
# the quasi-steady line node when an accumulator is present, LINE_COMPLIANT keeps the line
# pressure as a state behind the accumulator port
LINE_MODEL = 50
# partitioned (IMEX) formulation, set by the vehicle models for ``solver.method = "imex"``
# (railregen.solver.imex); 0 for every other solver. The stick band of the rectifier's force jump
# at a velocity reversal is |v| < STICK_BAND·ΔF (regenerative.stick_band_half_width)
STICK_BAND = 51    # h·g_dd/κ [m/(s·N)]: step × the damper's mobility / κ
# derived from the fields above (derive, called by config.damper.to_params): what the compiled
# hot paths would otherwise divide by at every evaluation. A scalar division has several times
# a multiplication's latency, and the line node's Newton iterations are chains of dependent
# operations (issue 12: 7 of 11 divisions per iteration went this way)
ACC_WIDTH = 52           # softplus width of the accumulator's empty-stop blend [m³]
INV_ACC_WIDTH = 53       # 1/ACC_WIDTH
INV_ACC_COMPLIANCE = 54  # 1/ACC_COMPLIANCE (0 without a spring accumulator)
C_LINE = 55              # compliance of the high-pressure line V_LINE/BULK_LINE [m³/Pa]
INV_P_LEAK_SCALE = 56    # 1/P_LEAK_SCALE
INV_V_SEAL = 57          # 1/V_SEAL
INV_INERTIA = 58         # 1/INERTIA (0 for a massless shaft)
INV_INDUCTANCE = 59      # 1/INDUCTANCE (0 for an algebraic current)
CV_SIGMA_PER_FLOW = 60   # 1/(CV_COEFF·√CV_PTRANS): the tabulated valve inverse's argument per flow
NP = 61



def _reciprocal(x: float) -> float:
    return 1.0 / x if x != 0.0 else 0.0


def derive(p):
    """Fill the derived slots (``ACC_WIDTH`` … ``CV_SIGMA_PER_FLOW``) of a regenerative damper's
    parameter vector from its physical fields, in place; returns ``p``. Any code that changes
    one of those fields after :func:`railregen.config.damper.to_params` calls this again."""
    if int(p[KIND]) != REGENERATIVE:
        return p
    width = max(p[ACC_PRELOAD], 1e4) / p[ACC_STOP] if p[ACC_STOP] > 0.0 else 0.0
    p[ACC_WIDTH] = width
    p[INV_ACC_WIDTH] = _reciprocal(width)
    p[INV_ACC_COMPLIANCE] = _reciprocal(p[ACC_COMPLIANCE])
    p[C_LINE] = p[V_LINE] / p[BULK_LINE] if p[BULK_LINE] > 0.0 else 0.0
    p[INV_P_LEAK_SCALE] = _reciprocal(p[P_LEAK_SCALE])
    p[INV_V_SEAL] = _reciprocal(p[V_SEAL])
    p[INV_INERTIA] = _reciprocal(p[INERTIA])
    p[INV_INDUCTANCE] = _reciprocal(p[INDUCTANCE])
    p[CV_SIGMA_PER_FLOW] = _reciprocal(p[CV_COEFF] * p[CV_PTRANS] ** 0.5)
    return p


# line formulations (p[LINE_MODEL])
LINE_AUTO = 0
LINE_COMPLIANT = 1

# --- state slots of a regenerative damper -------------------------------------------------------
# with the quasi-steady line node (accumulator present) p_line is not a state: the other slots
# shift down by one (regenerative.state_shift)
S_P_LINE = 0
S_V_ACC = 1
S_OMEGA = 2
S_CURRENT = 3
S_P_CAP = 4
S_P_ROD = 5
NZ_REGEN = 6

# --- outputs --------------------------------------------------------------------------------------
# name, unit, description
OUTPUTS = (
    ("force", "N", "damper force, tension positive (resists extension)"),
    ("p_cap", "Pa", "gauge pressure in the rod-free (piston) chamber A"),
    ("p_rod", "Pa", "gauge pressure in the rod chamber B"),
    ("p_line", "Pa", "gauge pressure of the high-pressure line (motor inlet)"),
    ("p_accumulator", "Pa", "accumulator oil-side gauge pressure"),
    ("q_delivered", "m3/s", "flow delivered by the rectifier bridge to the high-pressure line"),
    ("q_motor", "m3/s", "flow through the hydraulic motor including leakage"),
    ("q_accumulator", "m3/s", "flow into the accumulator"),
    ("omega", "rad/s", "motor/generator shaft speed"),
    ("current", "A", "generator current"),
    ("voltage_load", "V", "voltage across the external load"),
    ("motor_torque", "N*m", "hydraulic motor output torque"),
    ("p_min_abs", "Pa", "lowest absolute chamber pressure (cavitation if near 0)"),
    ("reynolds", "1", "largest line Reynolds number (laminar law valid below ~2300)"),
    ("power_in", "W", "mechanical input power F*v"),
    ("loss_check_valves", "W", "power lost in the four check valves"),
    ("loss_pipes", "W", "power lost in the lines (laminar Darcy-Weisbach)"),
    ("loss_motor_volumetric", "W", "motor leakage loss (volumetric efficiency)"),
    ("loss_motor_hydraulic", "W", "motor internal flow loss f_hm*q^2"),
    ("loss_motor_mechanical", "W", "motor torque loss (mechanical efficiency)"),
    ("loss_shaft_friction", "W", "shaft friction (T_rf, viscous)"),
    ("loss_seal_friction", "W", "cylinder seal and wall friction"),
    ("loss_accumulator_port", "W", "accumulator port throttling"),
    ("loss_generator_copper", "W", "copper loss I^2*R_in"),
    ("loss_generator_conversion", "W", "(K_T-K_E)*I*omega, zero for an ideal PM machine"),
    ("loss_conventional", "W", "dissipation of a conventional (viscous) damper"),
    ("compressibility_residual", "W", "non-conservative part of the chamber compliance: the linear "
     "bulk-modulus law (compressible chambers) or the stick band that stands for it at velocity "
     "reversals (solver imex)"),
    ("power_out", "W", "electrical output power I^2*R_load"),
)
NY = len(OUTPUTS)
Y = {name: i for i, (name, _, _) in enumerate(OUTPUTS)}
# integer constants Y_<NAME> for compiled code (numba freezes module-level ints)
for _name, _i in Y.items():
    globals()[f"Y_{_name.upper()}"] = _i
Y_FORCE = Y["force"]
Y_POWER_IN = Y["power_in"]
Y_POWER_OUT = Y["power_out"]
# power channels integrated to energies by the solver (same quadrature as the states)
POWER_FIRST = Y_POWER_IN
POWER_LAST = Y_POWER_OUT  # inclusive
LOSS_NAMES = tuple(n for n, _, _ in OUTPUTS[POWER_FIRST + 1:POWER_LAST])
