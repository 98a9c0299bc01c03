#include "segment/hysteresis.h"

#include <algorithm>
#include <stdexcept>

namespace mcv {

// One pass marks the weak pixels in a byte map with a one-pixel frame of
// "off" around it, so the flood needs no bounds checks and no division to
// find a pixel's row; a second pass starts a flood from every strong pixel
// not yet reached. Each pixel is pushed at most once.
void Hysteresis(const cv::Mat& evidence, float weak, float strong, HysteresisBuffers* buffers,
                cv::Mat* out) {
  if (evidence.type() != CV_32F)
    throw std::invalid_argument("Hysteresis: expected CV_32F evidence");
  const int w = evidence.cols, h = evidence.rows;
  const int stride = w + 2;
  std::vector<uint8_t>& state = buffers->state;
  std::vector<int>& stack = buffers->stack;
  state.resize(static_cast<size_t>(stride) * (h + 2));
  std::fill(state.begin(), state.begin() + stride, 0);
  std::fill(state.end() - stride, state.end(), 0);
  // "Not at or below": a NaN counts as above both levels, as it always has.
  for (int r = 0; r < h; ++r) {
    const float* e = evidence.ptr<float>(r);
    uint8_t* s = state.data() + static_cast<size_t>(r + 1) * stride;
    s[0] = s[w + 1] = 0;
    for (int c = 0; c < w; ++c) s[c + 1] = !(e[c] <= weak);
  }
  const int offsets[8] = {-stride - 1, -stride, -stride + 1, -1, 1, stride - 1, stride, stride + 1};
  stack.clear();
  for (int r = 0; r < h; ++r) {
    const float* e = evidence.ptr<float>(r);
    const int row = (r + 1) * stride + 1;
    for (int c = 0; c < w; ++c) {
      if (e[c] <= strong || state[row + c] == 2) continue;
      state[row + c] = 2;
      stack.push_back(row + c);
      while (!stack.empty()) {
        const int at = stack.back();
        stack.pop_back();
        for (int k = 0; k < 8; ++k) {
          const int n = at + offsets[k];
          if (state[n] != 1) continue;
          state[n] = 2;
          stack.push_back(n);
        }
      }
    }
  }
  if (out->rows != h || out->cols != w || out->type() != CV_8UC1) out->create(h, w, CV_8UC1);
  for (int r = 0; r < h; ++r) {
    const uint8_t* s = state.data() + static_cast<size_t>(r + 1) * stride + 1;
    uint8_t* o = out->ptr<uint8_t>(r);
    for (int c = 0; c < w; ++c) o[c] = s[c] == 2 ? 255 : 0;
  }
}

}  // namespace mcv
