baseline: {cone_edges: 2}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
