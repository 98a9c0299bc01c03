#include "core/kernel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define MCV_X86 1
#endif

namespace mcv {

// ---------------------------------------------------------------------------
// The exact reference.

ExactProjector::ExactProjector(const View& view) : camera_(&view.camera) {
  const Camera& cam = view.camera;
  distorted_ = cam.HasDistortion();
  const cv::Matx33d KR = cam.K * cam.R;
  const cv::Vec3d Kt = cam.K * cam.t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) P_[r][c] = KR(r, c);
    P_[r][3] = Kt[r];
  }
  mask_ = view.mask.ptr<uint8_t>();
  step_ = view.mask.step[0];
  cols_ = view.mask.cols;
  rows_ = view.mask.rows;
}

bool ExactProjector::Project(const cv::Vec3d& x, double* u, double* v) const {
  if (!distorted_) {
    const double w = P_[2][0] * x[0] + P_[2][1] * x[1] + P_[2][2] * x[2] + P_[2][3];
    if (w <= 0) return false;
    *u = (P_[0][0] * x[0] + P_[0][1] * x[1] + P_[0][2] * x[2] + P_[0][3]) / w;
    *v = (P_[1][0] * x[0] + P_[1][1] * x[1] + P_[1][2] * x[2] + P_[1][3]) / w;
    return true;
  }
  cv::Point2d px;
  if (!camera_->ImgFromWorld(x, &px)) return false;
  *u = px.x;
  *v = px.y;
  return true;
}

bool ExactProjector::Inside(const cv::Vec3d& x) const {
  double u, v;
  if (!Project(x, &u, &v)) return false;
  const double col = std::floor(u + 0.5), row = std::floor(v + 0.5);
  if (!(col >= 0 && row >= 0 && col < cols_ && row < rows_)) return false;
  return mask_[static_cast<size_t>(row) * step_ + static_cast<size_t>(col)] != 0;
}

// ---------------------------------------------------------------------------
// Kernel state.

namespace {

constexpr size_t kBlock = 1024;  // points per block (a multiple of 16: whole SIMD passes)

}  // namespace

struct HitKernel::ViewState {
  int index = 0;             // position in Prepare's views
  ExactProjector exact;
  bool fast = false;         // float path (pinhole, box in front, small error)
  bool inner = false;        // the box's window lies inside the image (not clipped)
  // Window pixel coordinates (q_u, q_v) = (A0 . p, A1 . p) / (A2 . p) for
  // p = (u - 0.5, 1), u the unit-box coordinates; pixel (floor q_u, floor q_v)
  // of the window is image pixel (wx0 + floor q_u, wy0 + floor q_v).
  float a[3][4] = {};
  float den_min = 0;         // a point with A2 . p below this is tested exactly
  float guard = 0;           // px: closer to a pixel edge than this: tested exactly
  int wx0 = 0, wy0 = 0, ww = 0, wh = 0;
  int row_bits = 0;          // bits per window row (a multiple of 32)
  std::vector<uint32_t> bits;  // window mask, 1 bit per pixel, capacity kept
  double reject = 0;         // estimated fraction of the box's points it rejects
};

struct HitKernel::Worker {
  std::unique_ptr<Sampler> sampler[2];
  std::unique_ptr<FastRandom> fast_random;
  std::vector<double> u = std::vector<double>(3 * kBlock);  // interleaved, for copies
  // The block's points in unit-box coordinates, one array per coordinate.
  std::vector<double> ux = std::vector<double>(kBlock), uy = std::vector<double>(kBlock),
                      uz = std::vector<double>(kBlock);
  std::vector<float> x = std::vector<float>(kBlock), y = std::vector<float>(kBlock),
                     z = std::vector<float>(kBlock);
  std::vector<uint32_t> id = std::vector<uint32_t>(kBlock),
                        flags = std::vector<uint32_t>(kBlock);
  KernelStats stats;
};

namespace {

// std::mt19937_64's sequence through std::uniform_real_distribution<double>
// (libstdc++: generate_canonical = double(x) / 2^64, clamped below 1), a
// whole state of 312 outputs at a time: what RandomSampler draws, without a
// virtual call, a distribution object and a branch per coordinate.
class FastMt64 {
 public:
  static constexpr int kN = 312, kM = 156;
  void Seed(uint64_t s) {
    mt_[0] = s;
    for (int i = 1; i < kN; ++i) mt_[i] = 6364136223846793005ull * (mt_[i - 1] ^ (mt_[i - 1] >> 62)) + i;
    next_ = kN;
  }
  // The next n values in [0, 1).
  void Fill(double* out, size_t n);
  // The twist's instruction set (the kernel's path: scalar, AVX2, AVX-512).
  KernelIsa isa = KernelIsa::kScalar;

 private:
  void Twist();
  uint64_t mt_[kN];
  double ready_[kN];
  int next_ = kN;
};

#if MCV_X86 && defined(__GNUC__)
// The same twist, tempering and conversion, four 64-bit lanes at a time.
// The conversion splits z into 32-bit halves, each exact as a double
// (2^52 + half, minus 2^52), and adds hi * 2^32 + lo with one rounding: the
// correctly rounded double(z) that the scalar conversion gives.
__attribute__((target("avx2"))) void TwistAvx2(uint64_t* mt, double* ready) {
  constexpr int kN = FastMt64::kN, kM = FastMt64::kM;
  const __m256i upper = _mm256_set1_epi64x(static_cast<long long>(0xFFFFFFFF80000000ull));
  const __m256i lower = _mm256_set1_epi64x(0x7FFFFFFFll);
  const __m256i matrix = _mm256_set1_epi64x(static_cast<long long>(0xB5026F5AA96619E9ull));
  const __m256i one = _mm256_set1_epi64x(1), zero = _mm256_setzero_si256();
  // mt[i..i+3] from mt[i..i+4] and mt[j..j+3] (a macro: a lambda would not
  // inherit the target attribute).
#define MCV_TWIST_STEP(i, j)                                                                    \
  do {                                                                                          \
    const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(mt + (i)));           \
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(mt + (i) + 1));       \
    const __m256i c = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(mt + (j)));           \
    const __m256i y = _mm256_or_si256(_mm256_and_si256(a, upper), _mm256_and_si256(b, lower));  \
    const __m256i odd = _mm256_sub_epi64(zero, _mm256_and_si256(y, one));                       \
    const __m256i r = _mm256_xor_si256(_mm256_xor_si256(c, _mm256_srli_epi64(y, 1)),            \
                                       _mm256_and_si256(odd, matrix));                          \
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(mt + (i)), r);                              \
  } while (0)
  int i = 0;
  for (; i < kN - kM; i += 4) MCV_TWIST_STEP(i, i + kM);           // 156 = 39 x 4
  for (; i + 4 <= kN - 1; i += 4) MCV_TWIST_STEP(i, i + kM - kN);  // 156 .. 307
