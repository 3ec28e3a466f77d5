# expect: 2:1: missing key 'phases'
session: x
