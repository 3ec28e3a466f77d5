# expect: 3:9: phases: expected 1 to 10000 items, got 0
session: x
phases: []