#undef MCV_TWIST_STEP
  constexpr uint64_t kUpper = 0xFFFFFFFF80000000ull, kLower = 0x7FFFFFFFull;
  constexpr uint64_t kMatrix = 0xB5026F5AA96619E9ull;
  for (; i < kN - 1; ++i) {
    const uint64_t y = (mt[i] & kUpper) | (mt[i + 1] & kLower);
    mt[i] = mt[i + kM - kN] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);
  }
  const uint64_t y = (mt[kN - 1] & kUpper) | (mt[0] & kLower);
  mt[kN - 1] = mt[kM - 1] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);

  const __m256i t1 = _mm256_set1_epi64x(0x5555555555555555ll);
  const __m256i t2 = _mm256_set1_epi64x(0x71D67FFFEDA60000ll);
  const __m256i t3 = _mm256_set1_epi64x(static_cast<long long>(0xFFF7EEE000000000ull));
  const __m256i low32 = _mm256_set1_epi64x(0xFFFFFFFFll);
  const __m256i magic = _mm256_set1_epi64x(0x4330000000000000ll);  // 2^52
  const __m256d two52 = _mm256_set1_pd(0x1p52), two32 = _mm256_set1_pd(0x1p32);
  const __m256d two_m64 = _mm256_set1_pd(0x1p-64), below_one = _mm256_set1_pd(0x1.fffffffffffffp-1);
  for (int k = 0; k < kN; k += 4) {
    __m256i z = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(mt + k));
    z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_srli_epi64(z, 29), t1));
    z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_slli_epi64(z, 17), t2));
    z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_slli_epi64(z, 37), t3));
    z = _mm256_xor_si256(z, _mm256_srli_epi64(z, 43));
    const __m256d hi =
        _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64(z, 32), magic)), two52);
    const __m256d lo =
        _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(z, low32), magic)), two52);
    const __m256d d = _mm256_add_pd(_mm256_mul_pd(hi, two32), lo);
    _mm256_storeu_pd(ready + k, _mm256_min_pd(_mm256_mul_pd(d, two_m64), below_one));
  }
}

bool HasAvx512Dq() {
  static const bool has = KernelHasAvx512() && __builtin_cpu_supports("avx512dq");
  return has;
}

// The same twist and tempering, eight lanes at a time, and the conversion by
// vcvtuqq2pd: the correctly rounded double(z), as the scalar conversion.
// (The pragmas: as for PassAvx512 below.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
__attribute__((target("avx512f,avx512dq,avx2"))) void TwistAvx512(uint64_t* mt, double* ready) {
  constexpr int kN = FastMt64::kN, kM = FastMt64::kM;
  const __m512i upper = _mm512_set1_epi64(static_cast<long long>(0xFFFFFFFF80000000ull));
  const __m512i lower = _mm512_set1_epi64(0x7FFFFFFFll);
  const __m512i matrix = _mm512_set1_epi64(static_cast<long long>(0xB5026F5AA96619E9ull));
  const __m512i one = _mm512_set1_epi64(1);
  // mt[i..i+7] from mt[i..i+8] and mt[j..j+7]: the odd y's get the matrix.
#define MCV_TWIST_STEP8(i, j)                                                                   \
  do {                                                                                          \
    const __m512i a = _mm512_loadu_si512(mt + (i));                                             \
    const __m512i b = _mm512_loadu_si512(mt + (i) + 1);                                         \
    const __m512i c = _mm512_loadu_si512(mt + (j));                                             \
    const __m512i y = _mm512_or_si512(_mm512_and_si512(a, upper), _mm512_and_si512(b, lower));  \
    const __mmask8 odd = _mm512_test_epi64_mask(y, one);                                        \
    const __m512i r0 = _mm512_xor_si512(c, _mm512_srli_epi64(y, 1));                            \
    _mm512_storeu_si512(mt + (i), _mm512_mask_xor_epi64(r0, odd, r0, matrix));                  \
  } while (0)
  constexpr uint64_t kUpper = 0xFFFFFFFF80000000ull, kLower = 0x7FFFFFFFull;
  constexpr uint64_t kMatrix = 0xB5026F5AA96619E9ull;
  int i = 0;
  for (; i + 8 <= kN - kM; i += 8) MCV_TWIST_STEP8(i, i + kM);  // 0 .. 151
  for (; i < kN - kM; ++i) {                                       // 152 .. 155
    const uint64_t y = (mt[i] & kUpper) | (mt[i + 1] & kLower);
    mt[i] = mt[i + kM] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);
  }
  // From 156 on, mt[i - 156 ..] is already new: eight lanes read only those.
  for (; i + 8 <= kN - 1; i += 8) MCV_TWIST_STEP8(i, i + kM - kN);  // 156 .. 307
#undef MCV_TWIST_STEP8
  for (; i < kN - 1; ++i) {
    const uint64_t y = (mt[i] & kUpper) | (mt[i + 1] & kLower);
    mt[i] = mt[i + kM - kN] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);
  }
  const uint64_t y = (mt[kN - 1] & kUpper) | (mt[0] & kLower);
  mt[kN - 1] = mt[kM - 1] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);

  const __m512i t1 = _mm512_set1_epi64(0x5555555555555555ll);
  const __m512i t2 = _mm512_set1_epi64(0x71D67FFFEDA60000ll);
  const __m512i t3 = _mm512_set1_epi64(static_cast<long long>(0xFFF7EEE000000000ull));
  const __m512d two_m64 = _mm512_set1_pd(0x1p-64), below_one = _mm512_set1_pd(0x1.fffffffffffffp-1);
  for (int k = 0; k < kN; k += 8) {  // 312 = 39 x 8
    __m512i z = _mm512_loadu_si512(mt + k);
    z = _mm512_xor_si512(z, _mm512_and_si512(_mm512_srli_epi64(z, 29), t1));
    z = _mm512_xor_si512(z, _mm512_and_si512(_mm512_slli_epi64(z, 17), t2));
    z = _mm512_xor_si512(z, _mm512_and_si512(_mm512_slli_epi64(z, 37), t3));
    z = _mm512_xor_si512(z, _mm512_srli_epi64(z, 43));
    const __m512d d = _mm512_cvtepu64_pd(z);  // round to nearest, as static_cast
    _mm512_storeu_pd(ready + k, _mm512_min_pd(_mm512_mul_pd(d, two_m64), below_one));
  }
}
#pragma GCC diagnostic pop
#endif

