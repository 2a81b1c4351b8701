# A profile-shifted planetary stage as a gear designer writes it: the low-speed stage of the NREL 5-MW
# reference gearbox (Nejad et al., Wind Energy 19 (2016), Table V): sun 19, planets 17, ring 56 teeth
# (z_ring ≠ z_sun + 2 z_planet: the stage closes by its working centre distances), module 45 mm,
# face width 491 mm, centre distance 863 mm, profile shifts 0.617 / 0.802 / −0.501 and the printed tip
# and root diameters (they carry the tip alteration −10.861 mm). The planets' inertia and mass from
# their blanks (bore 400 mm). ASSUMPTIONS: the carrier's inertia, the sun's shaft to ground (the rest
# of the drivetrain as one spring), damping, backlash and transmission error; the torques load the
# drive flanks: 0.5 MN·m on the sun, −0.5·75/19 MN·m on the carrier (ring fixed).
bodies:
  carrier: {inertia: 2960.0}
  sun: {blank: {tip_diameter_mm: 978.839, root_diameter_mm: 798.061, face_width_mm: 491, bore_mm: 400.0}}
shafts:
  - {between: [sun, ground], diameter_mm: 533, length_mm: 500, c: 1.27e5}
planetary:
  - name: ps1
    sun: {body: sun, z: 19}
    ring: {body: ground, z: 56}
    carrier: {body: carrier, r: 0.863}
    planets: {n: 3, z: 17, blank: {tip_diameter_mm: 905.440, root_diameter_mm: 724.662, face_width_mm: 491, bore_mm: 400.0}}
    meshes:
      sun:  {cm: 2.3e5, backlash_m: 6.14e-4, em: 0.0, er: 1.0e-5,
             geometry: {module_mm: 45, face_width_mm: 491, x_driver: 0.617, x_driven: 0.802,
                        tip_diameter_driver_mm: 978.839, tip_diameter_driven_mm: 905.440,
                        root_diameter_driver_mm: 798.061, root_diameter_driven_mm: 724.662}}
      ring: {cm: 3.5e5, backlash_m: 6.14e-4, em: 0.0, er: 1.0e-5,
             geometry: {module_mm: 45, face_width_mm: 491, x_driver: -0.501, x_driven: 0.802,
                        tip_diameter_driver_mm: 2475.087, tip_diameter_driven_mm: 905.440,
                        root_diameter_driver_mm: 2677.507, root_diameter_driven_mm: 724.662}}
torques: {sun: 5.0e5, carrier: -1973684.2}
speed: {body: carrier, rpm: 12.1}
