method: exact
parts:
  - {name: box, file: parts/box.stl, mass: 120}
