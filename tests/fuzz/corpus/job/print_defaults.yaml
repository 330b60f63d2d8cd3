# fingerforge design job: every key with its default (SPEC). Units: mm, g, rad.
method: physical                            # physical (SPEC §11) | paper (SPEC §§1-9 exactly)
grasp_space:
  depth: 5                                  # mm below the part's top: the contact plane
  theta: {from: 0.0, to: 6.2, step: 0.1}    # rad, 'to' included
  y_o:   {from: -10, to: 10, step: 1}       # mm, lateral offset of the gripping axis
  theta_solve: null                         # move a pose whose finger-2 tips do not both touch to
                                            # where they do, within half a theta step; null: true
                                            # under physical, false under paper (docs/design.md)
finger:
  d_f: {from: 5, to: 33, step: 2}           # mm, tip spacing of finger 2; or a list [7, 11, 33]
  d_f_max: null                             # mm, the standard grasp's spacing; null: the largest d_f
  tip_depth: 3                              # h_t, mm; or a list or range: a design parameter
  offset: 0                                 # mm, finger 1's tips along the tip row from finger 2's
                                            # centre; a value, a list or a range (docs/design.md)
  tips_1: 1                                 # finger 1's tips: 1 (three contacts) or 2 (four); or [1, 2]
  d_1: null                                 # mm, finger 1's tip spacing with two tips; null: as d_f
  contact_tolerance: 0.1                    # tau, mm
  point_cloud_radius: 0.5                   # r_pc, mm (point-cloud parts)
  tip_radius: 1                             # mm, printable finger: half-cylinder tips (docs/fingers.md)
  tip_height: 4                             # mm, centred on the contact plane
  base_length: 44                           # mm, along the tip row
  base_width: 6                             # mm, plate behind the base face
  base_height: 47                           # mm, tips' bottom to the mount datum
  mount: franka                             # franka | flat
  flat: {plate_thickness: 6, plate_depth: 12, bolts_lateral: 2, bolts_depth: 1, bolt_pitch_lateral: 20,
         bolt_pitch_depth: 6, bolt_hole_diameter: 3.4, counterbore_diameter: 6.5, counterbore_depth: 3.5}
gripper:
  force: 70                                 # N per finger, the continuous grip force (Franka Hand)
  opening: {min: null, max: null}           # mm, jaw opening range; null: 0 and 80 under physical
                                            # (the Franka Hand's stroke), no stroke check under paper
  hand: {mass: 500, length: 140, width: 60,   # the robot model's hand (docs/robot-export.md): finger.mount flat's
         height: 60, finger_speed: 100,     # body (g, mm), flange to finger datum (mm), finger speed (mm/s);
         finger_density: 1.24}              # g/cm3, the printed fingers' masses (both mounts)
hold:                                       # physical: can the gripper hold the part? (SPEC §11.3)
  load: 5                                   # N along -z at the load point, besides the weight
quality:
  weights: {fc: 0.25, com: 0.25, r: 0.25, v: 0.25, hold: null}  # >= 0, summing to 1; hold: physical only;
                                            # null: 0.5 under physical, the four scaled by 0.5, 0 under paper
  robustness: {samples: 10, sigma_theta: 0.05, sigma_y: 0.5, alpha: 0.4,
               contact_check: null}         # perturbed poses must pass checks 1, 2, 3|11.2, 4 too
                                            # (SPEC §11.4); null: true under physical, false under paper
  seed: 0
  gravity: 9.81                             # m/s^2, for M_G
baseline:                                   # the Ferrari-Canny epsilon comparison
  cone_edges: 8
  torque_scale: null                        # mm; null: each part's standard-grasp radius
optimiser:                                  # how the design space is searched (docs/design.md)
  method: grid                              # grid (every design) | nlopt (NLopt over the ranges)
  algorithm: direct_l                       # nlopt's global algorithm: direct_l | crs2 | esch
  polish: bobyqa                            # then a local polish: bobyqa | neldermead | none
  max_evaluations: 400                      # nlopt: designs evaluated at most
  on_steps: null                            # nlopt: designs on the ranges' steps; false: anywhere (0.01 mm); null: true
  seed: 0                                   # nlopt: crs2's and esch's random stream
tessellation:                               # STEP/IGES import
  chordal_deflection: 0.05                  # mm
  angular_deflection: 0.1                   # rad
parts:
  - name: housing                           # unique in the job; it keys the Q_r stream
    file: parts/housing.step                # relative to the job file
    units: mm                               # for unitless formats (STL, OBJ, PLY, OFF)
    scale: 1                                # factor after units, before up (normalised meshes)
    up: +z                                  # the file axis that becomes +z
    rotate_deg: [0, 0, 0]                   # extrinsic X, then Y, then Z, after 'up'
    mass: 300                               # g
    friction: 0.6                           # mu > 0
    com: null                               # [x, y, z] in the file's frame and units; null: computed
