# Conventional linear viscous secondary vertical damper (one per bogie side).
type: linear
name: linear-secondary
description: Conventional linear viscous secondary vertical damper, 20 kN*s/m per bogie side
damping: 20000.0        # N*s/m
stroke: 0.15            # m
provenance:
  damping: "assumed (issue 4 vehicle table): 20 kN*s/m per side, about the quasi-static equivalent of seed 002's SD HERD (21.1 kN*s/m in compression, 13.5 in extension); reference.md §5(b) lists 10, §7a 40 kN*s/m"
  stroke: "seed 002 Table 2, row 'Maximum cylinder stroke' 0.15 m"
