# A gait curve from a CSV file, relative to this script's directory.
session: csv gait
gait: knee_sine.csv
phases:
  - cycles: 3
    cycle_s: 2
