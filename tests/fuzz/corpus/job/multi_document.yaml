parts:
  - {name: box, file: parts/box.stl, mass: 120}
---
parts:
  - {name: box, file: parts/box.stl, mass: 120}
