# ΔT = 25 K (deep winter): strong contrast, old double glazing.
schema: thermo-scenario/1
name: high_dt_25k
seed: 20
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 22.0, outdoor_c: -3.0}
windows:
  - {id: w1, wall: south, offset: 1.8, sill: 0.9, size: [1.4, 1.3], state: closed, glazing_u: 2.8}
  - id: w2
    wall: west
    offset: 1.2
    sill: 0.9
    size: [1.2, 1.3]
    state: damaged
    glazing_u: 2.8
    leak: {severity: 0.5, edges: [top, bottom]}
stations:
  - {position: [2.5, 2.0, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
