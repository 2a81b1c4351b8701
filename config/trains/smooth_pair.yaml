# The paper's pair (config/config.yaml's numbers, 1500 rpm) as a two-body train with a smooth mesh
# stiffness k(t) = k_m (1 − Σ_n k_n cos(n ω t + ψ_n)) (issue 20; Kahraman & Singh 1991 write it so).
# ASSUMPTION: the two harmonics are the first two Fourier terms of the rectangular wave km_var = 0.3,
# contact_ratio = 1.6 (k_n = 2·0.3·|sin(0.6 n π)|/(n π), ψ_n = π − 0.6 n π (mod 2π, sign folded in));
# tests/test_smooth_stiffness.py checks that more terms converge to that wave's exact response.
bodies:
  pinion: {inertia: 0.207}
  gear: {inertia: 44.355}
shafts:
  - {between: [pinion, ground], k: 254000.0, c: 500.0}
  - {between: [gear, ground], k: 4027000.0, c: 500.0}
meshes:
  - {name: mesh, driver: pinion, driven: gear, z_driver: 25, z_driven: 98, rb_driver: 0.1, rb_driven: 0.4,
     km: 6.0e6, cm: 800.0, backlash_m: 2.0e-5, em: 2.0e-5, er: 3.0e-5, phi: 0.0,
     km_harmonics: [{order: 1, amplitude: 0.18164, phase_rad: 1.25664},
                    {order: 2, amplitude: 0.05613, phase_rad: 2.51327}]}
torques: {pinion: 100.0, gear: -300.0}
speed: {body: pinion, rpm: 1500.0}
mesh_damping: always
