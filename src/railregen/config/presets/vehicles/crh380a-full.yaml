# CRH380A-class intermediate car, full 3-D model (issue 5). The vertical values are those of
# crh380a.yaml (same masses, spans and stiffnesses, so the two models compare).
name: crh380a-full
description: CRH380A-class high-speed car, full 3-D model (35 DoF)
carbody_mass: 34934.0            # kg
carbody_roll_inertia: 1.102e5    # kg*m^2
carbody_pitch_inertia: 1.666e6   # kg*m^2
bogie_mass: 3120.0               # kg
bogie_roll_inertia: 1847.0       # kg*m^2
bogie_pitch_inertia: 1249.0      # kg*m^2
wheelset_mass: 1751.8            # kg
wheelset_roll_inertia: 685.0     # kg*m^2
primary_stiffness: 1.176e6       # N/m per axlebox
secondary_stiffness: 2.6e5       # N/m per air spring
half_bogie_distance: 8.75        # m
half_wheelbase: 1.25             # m
primary_spring_half_span: 1.0    # m
primary_damper_half_span: 1.0    # m
secondary_spring_half_span: 1.23 # m
secondary_damper_half_span: 1.23 # m
contact_half_span: 0.7465        # m
wheel_radius: 0.43               # m
contact_constant: 5.182e-8       # m/N^(2/3), Hertz: delta = G * N^(2/3)
loads:
  tare: 33786.0
  seated: 39626.0
  laden: 41226.0
  crush: 44994.0
