// The scanner's per-row sweeps (scanner_kernels.h): the row sweep of pass 2
// (range limits, range and reflectance noise, keep and slow flags) and the
// point output. The baseline build is plain C++ at the translation unit's
// baseline (x86-64, SSE2); the AVX2 build is written with intrinsics inside
// functions marked target("avx2,no-fma"), 8 rows a lane each: the triangle
// fields are broadcast when the 8 beams met one triangle and gathered
// otherwise, SplitMix64's 64-bit multiplies are done as three 32×32→64
// multiplies (exact mod 2⁶⁴), and every float result comes from the same
// IEEE operations in the same order as the scalar code (FMA stays off, so no
// a·b + c is contracted; min/max operands are ordered as std::min and
// std::clamp order theirs; there is no reduction), so the two builds give
// the same bits. The build is picked once per process by the CPU's features
// (never by -march: the binary runs on any x86-64).
#include "scanner_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__GNUC__) && defined(__x86_64__)
#define THERMO_SCANNER_HAVE_AVX2_BUILD 1
#include <immintrin.h>
#endif

namespace thermo::sim::internal {
namespace {

constexpr std::uint32_t kMissPrim = 0xFFFFFFFFu;
constexpr std::uint64_t kNoisePurpose = 4;  // kDrawNoise of scanner.cpp

// Pass 2 of the scanner for rows [begin, end) of a column: the same
// expressions, in the same order, as the scalar sweep it replaced, so every
// value keeps its bits.
__attribute__((always_inline)) inline void SweepRows(const SweepIo& io, std::uint32_t begin,
                                                     std::uint32_t end) {
  const InverseNormalTable::Segment* const segments = io.normal_segments;
  constexpr int kPlaceBits = 32 - InverseNormalTable::kBits;
  for (std::uint32_t r = begin; r < end; ++r) {
    const std::uint32_t prim = io.prim[r];
    const bool hit = prim != kMissPrim;
    const std::uint32_t i = std::min(prim, io.miss_index);
    const float ce = io.cos_elevation[r], se = io.sin_elevation[r];
    const float cos_theta = std::min(1.0f, std::abs(io.normal_x[i] * (ce * io.ux + se * io.zx) +
                                                    io.normal_y[i] * (ce * io.uy + se * io.zy) +
                                                    io.normal_z[i] * (ce * io.uz + se * io.zz)));
    const float t_r = io.t[r];
    // range > max_range·sqrt(min(1, ρcosθ/ρ_ref)), squared to spare the sqrt.
    const float range2 = t_r * t_r;
    const bool in_range =
        hit & !(range2 > io.max_range2) & !(range2 > io.range2_per_cos[i] * cos_theta);
    const float rho_eff = io.reflectance_of[i] * cos_theta;
    const std::uint64_t bits = CounterBits(io.key, (kNoisePurpose << 32) | r);
    // InverseNormalTable::Normal of the low 32 bits, spelled out.
    const auto low = static_cast<std::uint32_t>(bits);
    const InverseNormalTable::Segment& segment = segments[low >> kPlaceBits];
    const float place = static_cast<float>(low & ((1u << kPlaceBits) - 1u)) *
                        (1.0f / static_cast<float>(1u << kPlaceBits));
    const float normal = segment.node + place * segment.slope;
    const float range_r = t_r + (io.bias_m + io.sigma_m * normal);
    // Reflectance noise uniform on ±√3·σ: the top 32 bits as a signed
    // fraction of 2³¹, in [−1, 1).
    const auto signed_place =
        static_cast<float>(static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32))) *
        0x1.0p-31f;
    io.range[r] = range_r;
    io.cos_theta[r] = cos_theta;
    io.reflectance[r] = std::clamp(rho_eff + io.reflectance_half_width * signed_place, 0.0f, 1.0f);
    io.surface[r] = io.surface_of[i];
    // Dropouts are possible below dropout_cos; a pane that returned already
    // passed its own cos²θ draw (its dropout_cos is 0).
    const bool slow = in_range & ((cos_theta < io.dropout_cos[i]) | (io.special[r] != 0));
    io.keep[r] = static_cast<std::uint8_t>(in_range & !slow & (range_r >= io.min_range_m));
    io.slow[r] = static_cast<std::uint8_t>(slow);
  }
}

