grasp_space: {y_o: {from: 3, to: -3, step: 1}}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
