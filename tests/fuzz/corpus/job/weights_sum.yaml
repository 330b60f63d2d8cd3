quality: {weights: {fc: 0.3, com: 0.3, r: 0.3, v: 0.3}}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
