finger: {d_f: {from: 1, to: 1000000, step: 1}}
parts: [{name: a, file: a.stl, mass: 1}]
