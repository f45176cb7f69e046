# Smoke suite: one small room, one closed and one open window, one station at
# a coarse scanner step; the whole simulate → run → score chain in well under a minute.
schema: thermo-suite/1
name: smoke
role: other
rooms:
  - ../rooms/smoke_two_windows.yaml
