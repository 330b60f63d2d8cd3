finger:
  d_f: &spacings [5, 9]
parts:
  - name: a
    file: a.stl
    mass: 10
    rotate_deg: [0, 0, 0]
  - name: b
    file: "b with spaces.obj"
    mass: !!float 20
    units: in
    up: x
