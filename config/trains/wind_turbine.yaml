# The NREL 5-MW reference drivetrain with its published gearbox: Nejad, Guo, Gao & Moan, "Development
# of a 5 MW reference gearbox for offshore wind turbines", Wind Energy 19 (2016), Table V (the numbers
# as transcribed in shared/FACTS.md): two planetary stages and a helical parallel stage, 1 : 96.354.
#
# SOURCES (each number below says which):
#   [N]  Nejad et al. 2016, Table V: teeth, modules, pressure and helix angles, face widths, centre
#        distances, profile shifts, tip and root diameters (they carry the tip alteration), 3 planets;
#        bore ratios (bore/reference diameter) and the shafts of its SIMPACK model (diameter × length).
#   [J]  Jonkman, Butterfield, Musial & Scott, NREL/TP-500-38060 (2009): rotor inertia about the LSS
#        38 759 228 kg·m², generator inertia 534.116 kg·m², rated rotor speed 12.1 rpm, rated
#        mechanical power 5.296610 MW, region-2 torque constant 0.0255764 N·m/rpm², the equivalent
#        drive-shaft damper 6 215 000 N·m·s/rad.
#   [I]  ISO 6336-1 Method B from the geometry blocks (gearstudy.gearbox.geometry): k_m, ε_α, km_var.
# ASSUMPTIONS (this file's, marked as such):
#   * gears as blanks (gearstudy.gearbox.solids: the disc to the root circle plus the teeth at half
#     density, steel 7850 kg/m³) with the [N] bores: the bore ratio times the reference diameter,
#     80/171·855 = 400 mm (sun 1), 80/153·765 = 400 (planet 1), 100/189·378 = 200 (sun 2),
#     95/189·756 = 380 (planet 2), 3385/9143·1350.517 = 500 (wheel), 1809/3086·341.183 = 200 (pinion).
#   * carriers as two steel plates, ρπ t r⁴/2: stage 1 r = 1.0 m, t = 0.24 m in all (2960 kg·m²),
#     stage 2 r = 0.65 m, t = 0.15 m (330 kg·m²); the planets' mass rides on them at the pin radius.
#   * shafts: solid steel cylinders of the [N] SIMPACK model, G = 80 GPa (k = G·J/L, their inertia
#     lumped half onto each end); LSS 700 × 2000 mm carries [J]'s equivalent damper, the others
#     damping 1e-4 s × k. The generator: a damper to ground, the slope 2KΩ of [J]'s region-2 torque law
#     T = KΩ² at the generator speed of this gearbox, 2·0.0255764·1165.885 N·m/rpm = 569.50 N·m·s/rad;
#     the rotor's aerodynamic damping is left out.
#   * mesh damping 5 % of critical on each mesh's own two-gear mass, cm = 0.1·√(k_m m_e),
#     m_e = 1/(rb_driver²/I_driver + rb_driven²/I_driven) (a ring on ground: I = ∞).
#   * backlash b = half the minimum normal backlash (2/3)(0.06 + 0.0005 a + 0.03 m_n) mm of the common
#     AGMA guideline: 0.614, 0.327 and 0.304 mm; transmission error amplitude e_r 10 / 8 / 6 µm
#     (ISO 1328 grade 5–6 pitch deviations at these sizes), e_m = 0.
#   * the helical HSS mesh: the rectangular ISO stiffness wave of its transverse contact ratio
#     (geometry.stiffness_wave: rectangular; km_var 0.557, an upper bound of the variation). Its
#     geometry gives the smooth wave of its contact lines (ε_α 1.463, ε_β 1.421: a first harmonic of
#     7.6 % of k_m, km_harmonics), which the solver integrates by a Magnus step at 19 s a case against
#     0.2 s with the rectangular wave: the default again when trains with a smooth mesh are fast (issue 33).
#   * the planetary stages' pin radii are the [N] centre distances; the suns turn, relative to their
#     carriers, against the θ sense (sun_sense: -1) as every body here (see the signs below).
# Consequences, computed: ratio 4625/48 = 96.354 (generator 1165.885 rpm at 12.1 rpm), rated rotor
# torque 5.296610e6 W / (12.1·2π/60 rad/s) = 4.180074e6 N·m and at the generator 4.180074e6·48/4625 =
# 43 382.39 N·m; the fundamental period T0 = 38 rotor turns = 188.4 s (87 875 HSS mesh periods):
# too long for shooting, every case is classified from a long window (gearstudy.dynamics.solver).
# Units SI (geometry and dimension blocks in mm). Angles and torques are + AGAINST the rotor's sense
# of rotation (the model's mesh orientation puts a loaded planetary mesh on its drive flank when the
# sun takes torque in the + sense): the aerodynamic torque on the rotor is −4.180074e6 N·m, the
# generator's reaction +43 382.39 N·m, and the HSS mesh is written from the pinion (driver) to the
# wheel, so every mesh carries the load on its drive flank.
bodies:
  rotor: {inertia: 38759228.0}                                    # [J]
  carrier1: {inertia: 2960.0}                                     # ASSUMPTION: plates
  sun1: {blank: {tip_diameter_mm: 978.839, root_diameter_mm: 798.061, face_width_mm: 491, bore_mm: 400.0}}   # [N]
  carrier2: {inertia: 330.0}                                      # ASSUMPTION: plates
  sun2: {blank: {tip_diameter_mm: 432.845, root_diameter_mm: 341.845, face_width_mm: 550, bore_mm: 200.0}}   # [N]
  wheel: {blank: {tip_diameter_mm: 1395.372, root_diameter_mm: 1334.248, face_width_mm: 360, bore_mm: 500.0}}  # [N]
  pinion: {blank: {tip_diameter_mm: 380.751, root_diameter_mm: 319.627, face_width_mm: 360, bore_mm: 200.0}}  # [N]
  generator: {inertia: 534.116}                                   # [J]