void FastMt64::Twist() {
#if MCV_X86 && defined(__GNUC__)
  if (isa == KernelIsa::kAvx512 && HasAvx512Dq()) {
    TwistAvx512(mt_, ready_);
    next_ = 0;
    return;
  }
  if (isa != KernelIsa::kScalar && KernelHasAvx2()) {
    TwistAvx2(mt_, ready_);
    next_ = 0;
    return;
  }
#endif
  constexpr uint64_t kUpper = 0xFFFFFFFF80000000ull, kLower = 0x7FFFFFFFull;
  constexpr uint64_t kMatrix = 0xB5026F5AA96619E9ull;
  int i = 0;
  for (; i < kN - kM; ++i) {
    const uint64_t y = (mt_[i] & kUpper) | (mt_[i + 1] & kLower);
    mt_[i] = mt_[i + kM] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);
  }
  for (; i < kN - 1; ++i) {
    const uint64_t y = (mt_[i] & kUpper) | (mt_[i + 1] & kLower);
    mt_[i] = mt_[i + kM - kN] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);
  }
  const uint64_t y = (mt_[kN - 1] & kUpper) | (mt_[0] & kLower);
  mt_[kN - 1] = mt_[kM - 1] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);
  // Tempering and the conversion to [0, 1).
  constexpr double kBelowOne = 0x1.fffffffffffffp-1;
  for (int k = 0; k < kN; ++k) {
    uint64_t z = mt_[k];
    z ^= (z >> 29) & 0x5555555555555555ull;
    z ^= (z << 17) & 0x71D67FFFEDA60000ull;
    z ^= (z << 37) & 0xFFF7EEE000000000ull;
    z ^= z >> 43;
    const double r = static_cast<double>(z) * 0x1p-64;
    ready_[k] = r >= 1.0 ? kBelowOne : r;
  }
  next_ = 0;
}

void FastMt64::Fill(double* out, size_t n) {
  while (n > 0) {
    if (next_ >= kN) Twist();
    const size_t m = std::min<size_t>(n, static_cast<size_t>(kN - next_));
    std::memcpy(out, ready_ + next_, m * sizeof(double));
    next_ += static_cast<int>(m);
    out += m;
    n -= m;
  }
}

}  // namespace

struct HitKernel::FastRandom {
  FastMt64 mt;
};

bool KernelHasAvx512() {
#if MCV_X86 && defined(__GNUC__)
  static const bool has = KernelHasAvx2() && __builtin_cpu_supports("avx512f");
  return has;
#else
  return false;
#endif
}

bool KernelHasAvx2() {
#if MCV_X86 && defined(__GNUC__)
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

HitKernel::HitKernel() = default;
HitKernel::~HitKernel() = default;

namespace {

// Packs row `r` of a byte mask window into bits (1 = non-zero byte).
void PackRow(const uint8_t* src, int n, uint32_t* dst) {
  int c = 0;
#if MCV_X86
  const __m128i zero = _mm_setzero_si128();
  for (; c + 32 <= n; c += 32) {
    const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + c));
    const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + c + 16));
    const uint32_t zlo = static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(lo, zero)));
    const uint32_t zhi = static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(hi, zero)));
    dst[c >> 5] = ~(zlo | (zhi << 16));
  }
#endif
  for (; c < n; ++c) {
    if (src[c]) dst[c >> 5] |= 1u << (c & 31);
  }
}

// Set bits of n words. The plain build's __builtin_popcount is a library
// call (a third of Prepare's time); with the popcnt instruction, chosen at
// run time, one instruction a word.
uint64_t CountBitsPlain(const uint32_t* w, size_t n) {
  uint64_t set = 0;
  for (size_t k = 0; k < n; ++k) set += static_cast<uint64_t>(__builtin_popcount(w[k]));
  return set;
}

#if MCV_X86 && defined(__GNUC__)
__attribute__((target("popcnt"))) uint64_t CountBitsPopcnt(const uint32_t* w, size_t n) {
  uint64_t set = 0;
  for (size_t k = 0; k < n; ++k) set += static_cast<uint64_t>(__builtin_popcount(w[k]));
  return set;
}
#endif

uint64_t CountBits(const uint32_t* w, size_t n) {
#if MCV_X86 && defined(__GNUC__)
  static const bool has = __builtin_cpu_supports("popcnt");
  if (has) return CountBitsPopcnt(w, n);
#endif
  return CountBitsPlain(w, n);
}

}  // namespace

