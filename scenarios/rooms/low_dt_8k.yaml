# ΔT = 8 K, below the EN 13187 minimum of 10 K: a hard case for thresholding.
schema: thermo-scenario/1
name: low_dt_8k
seed: 19
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 20.0, outdoor_c: 12.0}
windows:
  - {id: w1, wall: south, offset: 1.8, sill: 0.9, size: [1.4, 1.3], state: closed}
  - {id: w2, wall: west, offset: 1.2, sill: 0.9, size: [1.2, 1.3], state: open, opening: 0.8}
stations:
  - {position: [2.5, 2.0, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
