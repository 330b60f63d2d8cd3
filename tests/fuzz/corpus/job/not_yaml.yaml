parts: [ {name: a, file: b