void HitKernel::Prepare(const std::vector<View>& views, const Box& box,
                        const KernelOptions& options) {
  options_ = options;
  box_ = box;
  isa_ = options.isa;
  // Asked for a path this CPU lacks: the best it has, down to scalar.
  if (isa_ == KernelIsa::kAvx512 && !KernelHasAvx512()) isa_ = KernelIsa::kAuto;
  if (isa_ == KernelIsa::kAvx2 && !KernelHasAvx2()) isa_ = KernelIsa::kAuto;
  if (isa_ == KernelIsa::kAuto)
    isa_ = KernelHasAvx512() ? KernelIsa::kAvx512
                             : KernelHasAvx2() ? KernelIsa::kAvx2 : KernelIsa::kScalar;
  view_count_ = views.size();
  if (views_.size() < views.size()) views_.resize(views.size());
  for (auto& w : workers_) w->stats = KernelStats();

  const double ext[3] = {box.x_u - box.x_l, box.y_u - box.y_l, box.z_u - box.z_l};
  const double mid[3] = {box.x_l + 0.5 * ext[0], box.y_l + 0.5 * ext[1], box.z_l + 0.5 * ext[2]};
  constexpr double kEps = 1.0 / 16777216.0;  // float's unit roundoff, 2^-24

  for (size_t i = 0; i < views.size(); ++i) {
    ViewState& s = views_[i];
    const View& view = views[i];
    s.index = static_cast<int>(i);
    s.exact = ExactProjector(view);
    s.fast = false;
    s.guard = -1;
    s.reject = 0;
    const Camera& cam = view.camera;
    const int cols = view.mask.cols, rows = view.mask.rows;
    if (cam.HasDistortion() || box.Empty() || cols <= 0 || rows <= 0) continue;

    // P = K [R | t], as the exact projector has it.
    const cv::Matx33d KR = cam.K * cam.R;
    const cv::Vec3d Kt = cam.K * cam.t;
    double P[3][4];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) P[r][c] = KR(r, c);
      P[r][3] = Kt[r];
    }
    // The box's corners: all in front, and the window they span.
    double d_min = std::numeric_limits<double>::infinity();
    double umin = d_min, vmin = d_min, umax = -d_min, vmax = -d_min;
    for (int c = 0; c < 8; ++c) {
      const double X[3] = {c & 1 ? box.x_u : box.x_l, c & 2 ? box.y_u : box.y_l,
                           c & 4 ? box.z_u : box.z_l};
      const double w = P[2][0] * X[0] + P[2][1] * X[1] + P[2][2] * X[2] + P[2][3];
      d_min = std::min(d_min, w);
      if (!(w > 0)) break;
      const double u = (P[0][0] * X[0] + P[0][1] * X[1] + P[0][2] * X[2] + P[0][3]) / w;
      const double v = (P[1][0] * X[0] + P[1][1] * X[1] + P[1][2] * X[2] + P[1][3]) / w;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
    if (!(d_min > 0) || !std::isfinite(umin + umax + vmin + vmax)) continue;
    // Pixels the box can reach, with a margin of two, inside the image.
    const double lim = 1e7;
    const int c0 = static_cast<int>(std::max(0.0, std::floor(std::max(-lim, umin) + 0.5) - 2));
    const int c1 = static_cast<int>(std::min<double>(cols, std::floor(std::min(lim, umax) + 0.5) + 3));
    const int r0 = static_cast<int>(std::max(0.0, std::floor(std::max(-lim, vmin) + 0.5) - 2));
    const int r1 = static_cast<int>(std::min<double>(rows, std::floor(std::min(lim, vmax) + 0.5) + 3));
    s.wx0 = c0;
    s.wy0 = r0;
    s.ww = std::max(0, c1 - c0);
    s.wh = std::max(0, r1 - r0);
    // Unclipped, the window holds the pixel of every point of the box with
    // two pixels to spare on each side (the box's projection is the convex
    // hull of its corners'), so a point the float path decides (clear of
    // pixel edges, hence in the exact pixel) needs no window test.
    s.inner = std::floor(std::max(-lim, umin) + 0.5) - 2 >= 0 &&
              std::floor(std::min(lim, umax) + 0.5) + 3 <= cols &&
              std::floor(std::max(-lim, vmin) + 0.5) - 2 >= 0 &&
              std::floor(std::min(lim, vmax) + 0.5) + 3 <= rows;

    // The projection on centred unit coordinates p = u - 0.5, giving window
    // coordinates shifted by half a pixel so that floor() picks the pixel.
    double A[3][4];
    for (int r = 0; r < 3; ++r) {
      double at_mid = P[r][3];
      for (int c = 0; c < 3; ++c) {
        A[r][c] = P[r][c] * ext[c];
        at_mid += P[r][c] * mid[c];
      }
      A[r][3] = at_mid;
    }
    const double shift[2] = {0.5 - c0, 0.5 - r0};
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 4; ++c) A[r][c] += shift[r] * A[2][c];
    // Rounding error bound of the float evaluation for points of the box:
    // numerator and denominator each within 8 eps of the sum of their terms'
    // magnitudes (coefficient and input rounding, four operations), then the
    // quotient's: a rounded reciprocal and a rounded product, within
    // (2 eps + eps^2) |q|, taken as 3 eps Q.
    double S[3];
    for (int r = 0; r < 3; ++r)
      S[r] = 0.5 * (std::abs(A[r][0]) + std::abs(A[r][1]) + std::abs(A[r][2])) + std::abs(A[r][3]);
    const double Q = std::max(s.ww, s.wh) + 4.0;
    const double bound = 8 * kEps * (std::max(S[0], S[1]) + Q * S[2]) / d_min + 3 * kEps * Q;
    const double guard = options.guard_factor * bound;
    if (!(guard < 0.05)) continue;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) s.a[r][c] = static_cast<float>(A[r][c]);
    s.den_min = static_cast<float>(0.5 * d_min);
    s.guard = static_cast<float>(guard);
    s.fast = true;

    // The window's mask, one bit per pixel.
    s.row_bits = (s.ww + 31) & ~31;
    const size_t words = static_cast<size_t>(s.row_bits / 32) * s.wh + 1;
    s.bits.assign(words, 0u);
    uint64_t set = 0;
    for (int r = 0; r < s.wh; ++r) {
      uint32_t* dst = s.bits.data() + static_cast<size_t>(r) * (s.row_bits / 32);
      PackRow(view.mask.ptr<uint8_t>(r0 + r) + c0, s.ww, dst);
      set += CountBits(dst, static_cast<size_t>(s.row_bits / 32));
    }
    const double area = double(s.ww) * double(s.wh);
    s.reject = area > 0 ? 1.0 - double(set) / area : 1.0;
  }
  // Fast views first, each group most rejecting first.
  std::stable_sort(views_.begin(), views_.begin() + views.size(),
                   [](const ViewState& a, const ViewState& b) {
                     if (a.fast != b.fast) return a.fast;
                     return a.reject > b.reject;
                   });
}

double HitKernel::guard_px(size_t view) const {
  for (size_t i = 0; i < view_count_; ++i)
    if (views_[i].index == static_cast<int>(view)) return views_[i].fast ? views_[i].guard : -1.0;
  return -1.0;
}

std::vector<int> HitKernel::view_order() const {
  std::vector<int> order;
  for (size_t i = 0; i < view_count_; ++i) order.push_back(views_[i].index);
  return order;
}

KernelStats HitKernel::stats() const {
  KernelStats total;
  for (const auto& w : workers_) {
    total.points += w->stats.points;
    total.exact_tests += w->stats.exact_tests;
    total.float_tests += w->stats.float_tests;
  }
  return total;
}

// ---------------------------------------------------------------------------
// The float pass of one view over the block's surviving points, compacting
// them in place: of the n points (X, Y, Z, id)[0 .. n), those the view
// surely rejects are dropped, the others are moved to the front in order;
// the ones the float path cannot decide get bit k in flags[id] (tested
// exactly afterwards; flags stay indexed by the point's place in the block). Returns how many survive. The quotients use one correctly
// rounded reciprocal and two products (bounded as such at Prepare).

