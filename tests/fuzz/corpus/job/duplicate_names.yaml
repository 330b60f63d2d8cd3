parts:
  - {name: box, file: parts/box.stl, mass: 120}
  - {name: box, file: b.stl, mass: 1}
