# (scile
"css) 2.", 3.0