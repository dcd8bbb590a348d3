# CRH380A-class intermediate car, vertical subset (issue 4 vehicle table).
name: crh380a
description: CRH380A-class high-speed car, vertical model (17 DoF)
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
