parts:
  - {name: box, file: parts/box.stl, mass: 120, units: km}
