grasp_space: {depth: .nan}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
