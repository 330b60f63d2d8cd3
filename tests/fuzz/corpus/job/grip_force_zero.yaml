gripper: {force: 0}
parts:
  - {name: box, file: parts/box.stl, mass: 120}