namespace {

size_t PassScalar(const HitKernel::ViewState& s, int k, float* X, float* Y, float* Z,
                  uint32_t* id, uint32_t* flags, size_t n) {
  const float(*a)[4] = s.a;
  const float ww = static_cast<float>(s.ww), wh = static_cast<float>(s.wh);
  const float g = s.guard, g1 = 1.0f - s.guard;
  const uint32_t* bits = s.bits.data();
  size_t out = 0;
  for (size_t i = 0; i < n; ++i) {
    const float x = X[i], y = Y[i], z = Z[i];
    const float den = a[2][0] * x + a[2][1] * y + a[2][2] * z + a[2][3];
    const float r = 1.0f / den;
    const float qu = (a[0][0] * x + a[0][1] * y + a[0][2] * z + a[0][3]) * r;
    const float qv = (a[1][0] * x + a[1][1] * y + a[1][2] * z + a[1][3]) * r;
    const float fu = std::floor(qu), fv = std::floor(qv);
    const float du = qu - fu, dv = qv - fv;
    const bool front = den > s.den_min;
    const bool edge = !front || !(du >= g && du <= g1 && dv >= g && dv <= g1);
    if (edge) {
      flags[id[i]] |= 1u << k;
    } else {
      const bool in = fu >= 0 && fu < ww && fv >= 0 && fv < wh;
      if (!in) continue;
      const uint32_t idx = static_cast<uint32_t>(fv) * static_cast<uint32_t>(s.row_bits) +
                           static_cast<uint32_t>(fu);
      if (!((bits[idx >> 5] >> (idx & 31)) & 1u)) continue;
    }
    X[out] = x;
    Y[out] = y;
    Z[out] = z;
    id[out] = id[i];
    ++out;
  }
  return out;
}

// For each 8-bit lane mask, the indices of its set lanes in order, one per
// 4-bit nibble (the permutation that moves the kept lanes to the front).
struct CompactTable {
  uint32_t perm[256] = {};
  constexpr CompactTable() {
    for (int m = 0; m < 256; ++m) {
      uint32_t p = 0;
      int at = 0;
      for (int lane = 0; lane < 8; ++lane)
        if ((m >> lane) & 1) p |= static_cast<uint32_t>(lane) << (4 * at++);
      perm[m] = p;
    }
  }
};
constexpr CompactTable kCompact;

#if MCV_X86 && defined(__GNUC__)
template <bool kWindowTest>
__attribute__((target("avx2,fma,popcnt"))) size_t PassAvx2(const HitKernel::ViewState& s, int k,
                                                         float* X, float* Y, float* Z,
                                                         uint32_t* id, uint32_t* flags, size_t n) {
  const __m256i last_word = _mm256_set1_epi32(static_cast<int>(s.bits.size() - 1));
  const __m256 a00 = _mm256_set1_ps(s.a[0][0]), a01 = _mm256_set1_ps(s.a[0][1]),
               a02 = _mm256_set1_ps(s.a[0][2]), a03 = _mm256_set1_ps(s.a[0][3]);
  const __m256 a10 = _mm256_set1_ps(s.a[1][0]), a11 = _mm256_set1_ps(s.a[1][1]),
               a12 = _mm256_set1_ps(s.a[1][2]), a13 = _mm256_set1_ps(s.a[1][3]);
  const __m256 a20 = _mm256_set1_ps(s.a[2][0]), a21 = _mm256_set1_ps(s.a[2][1]),
               a22 = _mm256_set1_ps(s.a[2][2]), a23 = _mm256_set1_ps(s.a[2][3]);
  const __m256 ww = _mm256_set1_ps(static_cast<float>(s.ww));
  const __m256 wh = _mm256_set1_ps(static_cast<float>(s.wh));
  const __m256 g = _mm256_set1_ps(s.guard), g1 = _mm256_set1_ps(1.0f - s.guard);
  const __m256 dmin = _mm256_set1_ps(s.den_min), zero = _mm256_setzero_ps();
  const __m256 one_f = _mm256_set1_ps(1.0f);
  const __m256i row_bits = _mm256_set1_epi32(s.row_bits);
  const __m256i c31 = _mm256_set1_epi32(31), one = _mm256_set1_epi32(1);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i nibble_shift = _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28);
  const __m256i nibble = _mm256_set1_epi32(7);
  const int* bits = reinterpret_cast<const int*>(s.bits.data());
  size_t out = 0;
  for (size_t i = 0; i < n; i += 8) {
    // Lanes past n hold stale values: never kept.
    const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(n - i)), lanes);
    const __m256 x = _mm256_loadu_ps(X + i), y = _mm256_loadu_ps(Y + i), z = _mm256_loadu_ps(Z + i);
    const __m256 den = _mm256_fmadd_ps(a20, x, _mm256_fmadd_ps(a21, y, _mm256_fmadd_ps(a22, z, a23)));
    const __m256 nu = _mm256_fmadd_ps(a00, x, _mm256_fmadd_ps(a01, y, _mm256_fmadd_ps(a02, z, a03)));
    const __m256 nv = _mm256_fmadd_ps(a10, x, _mm256_fmadd_ps(a11, y, _mm256_fmadd_ps(a12, z, a13)));
    const __m256 r = _mm256_div_ps(one_f, den);
    const __m256 qu = _mm256_mul_ps(nu, r), qv = _mm256_mul_ps(nv, r);
    const __m256 fu = _mm256_floor_ps(qu), fv = _mm256_floor_ps(qv);
    const __m256 du = _mm256_sub_ps(qu, fu), dv = _mm256_sub_ps(qv, fv);
    // ok: in front and clear of every pixel edge (false for NaN)
    __m256 ok = _mm256_cmp_ps(den, dmin, _CMP_GT_OQ);
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(du, g, _CMP_GE_OQ));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(du, g1, _CMP_LE_OQ));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(dv, g, _CMP_GE_OQ));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(dv, g1, _CMP_LE_OQ));
    __m256 in = ok;
    if (kWindowTest) {
      in = _mm256_and_ps(in, _mm256_and_ps(_mm256_cmp_ps(fu, zero, _CMP_GE_OQ),
                                           _mm256_cmp_ps(fu, ww, _CMP_LT_OQ)));
      in = _mm256_and_ps(in, _mm256_and_ps(_mm256_cmp_ps(fv, zero, _CMP_GE_OQ),
                                           _mm256_cmp_ps(fv, wh, _CMP_LT_OQ)));
    }
    const __m256i in_i = _mm256_and_si256(_mm256_castps_si256(in), valid);
    const __m256i ok_i = _mm256_castps_si256(ok);
    const __m256i ci = _mm256_cvttps_epi32(fu), ri = _mm256_cvttps_epi32(fv);
    const __m256i idx =
        _mm256_and_si256(_mm256_add_epi32(_mm256_mullo_epi32(ri, row_bits), ci), in_i);
    // (The clamp only keeps memory safe; decided points are in the window.)
    const __m256i word = _mm256_mask_i32gather_epi32(
        _mm256_setzero_si256(), bits, _mm256_min_epu32(_mm256_srli_epi32(idx, 5), last_word), in_i, 4);
    const __m256i bit = _mm256_and_si256(_mm256_srlv_epi32(word, _mm256_and_si256(idx, c31)), one);
    // Kept: in the window with the bit set, or not decidable here (flagged).
    const __m256i inside = _mm256_and_si256(_mm256_cmpeq_epi32(bit, one), in_i);
    const __m256i undecided = _mm256_andnot_si256(ok_i, valid);
    const __m256i keep = _mm256_or_si256(inside, undecided);
    const int m = _mm256_movemask_ps(_mm256_castsi256_ps(keep));
    if (m == 0) continue;
    const __m256i ids = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(id + i));
    const int um = _mm256_movemask_ps(_mm256_castsi256_ps(undecided));
    if (um) {  // rare: flag those points for the exact test
      alignas(32) uint32_t lane_id[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(lane_id), ids);
      for (int b = um; b; b &= b - 1) flags[lane_id[__builtin_ctz(b)]] |= 1u << k;
    }
    const __m256i perm = _mm256_and_si256(
        _mm256_srlv_epi32(_mm256_set1_epi32(static_cast<int>(kCompact.perm[m])), nibble_shift),
        nibble);
    // In place: out <= i, and the eight lanes at i are already loaded.
    _mm256_storeu_ps(X + out, _mm256_permutevar8x32_ps(x, perm));
    _mm256_storeu_ps(Y + out, _mm256_permutevar8x32_ps(y, perm));
    _mm256_storeu_ps(Z + out, _mm256_permutevar8x32_ps(z, perm));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(id + out), _mm256_permutevar8x32_epi32(ids, perm));
    out += static_cast<size_t>(__builtin_popcount(static_cast<unsigned>(m)));
  }
  return out;
}
#endif

