# every section, explicit values
method: paper
grasp_space:
  depth: 4.5
  theta: {from: 0, to: 3.1, step: 0.2}
  y_o: {from: -5, to: 5, step: 2.5}
finger:
  d_f: [7, 11, 33]
  d_f_max: 40
  tip_depth: 2
  contact_tolerance: 0.05
  point_cloud_radius: 0.4
  tip_radius: 1.5
  mount: flat
  flat: {plate_thickness: 5, bolts_lateral: 3, bolts_depth: 2, bolt_pitch_lateral: 12}
gripper:
  force: 40
  opening: {min: 0, max: 80}
quality:
  weights: {fc: 0.4, com: 0.2, r: 0.2, v: 0.2}
  robustness: {samples: 5, sigma_theta: 0.01, sigma_y: 0.2, alpha: 0.5}
  seed: 42
  gravity: 9.80665
baseline: {cone_edges: 16, torque_scale: 12}
tessellation: {chordal_deflection: 0.02, angular_deflection: 0.05}
parts:
  - name: housing
    file: parts/housing.step
    units: cm
    up: -y
    rotate_deg: [0, 90, +45]
    mass: 300
    friction: 0.5
    com: [1, 2.5, -3e-1]
  - name: cloud
    file: /abs/scan.ply
    mass: 12.5
    com: [0, 0, 0]
