# A 55 °C radiator right below a closed window: the hot tail next to the cold one.
schema: thermo-scenario/1
name: heater_under_window
seed: 9
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 1.8, sill: 0.95, size: [1.4, 1.3], state: closed}
objects:
  - {kind: heater, wall: south, offset: 1.9, sill: 0.15, size: [1.2, 0.6], temp_c: 55}
stations:
  - {position: [2.5, 2.2, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