// The baseline build.
void SweepColumnBaseline(const SweepIo& io) { SweepRows(io, 0, io.rows); }

#if defined(THERMO_SCANNER_HAVE_AVX2_BUILD)
// x·m mod 2⁶⁴ per 64-bit lane from three 32×32→64 multiplies (AVX2 has no
// 64-bit multiply): lo·lo + ((hi·m_lo + lo·m_hi) << 32).
__attribute__((target("avx2,no-fma"), always_inline)) inline __m256i Mul64(__m256i x, __m256i m_lo,
                                                                           __m256i m_hi) {
  const __m256i cross =
      _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(x, 32), m_lo), _mm256_mul_epu32(x, m_hi));
  return _mm256_add_epi64(_mm256_mul_epu32(x, m_lo), _mm256_slli_epi64(cross, 32));
}

// SplitMix64's two mixing rounds after its increment (splitmix.h), per lane.
__attribute__((target("avx2,no-fma"), always_inline)) inline __m256i Mix64(__m256i x) {
  const __m256i m1_lo = _mm256_set1_epi64x(0x1CE4E5B9ll), m1_hi = _mm256_set1_epi64x(0xBF58476Dll);
  const __m256i m2_lo = _mm256_set1_epi64x(0x133111EBll), m2_hi = _mm256_set1_epi64x(0x94D049BBll);
  x = Mul64(_mm256_xor_si256(x, _mm256_srli_epi64(x, 30)), m1_lo, m1_hi);
  x = Mul64(_mm256_xor_si256(x, _mm256_srli_epi64(x, 27)), m2_lo, m2_hi);
  return _mm256_xor_si256(x, _mm256_srli_epi64(x, 31));
}

