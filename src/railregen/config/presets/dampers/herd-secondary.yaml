# HERD of seed 002, secondary-damper (SD) values of its Table 2 (no accumulator in the SD).
# Seed unit errors corrected here: piston areas are printed in m^3 (are m^2); motor displacement is
# printed "30 m^3/rev" (is 30 cm^3/rev = 30e-6 m^3/rev).
type: regenerative
name: herd-secondary
description: Hydraulic-electromagnetic regenerative damper, secondary suspension (seed 002 Table 2, SD)
cylinder:
  piston_area: 0.002          # m^2, A_A (rod-free chamber)
  rod_side_area: 0.0016       # m^2, A_B (annulus)
  stroke: 0.15                # m
  seal_friction: 0.0          # N
  compressible: false
  bulk_modulus: 1.5e9         # Pa, used only if compressible
  dead_volume: 5.0e-5         # m^3 per chamber, used only if compressible
fluid:
  density: 870.0              # kg/m^3
  viscosity: 0.04             # Pa*s
lines:
  length: 0.5                 # m, each chamber line
  diameter: 0.016             # m
  high_pressure_volume: 1.0e-4      # m^3
  high_pressure_bulk_modulus: 1.0e9 # Pa
check_valves:
  flow_coefficient: 2.533e-6  # m^3/(s*Pa^0.5)
  cracking_pressure: 1.0e4    # Pa
  transition_pressure: 1.0e3  # Pa
  leakage_conductance: 1.0e-13  # m^3/(s*Pa)
accumulator:
  kind: none
  capacity: 5.0e-4            # m^3
  preload: 2.0e6              # Pa gauge
  polytropic_exponent: 1.4
  port_constant: 0.0038       # m^3/(s*Pa^0.5)
  port_transition_pressure: 1.0e3  # Pa
motor:
  displacement: 1.8e-5        # m^3/rev (18 cm^3/rev)
  mechanical_efficiency: 0.95
  volumetric_efficiency: 0.95
  flow_resistance: 0.0        # Pa*s/m^3
  friction_torque: 0.0        # N*m
  friction_speed: 1.0         # rad/s
  viscous_friction: 0.0       # N*m*s
  leakage_pressure_scale: 1.0e4  # Pa
generator:
  shaft_inertia: 2.0e-4       # kg*m^2
  torque_constant: 0.93       # N*m/A
  emf_constant: 0.93          # V*s/rad
  inductance: 0.03            # H
  internal_resistance: 10.0   # ohm
  load_resistance: 10.0       # ohm
provenance:
  cylinder.piston_area: "seed 002 Table 2, row 'Piston area (SD)' 0.002 (unit printed m^3; an area is m^2)"
  cylinder.rod_side_area: "seed 002 Table 2, row 'Piston ring area (SD)' 0.0016 (unit printed m^3; is m^2)"
  cylinder.stroke: "seed 002 Table 2, row 'Maximum cylinder stroke' 0.15 m"
  cylinder.seal_friction: "seed 002 §2.2.1 assumption (c): mechanical friction not considered"
  cylinder.compressible: "seed 002 assumption (d) and seed 001 §2.1: fluid compressibility neglected"
  cylinder.bulk_modulus: "assumed: 1.5 GPa, mineral oil with little entrained air (reference.md §6a, WEC-Sim sets 1.5-2.1 GPa); only used when compressible"
  cylinder.dead_volume: "assumed: 50 cm^3 per chamber (end-of-stroke volume plus ports); only used when compressible"
  fluid.density: "assumed: 870 kg/m^3, ISO VG 46 mineral hydraulic oil (reference.md §6a uses 850)"
  fluid.viscosity: "assumed: 0.04 Pa*s = 46 mm^2/s x 870 kg/m^3, ISO VG 46 at 40 C"
  lines.length: "assumed: 0.5 m per chamber line, rectifier block mounted close to the cylinder (seeds give no pipe data)"
  lines.diameter: "assumed: 16 mm bore hose (laminar, Re < 2300, up to ~0.27 m/s piston speed (A_A = 0.005 m^2))"
  lines.high_pressure_volume: "assumed: 0.1 L oil between bridge outlet, accumulator port and motor inlet"
  lines.high_pressure_bulk_modulus: "assumed: 1.0 GPa effective (oil 1.5 GPa reduced by hose compliance)"
  check_valves.flow_coefficient: "seed 002 Table 2, row 'Check-valve constant D_C' 2.533e-6 (unit printed '-'; read as m^3/(s*Pa^0.5), which gives a plausible 0.6 bar at 0.63 L/s)"
  check_valves.cracking_pressure: "assumed: 0.1 bar low-cracking check valves; seed 001 §2.1 'opening pressure of the one-way valve set to a lower threshold'; seed 002's near-ideal efficiencies (Table 5) imply small valve losses"
  check_valves.transition_pressure: "numerical: laminar core of the square-root law, 0.01 bar"
  check_valves.leakage_conductance: "assumed: closed-valve leakage 0.01 L/min at 20 bar (keeps the bridge network well posed at rest)"
  accumulator.kind: "seed 002 §2.2: the accumulator 'was only used for the primary HERDs': none in the SD"
  accumulator.capacity: "unused in the SD (no accumulator); PD value kept: seed 002 Table 2, row 'Accumulator capacity (PD)' 5e-4 m^3"
  accumulator.preload: "unused in the SD (no accumulator); PD value kept: seed 002 Table 2, row 'Accumulator preload pressure (PD)' 20 bar (read as gauge)"
  accumulator.polytropic_exponent: "unused in the SD (no accumulator); PD value kept: seed 002 Table 2, row 'Gas specific heat ratio (PD)' 1.4"
  accumulator.port_constant: "unused in the SD (no accumulator); PD value kept: seed 002 Table 2, row 'Accumulator port constant (PD)' 0.0038 (unit printed '-'; read as m^3/(s*Pa^0.5), eq. 3)"
  accumulator.port_transition_pressure: "unused in the SD (no accumulator); PD value kept: numerical: laminar core of the square-root law, 0.01 bar"
  motor.displacement: "seed 002 Table 2, row 'Motor displacement (SD)' 18 (printed m^3/rev; is cm^3/rev)"
  motor.mechanical_efficiency: "seed 002 Table 2, row 'Mechanical efficiency' 95 %"
  motor.volumetric_efficiency: "seed 002 Table 2, row 'Volumetric efficiency' 95 %"
  motor.flow_resistance: "seed 002 assumption (c): motor internal losses other than the efficiencies not considered"
  motor.friction_torque: "seed 002 §2.2.1: transmission assumed without friction losses"
  motor.friction_speed: "numerical: regularisation speed of the Coulomb friction (inactive when friction is 0)"
  motor.viscous_friction: "seed 002 §2.2.1: viscous friction not considered"
  motor.leakage_pressure_scale: "numerical: pressure over which leakage direction follows the pressure sign, 0.1 bar"
  generator.shaft_inertia: "seed 002 Table 2, row 'Shaft moment of inertia' 0.0002 kg*m^2"
  generator.torque_constant: "seed 002 Table 2, row 'Torque coefficient' 0.93 N*m/A"
  generator.emf_constant: "seed 002 Table 2, row 'Electromotive voltage coefficient' 0.93 V*s/rad"
  generator.inductance: "seed 002 Table 2, row 'Internal inductance' 0.03 H"
  generator.internal_resistance: "seed 002 Table 2, row 'Internal resistance (SD)' 10 ohm"
  generator.load_resistance: "seed 002 Table 2, row 'External electrical load (SD)' 10 ohm"