#if MCV_X86 && defined(__GNUC__)
// The same pass, sixteen points at a time with AVX-512 (chosen at run time
// when the CPU has it): the same operations in the same order, so the same
// verdicts, with the lane masks in mask registers and the survivors moved to
// the front by a register compress (vcompressps into a register, then a
// plain store: the compress-to-memory form is slow on some CPUs).
// (GCC 12's AVX-512 headers trip -W[maybe-]uninitialized on their own
// _mm512_undefined_* placeholders (seen here when building); nothing in this
// function reads an uninitialized value.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
template <bool kWindowTest>
__attribute__((target("avx512f,avx2,fma,popcnt"))) size_t PassAvx512(
    const HitKernel::ViewState& s, int k, float* X, float* Y, float* Z, uint32_t* id,
    uint32_t* flags, size_t n) {
  const __m512i last_word = _mm512_set1_epi32(static_cast<int>(s.bits.size() - 1));
  const __m512 a00 = _mm512_set1_ps(s.a[0][0]), a01 = _mm512_set1_ps(s.a[0][1]),
               a02 = _mm512_set1_ps(s.a[0][2]), a03 = _mm512_set1_ps(s.a[0][3]);
  const __m512 a10 = _mm512_set1_ps(s.a[1][0]), a11 = _mm512_set1_ps(s.a[1][1]),
               a12 = _mm512_set1_ps(s.a[1][2]), a13 = _mm512_set1_ps(s.a[1][3]);
  const __m512 a20 = _mm512_set1_ps(s.a[2][0]), a21 = _mm512_set1_ps(s.a[2][1]),
               a22 = _mm512_set1_ps(s.a[2][2]), a23 = _mm512_set1_ps(s.a[2][3]);
  const __m512 ww = _mm512_set1_ps(static_cast<float>(s.ww));
  const __m512 wh = _mm512_set1_ps(static_cast<float>(s.wh));
  const __m512 g = _mm512_set1_ps(s.guard), g1 = _mm512_set1_ps(1.0f - s.guard);
  const __m512 dmin = _mm512_set1_ps(s.den_min), zero = _mm512_setzero_ps();
  const __m512 one_f = _mm512_set1_ps(1.0f);
  const __m512i row_bits = _mm512_set1_epi32(s.row_bits);
  const __m512i c31 = _mm512_set1_epi32(31), one = _mm512_set1_epi32(1);
  const int* bits = reinterpret_cast<const int*>(s.bits.data());
  size_t out = 0;
  for (size_t i = 0; i < n; i += 16) {
    // Lanes past n hold stale values: never kept.
    const __mmask16 valid =
        n - i >= 16 ? static_cast<__mmask16>(0xFFFF)
                    : static_cast<__mmask16>((1u << (n - i)) - 1u);
    const __m512 x = _mm512_loadu_ps(X + i), y = _mm512_loadu_ps(Y + i), z = _mm512_loadu_ps(Z + i);
    const __m512 den = _mm512_fmadd_ps(a20, x, _mm512_fmadd_ps(a21, y, _mm512_fmadd_ps(a22, z, a23)));
    const __m512 nu = _mm512_fmadd_ps(a00, x, _mm512_fmadd_ps(a01, y, _mm512_fmadd_ps(a02, z, a03)));
    const __m512 nv = _mm512_fmadd_ps(a10, x, _mm512_fmadd_ps(a11, y, _mm512_fmadd_ps(a12, z, a13)));
    const __m512 r = _mm512_div_ps(one_f, den);
    const __m512 qu = _mm512_mul_ps(nu, r), qv = _mm512_mul_ps(nv, r);
    const __m512 fu = _mm512_roundscale_ps(qu, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    const __m512 fv = _mm512_roundscale_ps(qv, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    const __m512 du = _mm512_sub_ps(qu, fu), dv = _mm512_sub_ps(qv, fv);
    // ok: in front and clear of every pixel edge (false for NaN)
    __mmask16 ok = _mm512_mask_cmp_ps_mask(valid, den, dmin, _CMP_GT_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, du, g, _CMP_GE_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, du, g1, _CMP_LE_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, dv, g, _CMP_GE_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, dv, g1, _CMP_LE_OQ);
    __mmask16 in = ok;
    if (kWindowTest) {
      in = _mm512_mask_cmp_ps_mask(in, fu, zero, _CMP_GE_OQ);
      in = _mm512_mask_cmp_ps_mask(in, fu, ww, _CMP_LT_OQ);
      in = _mm512_mask_cmp_ps_mask(in, fv, zero, _CMP_GE_OQ);
      in = _mm512_mask_cmp_ps_mask(in, fv, wh, _CMP_LT_OQ);
    }
    const __m512i ci = _mm512_cvttps_epi32(fu), ri = _mm512_cvttps_epi32(fv);
    const __m512i idx = _mm512_maskz_add_epi32(in, _mm512_mullo_epi32(ri, row_bits), ci);
    // (The clamp only keeps memory safe; decided points are in the window.)
    const __m512i word = _mm512_mask_i32gather_epi32(
        _mm512_setzero_si512(), in, _mm512_min_epu32(_mm512_srli_epi32(idx, 5), last_word), bits, 4);
    const __mmask16 inside = _mm512_mask_test_epi32_mask(
        in, _mm512_srlv_epi32(word, _mm512_and_si512(idx, c31)), one);
    // Kept: in the window with the bit set, or not decidable here (flagged).
    const __mmask16 undecided = static_cast<__mmask16>(valid & ~ok);
    const __mmask16 keep = static_cast<__mmask16>(inside | undecided);
    if (keep == 0) continue;
    const __m512i ids = _mm512_loadu_si512(id + i);
    if (undecided) {  // rare: flag those points for the exact test
      alignas(64) uint32_t lane_id[16];
      _mm512_store_si512(lane_id, ids);
      for (unsigned b = undecided; b; b &= b - 1) flags[lane_id[__builtin_ctz(b)]] |= 1u << k;
    }
    // In place: out <= i, and the sixteen lanes at i are already loaded.
    _mm512_storeu_ps(X + out, _mm512_maskz_compress_ps(keep, x));
    _mm512_storeu_ps(Y + out, _mm512_maskz_compress_ps(keep, y));
    _mm512_storeu_ps(Z + out, _mm512_maskz_compress_ps(keep, z));
    _mm512_storeu_si512(id + out, _mm512_maskz_compress_epi32(keep, ids));
    out += static_cast<size_t>(__builtin_popcount(static_cast<unsigned>(keep)));
  }
  return out;
}
#pragma GCC diagnostic pop
#endif

}  // namespace

namespace {

// Centred float coordinates (float(u - 0.5), u - 0.5 exact in double) and
// the points' initial ids and flags, for n points rounded up to eight.
void StartBlockScalar(const double* ux, const double* uy, const double* uz, float* X, float* Y,
                      float* Z, uint32_t* id, uint32_t* flags, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    X[i] = static_cast<float>(ux[i] - 0.5);
    Y[i] = static_cast<float>(uy[i] - 0.5);
    Z[i] = static_cast<float>(uz[i] - 0.5);
    id[i] = static_cast<uint32_t>(i);
    flags[i] = 0;
  }
}

#if MCV_X86 && defined(__GNUC__)
__attribute__((target("avx2"))) void StartBlockAvx2(const double* ux, const double* uy,
                                                    const double* uz, float* X, float* Y, float* Z,
                                                    uint32_t* id, uint32_t* flags, size_t n) {
  const __m256d half = _mm256_set1_pd(0.5);
  const __m256i eight = _mm256_set1_epi32(8);
  __m256i ids = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const double* u[3] = {ux, uy, uz};
  float* out[3] = {X, Y, Z};
  for (size_t i = 0; i < n; i += 8) {
    for (int d = 0; d < 3; ++d) {
      const __m128 lo = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_loadu_pd(u[d] + i), half));
      const __m128 hi = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_loadu_pd(u[d] + i + 4), half));
      _mm256_storeu_ps(out[d] + i, _mm256_insertf128_ps(_mm256_castps128_ps256(lo), hi, 1));
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(id + i), ids);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(flags + i), _mm256_setzero_si256());
    ids = _mm256_add_epi32(ids, eight);
  }
}
#endif

}  // namespace

