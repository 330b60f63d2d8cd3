? [a, b]
: 1
parts:
  - {name: box, file: parts/box.stl, mass: 120}
