# expect: 2:1: empty document
