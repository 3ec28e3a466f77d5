# expect: 5:5: unknown key 'cyle_s': did you mean 'cycle_s'?
session: x
phases:
  - cycles: 1
    cyle_s: 2