// The AVX2 build: 8 rows at a time by intrinsics, each lane the scalar
// sweep's operations in its order (min/max operands ordered as std::min and
// std::clamp, so NaN and −0 come out alike); the last rows % 8 run scalar.
__attribute__((target("avx2,no-fma"))) void SweepColumnAvx2(const SweepIo& io) {
  constexpr int kPlaceBits = 32 - InverseNormalTable::kBits;
  const std::uint32_t rows8 = io.rows & ~7u;
  const __m256 ux = _mm256_set1_ps(io.ux), uy = _mm256_set1_ps(io.uy), uz = _mm256_set1_ps(io.uz);
  const __m256 zx = _mm256_set1_ps(io.zx), zy = _mm256_set1_ps(io.zy), zz = _mm256_set1_ps(io.zz);
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256 max_range2 = _mm256_set1_ps(io.max_range2);
  const __m256 bias = _mm256_set1_ps(io.bias_m), sigma = _mm256_set1_ps(io.sigma_m);
  const __m256 half_width = _mm256_set1_ps(io.reflectance_half_width);
  const __m256 min_range = _mm256_set1_ps(io.min_range_m);
  const __m256 place_scale = _mm256_set1_ps(1.0f / static_cast<float>(1u << kPlaceBits));
  const __m256 signed_scale = _mm256_set1_ps(0x1.0p-31f);
  const __m256i place_mask = _mm256_set1_epi32((1 << kPlaceBits) - 1);
  const __m256i miss = _mm256_set1_epi32(static_cast<int>(kMissPrim));
  const __m256i miss_index = _mm256_set1_epi32(static_cast<int>(io.miss_index));
  const auto* const segments = reinterpret_cast<const long long*>(io.normal_segments);
  static_assert(sizeof(InverseNormalTable::Segment) == 8, "a segment is one 64-bit gather");
  // The inputs and outputs as locals: the stores below cannot alias them.
  const float* const t_of_row = io.t;
  const std::uint32_t* const prim_of_row = io.prim;
  const std::uint8_t* const special_of_row = io.special;
  const float* const cos_elevation = io.cos_elevation;
  const float* const sin_elevation = io.sin_elevation;
  const float* const normal_x = io.normal_x;
  const float* const normal_y = io.normal_y;
  const float* const normal_z = io.normal_z;
  const float* const range2_per_cos_of = io.range2_per_cos;
  const float* const reflectance_of = io.reflectance_of;
  const float* const dropout_cos_of = io.dropout_cos;
  const int* const surface_of = reinterpret_cast<const int*>(io.surface_of);
  float* const range_out = io.range;
  float* const cos_theta_out = io.cos_theta;
  float* const reflectance_out = io.reflectance;
  std::uint32_t* const surface_out = io.surface;
  std::uint8_t* const keep_out = io.keep;
  std::uint8_t* const slow_out = io.slow;
  // SplitMix64 input of row r: key + (4·2³² + r)·γ + γ, kept as a running
  // sum per lane (exact mod 2⁶⁴, so the same bits as CounterBits).
  constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ull;
  const std::uint64_t base = io.key + (kNoisePurpose << 32) * kGamma + kGamma;
  __m256i x_lo = _mm256_setr_epi64x(
      static_cast<long long>(base), static_cast<long long>(base + kGamma),
      static_cast<long long>(base + 2 * kGamma), static_cast<long long>(base + 3 * kGamma));
  __m256i x_hi = _mm256_add_epi64(x_lo, _mm256_set1_epi64x(static_cast<long long>(4 * kGamma)));
  const __m256i step = _mm256_set1_epi64x(static_cast<long long>(8 * kGamma));
  for (std::uint32_t r = 0; r < rows8; r += 8) {
    const __m256i prim = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(prim_of_row + r));
    const __m256 hit = _mm256_castsi256_ps(
        _mm256_xor_si256(_mm256_cmpeq_epi32(prim, miss), _mm256_set1_epi32(-1)));
    const __m256i i = _mm256_min_epu32(prim, miss_index);
    // The triangle fields: broadcast when the 8 beams met one triangle (most
    // blocks: the mirror sweeps a surface), otherwise gathered.
    __m256 nx, ny, nz, range2_per_cos, reflectance_i, dropout_cos;
    __m256i surface;
    const std::uint32_t i0 = std::min(prim_of_row[r], io.miss_index);
    if (_mm256_movemask_epi8(_mm256_cmpeq_epi32(i, _mm256_set1_epi32(static_cast<int>(i0)))) ==
        -1) {
      nx = _mm256_set1_ps(normal_x[i0]);
      ny = _mm256_set1_ps(normal_y[i0]);
      nz = _mm256_set1_ps(normal_z[i0]);
      range2_per_cos = _mm256_set1_ps(range2_per_cos_of[i0]);
      reflectance_i = _mm256_set1_ps(reflectance_of[i0]);
      dropout_cos = _mm256_set1_ps(dropout_cos_of[i0]);
      surface = _mm256_set1_epi32(surface_of[i0]);
    } else {
      nx = _mm256_i32gather_ps(normal_x, i, 4);
      ny = _mm256_i32gather_ps(normal_y, i, 4);
      nz = _mm256_i32gather_ps(normal_z, i, 4);
      range2_per_cos = _mm256_i32gather_ps(range2_per_cos_of, i, 4);
      reflectance_i = _mm256_i32gather_ps(reflectance_of, i, 4);
      dropout_cos = _mm256_i32gather_ps(dropout_cos_of, i, 4);
      surface = _mm256_i32gather_epi32(surface_of, i, 4);
    }
    const __m256 ce = _mm256_loadu_ps(cos_elevation + r);
    const __m256 se = _mm256_loadu_ps(sin_elevation + r);
    const __m256 dx = _mm256_add_ps(_mm256_mul_ps(ce, ux), _mm256_mul_ps(se, zx));
    const __m256 dy = _mm256_add_ps(_mm256_mul_ps(ce, uy), _mm256_mul_ps(se, zy));
    const __m256 dz = _mm256_add_ps(_mm256_mul_ps(ce, uz), _mm256_mul_ps(se, zz));
    const __m256 dot = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(nx, dx), _mm256_mul_ps(ny, dy)),
                                     _mm256_mul_ps(nz, dz));
    // std::min(1, |dot|) = |dot| < 1 ? |dot| : 1, which is min_ps(|dot|, 1).
    const __m256 cos_theta = _mm256_min_ps(_mm256_andnot_ps(sign, dot), one);
    const __m256 t = _mm256_loadu_ps(t_of_row + r);
    const __m256 range2 = _mm256_mul_ps(t, t);
    const __m256 in_range =
        _mm256_and_ps(_mm256_and_ps(hit, _mm256_cmp_ps(range2, max_range2, _CMP_NGT_UQ)),
                      _mm256_cmp_ps(range2, _mm256_mul_ps(range2_per_cos, cos_theta), _CMP_NGT_UQ));
    const __m256 rho_eff = _mm256_mul_ps(reflectance_i, cos_theta);
    // Draws of rows r..r+3 and r+4..r+7, then their low and high halves in row order.
    const __m256i bits_lo = Mix64(x_lo), bits_hi = Mix64(x_hi);
    x_lo = _mm256_add_epi64(x_lo, step);
    x_hi = _mm256_add_epi64(x_hi, step);
    const __m256 a = _mm256_castsi256_ps(bits_lo), b = _mm256_castsi256_ps(bits_hi);
    const __m256i low = _mm256_permute4x64_epi64(
        _mm256_castps_si256(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0))),
        _MM_SHUFFLE(3, 1, 2, 0));
    const __m256i high = _mm256_permute4x64_epi64(
        _mm256_castps_si256(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1))),
        _MM_SHUFFLE(3, 1, 2, 0));
    // (node, slope) pairs as 64-bit gathers of 4, then split into nodes and slopes.
    const __m256i segment = _mm256_srli_epi32(low, kPlaceBits);
    const __m256 pairs_lo =
        _mm256_castsi256_ps(_mm256_i32gather_epi64(segments, _mm256_castsi256_si128(segment), 8));
    const __m256 pairs_hi = _mm256_castsi256_ps(
        _mm256_i32gather_epi64(segments, _mm256_extracti128_si256(segment, 1), 8));
    const __m256 node = _mm256_castpd_ps(_mm256_permute4x64_pd(
        _mm256_castps_pd(_mm256_shuffle_ps(pairs_lo, pairs_hi, _MM_SHUFFLE(2, 0, 2, 0))),
        _MM_SHUFFLE(3, 1, 2, 0)));
    const __m256 slope = _mm256_castpd_ps(_mm256_permute4x64_pd(
        _mm256_castps_pd(_mm256_shuffle_ps(pairs_lo, pairs_hi, _MM_SHUFFLE(3, 1, 3, 1))),
        _MM_SHUFFLE(3, 1, 2, 0)));
    const __m256 place =
        _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(low, place_mask)), place_scale);
    const __m256 normal = _mm256_add_ps(node, _mm256_mul_ps(place, slope));
    const __m256 range = _mm256_add_ps(t, _mm256_add_ps(bias, _mm256_mul_ps(sigma, normal)));
    const __m256 signed_place = _mm256_mul_ps(_mm256_cvtepi32_ps(high), signed_scale);
    // std::clamp(v, 0, 1) = v < 0 ? 0 : (1 < v ? 1 : v) = min_ps(1, max_ps(0, v)).
    const __m256 reflectance = _mm256_min_ps(
        one, _mm256_max_ps(zero, _mm256_add_ps(rho_eff, _mm256_mul_ps(half_width, signed_place))));
    _mm256_storeu_ps(range_out + r, range);
    _mm256_storeu_ps(cos_theta_out + r, cos_theta);
    _mm256_storeu_ps(reflectance_out + r, reflectance);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(surface_out + r), surface);
    std::uint64_t special_bytes;
    std::memcpy(&special_bytes, special_of_row + r, sizeof(special_bytes));
    const __m256 special = _mm256_castsi256_ps(_mm256_xor_si256(
        _mm256_cmpeq_epi32(
            _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(special_bytes))),
            _mm256_setzero_si256()),
        _mm256_set1_epi32(-1)));
    const __m256 slow = _mm256_and_ps(
        in_range, _mm256_or_ps(_mm256_cmp_ps(cos_theta, dropout_cos, _CMP_LT_OQ), special));
    const __m256 keep = _mm256_andnot_ps(
        slow, _mm256_and_ps(in_range, _mm256_cmp_ps(range, min_range, _CMP_GE_OQ)));
    // The two masks as 0/1 bytes: pack to 16 and 8 bits (per 128-bit half:
    // keep rows 0-3 | slow rows 0-3, then rows 4-7), gather the dwords in
    // row order and keep bit 0.
    const __m256i packed16 =
        _mm256_packs_epi32(_mm256_castps_si256(keep), _mm256_castps_si256(slow));
    const __m256i packed8 =
        _mm256_and_si256(_mm256_packs_epi16(packed16, packed16), _mm256_set1_epi8(1));
    const __m128i flags = _mm256_castsi256_si128(
        _mm256_permutevar8x32_epi32(packed8, _mm256_setr_epi32(0, 4, 1, 5, 0, 0, 0, 0)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(keep_out + r), flags);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(slow_out + r), _mm_unpackhi_epi64(flags, flags));
  }
  SweepRows(io, rows8, io.rows);
}

