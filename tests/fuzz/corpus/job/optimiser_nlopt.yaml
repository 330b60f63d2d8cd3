optimiser: {method: nlopt, algorithm: crs2, on_steps: false, seed: 3}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
