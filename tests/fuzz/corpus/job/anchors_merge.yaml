defaults: &part {mass: 100, friction: 0.6}
parts:
  - {<<: *part, name: a, file: a.stl}
