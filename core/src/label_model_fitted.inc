// Committed robust labeling model (core/label_model.h), written by `thermo fit`.
// thermo fit scenarios/suites/train.yaml scenarios/suites/regression.yaml (seed 0, 1024 Sobol' points per window): 139 training windows (closed 48, open 45, damaged 46), train log loss 0.630 -> 0.331, held-out accuracy 0.882 log loss 0.305 on 228 windows
// Order per label: var_mean, var_width, ratio_mean, ratio_width (closed, open,
// damaged); then Δ, v0, r0, ν. Hexadecimal doubles round-trip exactly.
thermo::core::LogStatModel{
    {{
        thermo::core::LogStatParams{-0x1.e8afcbbf61ddep-1, 0x1.3551b30ec7a9p+0, -0x1.62f484ad47a39p-2, 0x1.4f315c87c2b7dp-4},  // closed
        thermo::core::LogStatParams{0x1.2f53c41c1ebc9p+0, 0x1.4ce72cc4d9f22p+0, -0x1.1142fcbf49773p+0, 0x1.fbe2f96e4e6c7p-3},  // open
        thermo::core::LogStatParams{0x1.cfce4d9ada99dp-1, 0x1.caab260bb36cdp-1, -0x1.1708afe3b0ee2p-1, 0x1.8d9561988fea4p-3},  // damaged
    }},
    0x1.bd8b0bc20468fp+1,
    0x1.a36e2eb1c432dp-14,
    0x1.47ae147ae147bp-7,
    0x1p+1,
    "thermo fit scenarios/suites/train.yaml scenarios/suites/regression.yaml (seed 0, 1024 Sobol' points per window): 139 training windows (closed 48, open 45, damaged 46), train log loss 0.630 -> 0.331, held-out accuracy 0.882 log loss 0.305 on 228 windows",
    true,
    {{
        {{thermo::core::ContextParams{0x1.cdb434ad514b9p-1, 0x1.e964a869680bbp-2}, thermo::core::ContextParams{-0x1.0274ae553b368p-6, 0x1.b6ab72dffa865p-3}, thermo::core::ContextParams{0x1.a0c032c22c395p-2, 0x1.1f0e4415432d8p-3}, thermo::core::ContextParams{0x1.78cd4aef2cdafp-4, 0x1.0de5085aad90bp-1}, thermo::core::ContextParams{-0x1.68beac5dd287dp-7, 0x1.cc0808a61ef8bp-1}, thermo::core::ContextParams{-0x1.adcc810433dbcp-10, 0x1.a92867299ce76p-3}, thermo::core::ContextParams{-0x1.6f91ae8226595p+1, 0x1.737b07a640c01p-2}}},  // closed: coldness, below_cooling, vertical_tilt, edge_contrast, fill, cold_tail, fine_roughness
        {{thermo::core::ContextParams{0x1.671a658ff1b6dp+0, 0x1.452d1cfedbe5p-1}, thermo::core::ContextParams{0x1.bc87c4f18ddfap-3, 0x1.25fa6ec4628fdp+0}, thermo::core::ContextParams{-0x1.ca65443463b0cp-1, 0x1.6b798ba464bb1p-2}, thermo::core::ContextParams{0x1.da183126b0a8ap-8, 0x1.c4b13a179f907p-2}, thermo::core::ContextParams{-0x1.904eca0463c1p-1, 0x1.c30cb9f537a94p-1}, thermo::core::ContextParams{0x1.365ca13280b39p-2, 0x1.2f6d645f41eefp-2}, thermo::core::ContextParams{-0x1.8b2b779c581d6p+1, 0x1.1976363794de5p-2}}},  // open: coldness, below_cooling, vertical_tilt, edge_contrast, fill, cold_tail, fine_roughness
        {{thermo::core::ContextParams{0x1.d4060792e80c1p-1, 0x1.4055499b7d2bdp-1}, thermo::core::ContextParams{-0x1.2dd304f956c8dp-2, 0x1.1176d7a15f968p+0}, thermo::core::ContextParams{0x1.4b5c3a2bb5941p-2, 0x1.2e208c0dc819ap-3}, thermo::core::ContextParams{0x1.427a00d77375dp-1, 0x1.aa34f72b43cbep-1}, thermo::core::ContextParams{0x1.56960f60f00b5p-2, 0x1.18700ea01a6b3p+0}, thermo::core::ContextParams{0x1.1b6727894cc6cp+0, 0x1.54f3b2d57406ap-1}, thermo::core::ContextParams{-0x1.9a5ce2f6fffaep+0, 0x1.1c27da7d1f38dp-2}}},  // damaged: coldness, below_cooling, vertical_tilt, edge_contrast, fill, cold_tail, fine_roughness
    }},
    100u}