carbody_yaw_inertia: 1.5722e6  # kg*m^2
bogie_yaw_inertia: 2280.0        # kg*m^2
wheelset_yaw_inertia: 685.0      # kg*m^2
wheelset_spin_inertia: 76.0      # kg*m^2
carbody_cg_height: 1.592         # m above rail top
bogie_cg_height: 0.578           # m
secondary_height: 0.740          # m, air-spring plane
primary_height: 0.43             # m, axle centre
floor_height: 1.30               # m, comfort measuring points
primary_longitudinal_stiffness: 9.49e6   # N/m per axlebox
primary_lateral_stiffness: 3.99e6        # N/m per axlebox
secondary_longitudinal_stiffness: 168.9e3  # N/m per air spring
secondary_lateral_stiffness: 168.9e3       # N/m per air spring
secondary_lateral_damping: 58.8e3          # N*s/m below the knee
secondary_lateral_damping_high: 24.6e3     # N*s/m above the knee
secondary_lateral_knee_velocity: 0.1       # m/s
secondary_lateral_series_stiffness: 17.15e6  # N/m
secondary_lateral_damper_height_carbody: 0.622  # m
secondary_lateral_damper_height_bogie: 0.622    # m
yaw_damping: 2.4525e6            # N*s/m per damper below the knee
yaw_damping_high: 49.95e3        # N*s/m above the knee
yaw_knee_velocity: 0.004         # m/s
yaw_series_stiffness: 8.82e6     # N/m
yaw_damper_half_span: 1.35       # m
bump_stop_clearance: 0.020       # m
bump_stop_stiffness: 1.75e6      # N/m beyond the clearance
anti_roll_stiffness: 1.0e6       # N*m/rad per bogie
traction_rod_stiffness: 7.882e6  # N/m per bogie
traction_rod_half_span: 0.0      # m (one rod on the centre line)
motored_wheelsets: [true, true, true, true]   # CRH380A motor car: all four axles driven
braked_wheelsets: [true, true, true, true]
gear_ratio: 2.379
resistance_a: 1000.0             # N, Davis A per car
resistance_b: 15.0               # N*s/m
resistance_c: 1.0                # N*s^2/m^2
provenance:
  carbody_mass: "seed 001 Table 4 (34.934e3 kg)"
  carbody_roll_inertia: "reference.md §7a (CRH380A set, Jcx = 110.2e3 kg*m^2)"
  carbody_pitch_inertia: "reference.md §7a (Jcy = 1666e3 kg*m^2)"
  bogie_mass: "seed 001 Table 4 'Total bogie frame mass' 3.12e3 kg"
  bogie_roll_inertia: "reference.md §7a (Jbx = 1847 kg*m^2)"
  bogie_pitch_inertia: "reference.md §7a (Jby = 1249 kg*m^2)"
  wheelset_mass: "seed 001 Table 4 (1.7518e3 kg)"
  wheelset_roll_inertia: "reference.md §7a (Jwx = 685 kg*m^2)"
  primary_stiffness: "seed 001 Table 4 (1176e3 N/m)"
  secondary_stiffness: "seed 001 Table 4 (260e3 N/m)"
  half_bogie_distance: "reference.md §5(a),(b): bogie centres 17.5 m (CRH2/CRH380A)"
  half_wheelbase: "reference.md §5(a): wheelbase 2500 mm"
  primary_spring_half_span: "reference.md §5(b) b1 = 1.0 m; §7a primary lateral span 2.0 m"
  primary_damper_half_span: "reference.md §7a: primary vertical damper half-span 1.0 m"
  secondary_spring_half_span: "reference.md §5(b) b2 = 1.23 m (§7a air-spring span 2.46 m)"
  secondary_damper_half_span: "issue 4 table: 1.23 m (reference.md §5(b) gives 1.323 m for the secondary vertical damper)"
  contact_half_span: "reference.md §5(b): half gauge of the contact points 0.7465 m"
  wheel_radius: "reference.md §5(a): 860 mm new wheel (r0 = 0.43 m)"
  contact_constant: "reference.md §3b: Zhai's empirical G = 4.57 R^-0.149 x 1e-8 m/N^(2/3) for R = 0.43 m (tagged [M] there); checked against Hertz theory in tests"
  loads: "seed 002 Table 4: tare 33.786 t, fully seated 39.626 t, fully laden 41.226 t, crush 44.994 t (carbody masses; inertias scaled with mass)"
  carbody_yaw_inertia: "reference.md §7a (Jcz = 1572.2e3 kg*m^2)"
  bogie_yaw_inertia: "reference.md §7a (Jbz = 2280 kg*m^2)"
  wheelset_yaw_inertia: "reference.md §7a (Jwz = 685 kg*m^2)"
  wheelset_spin_inertia: "reference.md §7a (Jwy = 76 kg*m^2; motor and gearbox lumped into the bogie frame)"
  carbody_cg_height: "reference.md §5(b) chain: secondary plane 0.740 m + carbody CG to secondary suspension 0.852 m (assumed chain; CRH6 §5(c) has 1.712 m)"
  bogie_cg_height: "reference.md §5(b): wheel radius 0.43 m + frame CG to wheelset centre 0.148 m"
  secondary_height: "reference.md §5(b): bogie CG 0.578 m + frame CG to secondary suspension 0.162 m"
  primary_height: "assumed: primary longitudinal/lateral springs act at the axle centre (r0 = 0.43 m)"
  floor_height: "assumed: 1.30 m floor height of the comfort measuring points (no source found)"
  primary_longitudinal_stiffness: "reference.md §5(e) k_px = 9.49e6 N/m (CRH2-type set, same b1/b2 as §5(b)). §7a's K1x = 0.98 MN/m (the coil springs alone?) leaves this model's wheelsets hunting below 350 km/h (linear eigenvalues), which the CRH380A does not"
  primary_lateral_stiffness: "reference.md §5(e) k_py = 3.99e6 N/m (see primary_longitudinal_stiffness; §7a: 0.98 MN/m)"
  secondary_longitudinal_stiffness: "reference.md §7a (K2x = 168.9 kN/m per air spring)"
  secondary_lateral_stiffness: "seed 001 Table 4 'Secondary lateral stiffness' 168.9e3 N/m (= §7a K2y)"
  secondary_lateral_damping: "seed 001 Table 4 'Secondary lateral damping' 58.8e3 N*s/m (= §7a, up to 0.1 m/s)"
  secondary_lateral_damping_high: "reference.md §7a (24.6 kN*s/m above 0.1 m/s)"
  secondary_lateral_knee_velocity: "reference.md §7a (0.1 m/s)"
  secondary_lateral_series_stiffness: "reference.md §7a (17.15 MN/m)"
  secondary_lateral_damper_height_carbody: "reference.md §5(b): carbody CG 1.592 m - 0.97 m (CG to secondary lateral damper)"
  secondary_lateral_damper_height_bogie: "reference.md §5(b): bogie CG 0.578 m + 0.044 m (frame CG to secondary lateral damper); both ends at 0.622 m"
  yaw_damping: "reference.md §7a (2.4525 MN*s/m up to 0.004 m/s). Seed 001 Table 4 gives 'Secondary yaw damping' 98e3 N*s/m, about twice §7a's high-speed slope (two dampers per side lumped?); with 98 kN*s/m linear the bogie hunting mode of this model is at its stability limit near 200 km/h, so the CRH380A-specific §7a law is used"
  yaw_damping_high: "reference.md §7a (49.95 kN*s/m above 0.004 m/s)"
  yaw_knee_velocity: "reference.md §7a (0.004 m/s)"
  yaw_series_stiffness: "seed 001 Table 4 'Secondary yaw stiffness' 8820e3 N/m (= §7a series stiffness 8.82 MN/m)"
  yaw_damper_half_span: "reference.md §7a yaw-damper span 2.70 m; §5(b) half yaw damper arm 1.35 m"
  bump_stop_clearance: "reference.md §7a (20 mm free play)"
  bump_stop_stiffness: "reference.md §7a table linearised: 49 kN at 48 mm, i.e. 49e3/(0.048-0.020) N/m"
  anti_roll_stiffness: "reference.md §7a (1 MN*m/rad)"
  traction_rod_stiffness: "reference.md §7a (7.882 MN/m)"
  motored_wheelsets: "seed 002 §2 (motor car with traction transmission); reference.md §5(a): CRH380A motor car, all four axles driven (set motored_wheelsets: [false, false, false, false] for a trailer car)"
  braked_wheelsets: "assumed: braking on all axles (disc brakes on every wheelset)"
  gear_ratio: "reference.md §5(a): gear ratio 2.379"
  resistance_a: "assumed (no CRH380A Davis coefficients in the seeds or reference.md): A = 1 kN, B = 15 N*s/m, C = 1.0 N*s^2/m^2 per intermediate car, R = 11.9 kN at 350 km/h (about 95 kN for an 8-car set)"
  resistance_b: "assumed, see resistance_a"
  resistance_c: "assumed, see resistance_a"
  traction_rod_half_span: "assumed: single traction rod on the bogie centre line (acts on yaw only when offset)"