// Stores one ScanPoint as two 16-byte non-temporal halves.
__attribute__((target("avx2,no-fma"), always_inline)) inline void StreamPoint(float* out,
                                                                              __m128 xyzr,
                                                                              __m128 rest) {
  _mm_stream_ps(out, xyzr);
  _mm_stream_ps(out + 4, rest);
}

// The AVX2 output: 8 rows' fields as 8 vectors, transposed by unpacks and
// shuffles into the 8 points' two halves, each multiply the scalar loop's.
__attribute__((target("avx2,no-fma"))) std::uint32_t StreamPointsAvx2(const PointsIo& io) {
  const std::uint32_t rows = io.rows;
  const std::uint32_t rows8 = rows & ~7u;
  const float* const range_of = io.range;
  const float* const reflectance_of = io.reflectance;
  const std::uint32_t* const surface_of = io.surface;
  const std::uint8_t* const keep = io.keep;
  const float* const cos_elevation = io.cos_elevation;
  const float* const sin_elevation = io.sin_elevation;
  float* const out = io.out;
  const float cos_a_s = io.cos_a, sin_a_s = io.sin_a;
  const __m256 cos_a = _mm256_set1_ps(cos_a_s), sin_a = _mm256_set1_ps(sin_a_s);
  const __m256 col = _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(io.col)));
  __m256i row = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i eight = _mm256_set1_epi32(8);
  std::uint32_t count = 0;
  for (std::uint32_t r = 0; r < rows8; r += 8) {
    const __m256 range = _mm256_loadu_ps(range_of + r);
    const __m256 ce = _mm256_loadu_ps(cos_elevation + r);
    const __m256 x = _mm256_mul_ps(range, _mm256_mul_ps(ce, cos_a));
    const __m256 y = _mm256_mul_ps(range, _mm256_mul_ps(ce, sin_a));
    const __m256 z = _mm256_mul_ps(range, _mm256_loadu_ps(sin_elevation + r));
    const __m256 reflectance = _mm256_loadu_ps(reflectance_of + r);
    const __m256 surface =
        _mm256_castsi256_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(surface_of + r)));
    const __m256 rows_f = _mm256_castsi256_ps(row);
    row = _mm256_add_epi32(row, eight);
    // (x, y, z, range) of rows k and k + 4 in the two lanes of first[k].
    const __m256 xy_lo = _mm256_unpacklo_ps(x, y), xy_hi = _mm256_unpackhi_ps(x, y);
    const __m256 zr_lo = _mm256_unpacklo_ps(z, range), zr_hi = _mm256_unpackhi_ps(z, range);
    const __m256 first[4] = {_mm256_shuffle_ps(xy_lo, zr_lo, _MM_SHUFFLE(1, 0, 1, 0)),
                             _mm256_shuffle_ps(xy_lo, zr_lo, _MM_SHUFFLE(3, 2, 3, 2)),
                             _mm256_shuffle_ps(xy_hi, zr_hi, _MM_SHUFFLE(1, 0, 1, 0)),
                             _mm256_shuffle_ps(xy_hi, zr_hi, _MM_SHUFFLE(3, 2, 3, 2))};
    // (reflectance, row, col, surface) likewise.
    const __m256 rr_lo = _mm256_unpacklo_ps(reflectance, rows_f);
    const __m256 rr_hi = _mm256_unpackhi_ps(reflectance, rows_f);
    const __m256 cs_lo = _mm256_unpacklo_ps(col, surface), cs_hi = _mm256_unpackhi_ps(col, surface);
    const __m256 second[4] = {_mm256_shuffle_ps(rr_lo, cs_lo, _MM_SHUFFLE(1, 0, 1, 0)),
                              _mm256_shuffle_ps(rr_lo, cs_lo, _MM_SHUFFLE(3, 2, 3, 2)),
                              _mm256_shuffle_ps(rr_hi, cs_hi, _MM_SHUFFLE(1, 0, 1, 0)),
                              _mm256_shuffle_ps(rr_hi, cs_hi, _MM_SHUFFLE(3, 2, 3, 2))};
    for (int k = 0; k < 4; ++k) {
      StreamPoint(out + 8 * count, _mm256_castps256_ps128(first[k]),
                  _mm256_castps256_ps128(second[k]));
      count += keep[r + k];
    }
    for (int k = 0; k < 4; ++k) {
      StreamPoint(out + 8 * count, _mm256_extractf128_ps(first[k], 1),
                  _mm256_extractf128_ps(second[k], 1));
      count += keep[r + 4 + k];
    }
  }
  // The last rows % 8, one at a time, by the same products.
  for (std::uint32_t r = rows8; r < rows; ++r) {
    const float ce = cos_elevation[r];
    const __m128 xyzr = _mm_mul_ps(_mm_set1_ps(range_of[r]),
                                   _mm_set_ps(1.0f, sin_elevation[r], ce * sin_a_s, ce * cos_a_s));
    const __m128 rest = _mm_castsi128_ps(_mm_setr_epi32(
        _mm_cvtsi128_si32(_mm_castps_si128(_mm_set_ss(reflectance_of[r]))), static_cast<int>(r),
        static_cast<int>(io.col), static_cast<int>(surface_of[r])));
    StreamPoint(out + 8 * count, xyzr, rest);
    count += keep[r];
  }
  return count;
}
#endif

}  // namespace

bool CpuHasAvx2() {
#if defined(THERMO_SCANNER_HAVE_AVX2_BUILD)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}

const Kernels& KernelsFor(bool allow_avx2) {
  static const Kernels kBaseline{&SweepColumnBaseline, nullptr, false};
#if defined(THERMO_SCANNER_HAVE_AVX2_BUILD)
  static const Kernels kAvx2{&SweepColumnAvx2, &StreamPointsAvx2, true};
  static const bool has_avx2 = CpuHasAvx2();
  if (allow_avx2 && has_avx2) return kAvx2;
#else
  (void)allow_avx2;
#endif
  return kBaseline;
}

}  // namespace thermo::sim::internal
