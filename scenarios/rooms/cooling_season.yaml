# Cooling season: outdoor 32 °C, indoor 22 °C, so windows are the warm tail.
schema: thermo-scenario/1
name: cooling_season
seed: 21
room: {size: [5.5, 4.0, 2.8]}
climate: {indoor_c: 22.0, outdoor_c: 32.0}
windows:
  - {id: w1, wall: south, offset: 1.0, sill: 0.9, size: [1.4, 1.3], state: closed}
  - {id: w2, wall: south, offset: 3.2, sill: 0.9, size: [1.4, 1.3], state: open, opening: 0.9}
stations:
  - {position: [2.7, 2.2, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
