# Shifted suite (cross-family, reporting only): 60 generated rooms from the
# distribution of the test suite (generator defaults, scanner step
# 0.25–0.3°) whose thermal field comes from the flow family
# (docs/physics-families.md: crack-flow leak bands, line plumes, ISO 10077
# spacer edge and cavity gradient) instead of the fingers family every
# train, dev and test room uses. A labeler fitted on fingers rooms and scored
# here measures the gap between two physically motivated formulations of the
# same effects. Nothing is fitted, selected or tuned on it. Its seed is fixed
# once and never changed.
schema: thermo-suite/1
name: shifted_flow
role: shifted
generate:
  count: 60
  seed: 737373
  ranges:
    scanner_step_deg: [0.25, 0.3]
    model_family_mix: {flow: 1}
