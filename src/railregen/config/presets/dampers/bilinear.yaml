# CRH380A primary vertical damper: bilinear characteristic in series with the joint stiffness.
type: bilinear
name: bilinear
description: CRH380A primary vertical damper, bilinear with series joint stiffness (Maxwell, EN 13802)
damping_low: 19600.0       # N*s/m up to the knee
damping_high: 14700.0      # N*s/m above the knee
knee_velocity: 0.1         # m/s
series_stiffness: 4.9e6    # N/m
stroke: 0.15               # m
provenance:
  damping_low: "reference.md §7a (CRH380A parameter set Par_Vehicle_CRH380A_v6.m): 19.6 kN*s/m up to 0.1 m/s; equals seed 001 Table 4"
  damping_high: "reference.md §7a: 14.7 kN*s/m above 0.1 m/s"
  knee_velocity: "reference.md §7a: knee at 0.1 m/s"
  series_stiffness: "reference.md §7a: series (joint) stiffness 4.9 MN/m"
  stroke: "seed 002 Table 2, row 'Maximum cylinder stroke'"
