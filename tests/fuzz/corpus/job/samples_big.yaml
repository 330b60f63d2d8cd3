quality: {robustness: {samples: 1000000}}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
