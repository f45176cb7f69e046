# One small room (a closed and an open window, one station) at a coarse 0.4°
# scanner step: the suite output behind the report tests (report_page_test and
# the headless-Chromium check), seconds to run.
schema: thermo-suite/1
name: report
role: other
rooms:
  - ../../../scenarios/rooms/smoke_two_windows.yaml
scanner: {step_deg: 0.4}