shafts:                                                           # [N] SIMPACK shafts, diameter × length
  - {between: [rotor, carrier1], diameter_mm: 700, length_mm: 2000, c: 6215000.0}   # LSS; [J] damper
  - {between: [sun1, carrier2], diameter_mm: 533, length_mm: 500, c: 1.268e5}       # stage-1 output
  - {between: [sun2, wheel], diameter_mm: 333, length_mm: 666, c: 1.450e4}          # stage-2 output
  - {between: [pinion, generator], diameter_mm: 333, length_mm: 1000, c: 9.658e3}   # HSS
  - {between: [generator, ground], k: 0.0, c: 569.50}             # region-2 torque-law slope 2KΩ
planetary:
  - name: ps1                   # low-speed stage: carrier in, sun out, ring fixed; [N]
    sun: {body: sun1, z: 19}
    ring: {body: ground, z: 56}
    carrier: {body: carrier1, r: 0.863}
    planets: {n: 3, z: 17, blank: {tip_diameter_mm: 905.440, root_diameter_mm: 724.662, face_width_mm: 491, bore_mm: 400.0}}
    sun_sense: -1
    meshes:
      sun:  {cm: 2.344e5, backlash_m: 6.14e-4, em: 0.0, er: 1.0e-5,
             geometry: {module_mm: 45, face_width_mm: 491, x_driver: 0.617, x_driven: 0.802,
                        tip_diameter_driver_mm: 978.839, tip_diameter_driven_mm: 905.440,
                        root_diameter_driver_mm: 798.061, root_diameter_driven_mm: 724.662}}
      ring: {cm: 3.466e5, backlash_m: 6.14e-4, em: 0.0, er: 1.0e-5,
             geometry: {module_mm: 45, face_width_mm: 491, x_driver: -0.501, x_driven: 0.802,
                        tip_diameter_driver_mm: 2475.087, tip_diameter_driven_mm: 905.440,
                        root_diameter_driver_mm: 2677.507, root_diameter_driven_mm: 724.662}}
  - name: ps2                   # intermediate stage; [N]
    sun: {body: sun2, z: 18}
    ring: {body: ground, z: 93}
    carrier: {body: carrier2, r: 0.584}
    planets: {n: 3, z: 36, blank: {tip_diameter_mm: 815.655, root_diameter_mm: 724.655, face_width_mm: 550, bore_mm: 380.0}}
    sun_sense: -1
    meshes:
      sun:  {cm: 1.728e5, backlash_m: 3.27e-4, em: 0.0, er: 8.0e-6,
             geometry: {module_mm: 21, face_width_mm: 550, x_driver: 0.389, x_driven: 0.504,
                        tip_diameter_driver_mm: 432.845, tip_diameter_driven_mm: 815.655,
                        root_diameter_driver_mm: 341.845, root_diameter_driven_mm: 724.655}}
      ring: {cm: 3.861e5, backlash_m: 3.27e-4, em: 0.0, er: 8.0e-6,
             geometry: {module_mm: 21, face_width_mm: 550, x_driver: 0.117, x_driven: 0.504,
                        tip_diameter_driver_mm: 1906.074, tip_diameter_driven_mm: 815.655,
                        root_diameter_driver_mm: 2000.574, root_diameter_driven_mm: 724.655}}
meshes:                         # high-speed stage, helical 10°; [N]
  - {name: hss, driver: pinion, driven: wheel, z_driver: 24, z_driven: 95, cm: 1.487e5, backlash_m: 3.04e-4, em: 0.0,
     er: 6.0e-6,
     geometry: {module_mm: 14, helix_angle_deg: 10, face_width_mm: 360, centre_distance_mm: 861, stiffness_wave: rectangular,
                x_driver: 0.480, x_driven: 0.669, tip_diameter_driver_mm: 380.751, tip_diameter_driven_mm: 1395.372,
                root_diameter_driver_mm: 319.627, root_diameter_driven_mm: 1334.248}}
torques: {rotor: -4180074.4, generator: 43382.39}
speed: {body: rotor, rpm: 12.1}
mesh_damping: always
