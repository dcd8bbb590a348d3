# Conventional linear viscous primary vertical damper.
type: linear
name: linear
description: Conventional linear viscous primary vertical damper (seed 001 Table 4)
damping: 19600.0        # N*s/m
stroke: 0.15            # m
provenance:
  damping: "seed 001 Table 4, row 'Primary vertical damping' (19.6e3 N*s/m)"
  stroke: "seed 002 Table 2, row 'Maximum cylinder stroke' (same damper envelope)"
