// Committed robust labeling model (core/label_model.h), written by `thermo fit`.
// thermo fit scenarios/suites/train.yaml scenarios/suites/regression.yaml (seed 0, 1024 Sobol' points per window): 116 training windows (closed 38, open 36, damaged 42), train log loss 0.976 -> 0.841, held-out accuracy 0.640 log loss 0.835 on 222 windows
// Order per label: var_mean, var_width, ratio_mean, ratio_width (closed, open,
// damaged); then Δ, v0, r0, ν. Hexadecimal doubles round-trip exactly.
thermo::core::LogStatModel{
    {{
        thermo::core::LogStatParams{-0x1.e80a7add34562p-1, 0x1.3d219265fbc45p+0, -0x1.a2cfbc80873a8p-2, 0x1.1ceed6fd678d8p-2},  // closed
        thermo::core::LogStatParams{0x1.e94b4121b7a56p-1, 0x1.160dc36b49645p+1, -0x1.235392c6aa713p+0, 0x1.657dcafc6c533p-3},  // open
        thermo::core::LogStatParams{0x1.cfdeb27775fd2p-3, 0x1.a85582a5f2b67p-1, -0x1.04fd71367a64fp-1, 0x1.c14c813e518cp-3},  // damaged
    }},
    0x1.2ab40643c522ep+3,
    0x1.a36e2eb1c432dp-14,
    0x1.47ae147ae147bp-7,
    0x1p+1,
    "thermo fit scenarios/suites/train.yaml scenarios/suites/regression.yaml (seed 0, 1024 Sobol' points per window): 116 training windows (closed 38, open 36, damaged 42), train log loss 0.976 -> 0.841, held-out accuracy 0.640 log loss 0.835 on 222 windows"}
