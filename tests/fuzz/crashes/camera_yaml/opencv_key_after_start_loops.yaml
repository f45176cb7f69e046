%YAML:1.
---s:5
wid-
w