finger: {d_f: [20, 60]}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
