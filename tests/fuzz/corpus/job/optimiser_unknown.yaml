optimiser: {method: simplex, max_evaluations: 0}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
