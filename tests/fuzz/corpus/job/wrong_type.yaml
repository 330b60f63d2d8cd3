parts:
  - {name: box, file: parts/box.stl, mass: heavy}
