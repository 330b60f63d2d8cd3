grasp_space: {theta: {from: 0, to: 1, step: 0}}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
