schema: thermo-sweep/1
name: [a
