finger: {mount: clamp}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
