finger: {d_f: {from: 5, to: 9, step: 2}}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
