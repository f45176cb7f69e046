%YAML:1.0
 s:4
d) -