namespace {

// The exact test of a fast view: the double projection, as ExactProjector
// does, and the pixel looked up in the view's bit window (the mask's own
// bits, 1 for a non-zero byte) when it falls there, which it does for every
// point of the box; else in the full mask.
inline bool ExactInside(const HitKernel::ViewState& s, const cv::Vec3d& x) {
  double u, v;
  if (!s.exact.Project(x, &u, &v)) return false;
  const double col = std::floor(u + 0.5) - s.wx0, row = std::floor(v + 0.5) - s.wy0;
  if (col >= 0 && row >= 0 && col < s.ww && row < s.wh) {
    const uint32_t idx = static_cast<uint32_t>(row) * static_cast<uint32_t>(s.row_bits) +
                         static_cast<uint32_t>(col);
    return (s.bits[idx >> 5] >> (idx & 31)) & 1u;
  }
  return s.exact.Inside(x);
}

}  // namespace

#if MCV_X86 && defined(__GNUC__)
// Survivors id[0 .. live): returns how many have no flag, and moves the ids
// of the flagged ones to id[0 .. *flagged) (in place: never ahead of the
// reading position). Lanes past live are ignored.
__attribute__((target("avx2"))) uint64_t CountUnflaggedAvx2(uint32_t* id, const uint32_t* flags,
                                                            size_t live, size_t* flagged) {
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  uint64_t clear = 0;
  size_t out = 0;
  for (size_t j = 0; j < live; j += 8) {
    const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(live - j)), lanes);
    const __m256i ids = _mm256_and_si256(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(id + j)), valid);
    const __m256i f = _mm256_mask_i32gather_epi32(_mm256_setzero_si256(),
                                                  reinterpret_cast<const int*>(flags), ids, valid, 4);
    const int nonzero = ~_mm256_movemask_ps(_mm256_castsi256_ps(
                            _mm256_cmpeq_epi32(f, _mm256_setzero_si256()))) &
                        _mm256_movemask_ps(_mm256_castsi256_ps(valid));
    const int lanes_valid = __builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(valid))));
    clear += static_cast<uint64_t>(lanes_valid - __builtin_popcount(static_cast<unsigned>(nonzero)));
    if (nonzero) {
      alignas(32) uint32_t lane_id[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(lane_id), ids);
      for (int b = nonzero; b; b &= b - 1) id[out++] = lane_id[__builtin_ctz(b)];
    }
  }
  *flagged = out;
  return clear;
}
#endif

