#include "omni_sim/image_noise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/core/hal/intrin.hpp>

#include "omni_sim/seeded_hash.hpp"

namespace omni_sim {
namespace {

// One row: p += round((a + b) / 256), saturated to 0..255 (|a|, |b| < 2^14: no overflow).
void addNoiseRow(std::uint8_t* p, const std::int16_t* a, const std::int16_t* b, int n) {
  int i = 0;
#if CV_SIMD128
  const cv::v_int16x8 half = cv::v_setall_s16(128);
  for (; i + 16 <= n; i += 16) {
    cv::v_uint16x8 lo, hi;
    cv::v_expand(cv::v_load(p + i), lo, hi);
    const cv::v_int16x8 n_lo = cv::v_shr<8>(cv::v_load(a + i) + cv::v_load(b + i) + half);
    const cv::v_int16x8 n_hi = cv::v_shr<8>(cv::v_load(a + i + 8) + cv::v_load(b + i + 8) + half);
    cv::v_store(p + i, cv::v_pack_u(cv::v_reinterpret_as_s16(lo) + n_lo, cv::v_reinterpret_as_s16(hi) + n_hi));
  }
#endif
  for (; i < n; ++i) {
    const int value = p[i] + ((a[i] + b[i] + 128) >> 8);
    p[i] = static_cast<std::uint8_t>(std::min(255, std::max(0, value)));
  }
}

}  // namespace

ImageNoise::ImageNoise(std::size_t values, double sigma, std::uint64_t seed) : values_(values), seed_(seed) {
  if (!(std::isfinite(sigma) && sigma > 0.0))
    throw std::invalid_argument("ImageNoise: sigma is " + std::to_string(sigma) + "; allowed: > 0");
  // Two tables of 2n values each; a frame adds a window of n from each, at offsets drawn
  // from (seed, frame index): independent Gaussian noise per value, different per frame.
  // Each table is clipped at ±62.5 grey levels (beyond 3.5 σ up to σ = 25).
  const std::size_t n = values_;
  const float table_sigma = static_cast<float>(sigma * 256.0 / std::sqrt(2.0));
  cv::RNG rng(mix64(seed_ ^ 0x5EEDULL));
  for (auto* table : {&a_, &b_}) {
    cv::Mat drawn(1, static_cast<int>(2 * n), CV_32F);
    rng.fill(drawn, cv::RNG::NORMAL, 0.0, table_sigma);
    table->resize(2 * n);
    const float* v = drawn.ptr<float>();
    for (std::size_t i = 0; i < 2 * n; ++i)
      (*table)[i] = static_cast<std::int16_t>(std::clamp(std::lround(v[i]), -16000L, 16000L));
  }
}

void ImageNoise::add(cv::Mat& image, std::uint64_t frame_index) const {
  const std::size_t n = values_;
  const std::uint64_t h = mix64(mix64(seed_) ^ (frame_index * 0xA24BAED4963EE407ULL + 0x9FB21C651E98DF25ULL));
  const std::int16_t* a = a_.data() + (h % n);
  const std::int16_t* b = b_.data() + (mix64(h) % n);
  const int row_len = image.cols * 3;
  for (int v = 0; v < image.rows; ++v)
    addNoiseRow(image.ptr<std::uint8_t>(v), a + static_cast<std::size_t>(v) * row_len,
                b + static_cast<std::size_t>(v) * row_len, row_len);
}

}  // namespace omni_sim
