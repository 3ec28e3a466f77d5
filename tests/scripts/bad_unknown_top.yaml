# expect: 3:1: unknown key 'sesion'
session: x
sesion: y
phases:
  - {cycles: 1, cycle_s: 2}