// The block's n points are in w.ux, w.uy, w.uz.
uint64_t HitKernel::CountBlock(Worker& w, size_t n, uint8_t* inside) {
  float* X = w.x.data();
  float* Y = w.y.data();
  float* Z = w.z.data();
  uint32_t* id = w.id.data();
  uint32_t* flags = w.flags.data();
  const double* ux = w.ux.data();
  const double* uy = w.uy.data();
  const double* uz = w.uz.data();
#if MCV_X86 && defined(__GNUC__)
  const bool simd = isa_ != KernelIsa::kScalar;  // AVX2 or AVX-512: AVX2 helpers
  if (simd) {
    StartBlockAvx2(ux, uy, uz, X, Y, Z, id, flags, n);  // lanes past n: never kept
  } else
#endif
  {
    StartBlockScalar(ux, uy, uz, X, Y, Z, id, flags, n);
  }
  size_t fast_views = 0;
  while (fast_views < view_count_ && views_[fast_views].fast) ++fast_views;
  size_t live = n;
  for (size_t k = 0; k < fast_views && live > 0; ++k) {
    w.stats.float_tests += live;
#if MCV_X86 && defined(__GNUC__)
    if (isa_ == KernelIsa::kAvx512) {
      live = views_[k].inner
                 ? PassAvx512<false>(views_[k], static_cast<int>(k), X, Y, Z, id, flags, live)
                 : PassAvx512<true>(views_[k], static_cast<int>(k), X, Y, Z, id, flags, live);
      continue;
    }
    if (isa_ == KernelIsa::kAvx2) {
      live = views_[k].inner
                 ? PassAvx2<false>(views_[k], static_cast<int>(k), X, Y, Z, id, flags, live)
                 : PassAvx2<true>(views_[k], static_cast<int>(k), X, Y, Z, id, flags, live);
      continue;
    }
#endif
    live = PassScalar(views_[k], static_cast<int>(k), X, Y, Z, id, flags, live);
  }
  // The survivors: counted as they are unless a view flagged them (rare) or
  // views without a float path remain; those are tested exactly.
  if (inside) std::memset(inside, 0, n);
  const bool all_fast = fast_views == view_count_;
  uint64_t hits = 0;
  uint64_t exact = 0;

#if MCV_X86 && defined(__GNUC__)
  if (simd && all_fast && !inside) {
    // Eight survivors at a time: unflagged ones count as hits; the few
    // flagged ones are listed (compacted into id[0 ..)) for the loop below.
    size_t flagged = 0;
    hits = CountUnflaggedAvx2(id, flags, live, &flagged);
    live = flagged;
  }
#endif
  for (size_t j = 0; j < live; ++j) {
    const uint32_t i = id[j];
    bool in = true;
    if (flags[i] || !all_fast) {
      const cv::Vec3d x = box_.At(ux[i], uy[i], uz[i]);
      for (uint32_t f = flags[i]; in && f; f &= f - 1) {
        ++exact;
        in = ExactInside(views_[__builtin_ctz(f)], x);
      }
      for (size_t k = fast_views; in && k < view_count_; ++k) {
        ++exact;
        in = views_[k].exact.Inside(x);
      }
    }
    hits += in;
    if (inside) inside[i] = in;
  }
  w.stats.exact_tests += exact;
  w.stats.points += n;
  return hits;
}

namespace {

void Deinterleave(const double* u, size_t n, double* x, double* y, double* z) {
  for (size_t i = 0; i < n; ++i) {
    x[i] = u[3 * i];
    y[i] = u[3 * i + 1];
    z[i] = u[3 * i + 2];
  }
}

}  // namespace

uint64_t HitKernel::CountPoints(const double* u, size_t n, uint8_t* inside) {
  if (workers_.empty()) workers_.push_back(std::make_unique<Worker>());
  Worker& w = *workers_[0];
  uint64_t hits = 0;
  for (size_t i = 0; i < n; i += kBlock) {
    const size_t m = std::min(kBlock, n - i);
    Deinterleave(u + 3 * i, m, w.ux.data(), w.uy.data(), w.uz.data());
    hits += CountBlock(w, m, inside ? inside + i : nullptr);
  }
  return hits;
}

int HitKernel::ThreadsFor(uint32_t reps, uint64_t per_rep) const {
  int threads = options_.threads;
  if (threads <= 0) {
    const uint64_t total = uint64_t(reps) * per_rep;
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = total >= kParallelPoints ? cores : 1;
  }
  return static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads, reps)));
}

void HitKernel::RunWorker(int index, SamplerKind kind, uint64_t seed, uint32_t reps,
                          uint64_t per_rep, int stride, uint64_t* hits) {
  Worker& w = *workers_[index];
  std::unique_ptr<Sampler>& sampler = w.sampler[kind == SamplerKind::kRandom ? 0 : 1];
  if (!sampler) sampler = MakeSampler(kind);
  double* u = w.u.data();
  for (uint32_t r = static_cast<uint32_t>(index); r < reps; r += static_cast<uint32_t>(stride)) {
    sampler->Reset(seed, r);
    // Pseudo-random points: the same stream without the per-point calls,
    // when it is the sampler's (its first point is checked; were
    // RandomSampler seeded differently, the sampler itself is used).
    bool fast = false;
    if (kind == SamplerKind::kRandom && options_.fast_random) {
      if (!w.fast_random) w.fast_random = std::make_unique<FastRandom>();
      w.fast_random->mt.isa = isa_;
      w.fast_random->mt.Seed(MixSeed(seed ^ MixSeed(r)));
      double a[3], b[3];
      sampler->Next(a);
      w.fast_random->mt.Fill(b, 3);
      fast = std::memcmp(a, b, sizeof a) == 0;
      if (fast) {
        w.fast_random->mt.Seed(MixSeed(seed ^ MixSeed(r)));
      } else {
        sampler->Reset(seed, r);
      }
    }
    uint64_t h = 0;
    for (uint64_t done = 0; done < per_rep;) {
      if (IsCancelled(options_.cancel)) return;  // CountReplicates throws
      const size_t m = static_cast<size_t>(std::min<uint64_t>(kBlock, per_rep - done));
      if (fast) {
        w.fast_random->mt.Fill(u, 3 * m);
        Deinterleave(u, m, w.ux.data(), w.uy.data(), w.uz.data());
      } else {
        sampler->FillPlanar(w.ux.data(), w.uy.data(), w.uz.data(), m);
      }
      h += CountBlock(w, m, nullptr);
      done += m;
    }
    hits[r] = h;
  }
}

void HitKernel::CountReplicates(SamplerKind kind, uint64_t seed, uint32_t reps, uint64_t per_rep,
                                uint64_t* hits) {
  const int threads = ThreadsFor(reps, per_rep);
  while (workers_.size() < static_cast<size_t>(threads))
    workers_.push_back(std::make_unique<Worker>());
  if (threads == 1) {
    RunWorker(0, kind, seed, reps, per_rep, 1, hits);
    ThrowIfCancelled(options_.cancel);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(&HitKernel::RunWorker, this, t, kind, seed, reps, per_rep, threads, hits);
  RunWorker(0, kind, seed, reps, per_rep, threads, hits);
  for (std::thread& t : pool) t.join();
  ThrowIfCancelled(options_.cancel);
}

}  // namespace mcv
