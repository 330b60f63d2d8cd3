parts:
  - {name: box, file: parts/box.stl, mass: 120, frictoin: 0.4}
