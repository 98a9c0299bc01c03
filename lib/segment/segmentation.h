// Silhouette segmentation (paper section 4, and beyond it): grey from any
// input, denoise, automatic threshold, morphological opening then closing;
// background difference against an empty-belt reference, shadow-aware and
// using chroma where the object is coloured and the belt is neutral.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>

namespace mcv {

// Raw video layouts the segmenter reads directly (names as GStreamer's).
enum class PixelFormat {
  kGray8, kRGB, kBGR, kRGBx, kBGRx, kxRGB, kxBGR, kRGBA, kBGRA, kI420, kNV12, kYUY2,
};

// Parses "GRAY8", "BGRx", "I420", ... ; returns false on an unknown name.
bool PixelFormatFromString(const std::string& name, PixelFormat* format);

// A borrowed frame: plane pointers and strides as the buffer has them (rows
// may be padded). Planes unused by the format are null.
struct ImageView {
  PixelFormat format = PixelFormat::kGray8;
  int width = 0;
  int height = 0;
  std::array<const uint8_t*, 3> planes = {nullptr, nullptr, nullptr};
  std::array<int, 3> strides = {0, 0, 0};

  // Views over a continuous cv::Mat (CV_8UC1 grey, CV_8UC3 BGR, CV_8UC4 BGRx).
  static ImageView FromMat(const cv::Mat& image);
};

// Grey image of a frame: for YUV formats the Y plane itself (no copy, no
// conversion); for RGB-like formats the luma (ITU-R BT.601 weights).
cv::Mat GreyFromImage(const ImageView& frame);

enum class ThresholdMethod { kIterative, kOtsu, kFixed };

// Gonzalez & Woods' iterative (isodata) threshold on a 256-bin histogram:
// start at the mean, repeat T = (mean below T + mean above T) / 2 until it
// moves by less than `epsilon`. Returns the threshold in grey levels; pixels
// with value > T are foreground.
double IterativeThreshold(const std::array<double, 256>& histogram, double epsilon = 0.5);
double OtsuThreshold(const std::array<double, 256>& histogram);
std::array<double, 256> Histogram(const cv::Mat& grey);

struct SegmentParams {
  ThresholdMethod method = ThresholdMethod::kIterative;
  double threshold = 128;  // grey level for kFixed (on the difference image with a background)
  int blur = 5;            // Gaussian kernel size in px, 0 = off (odd; even sizes round up)
  int open = 5;            // elliptical opening kernel size, 0 = off
  int close = 5;           // elliptical closing kernel size, 0 = off
  bool keep_largest = false;
  bool fill_holes = false;
  bool invert = false;     // object darker than the background (no background image)
};

struct SegmentResult {
  cv::Mat mask;            // CV_8UC1, 0 or 255, frame size
  int area = 0;            // foreground pixels
  cv::Rect bbox;           // bounding rectangle of the foreground (empty when area = 0)
  double threshold = 0;    // the threshold used (grey, or difference level)
  bool touches_border = false;  // foreground reaches the outermost row or column
};

// Segments frames of one camera. Without a background it is the paper's
// pipeline on grey. With a background (set from an image, or learned from the
// first frames while the belt is empty) the threshold applies to a
// shadow-aware colour difference against it.
class Segmenter {
 public:
  explicit Segmenter(const SegmentParams& params = SegmentParams());

  const SegmentParams& params() const { return params_; }
  void set_params(const SegmentParams& params) { params_ = params; }

  // Sets the empty-belt reference (BGR or grey, any size equal to the frames').
  void SetBackground(const cv::Mat& background_bgr);
  // Loads the reference from an image file; throws std::runtime_error naming
  // the file when it cannot be read.
  void LoadBackground(const std::string& path);
  // Starts learning the background from the next `frames` frames passed to
  // Segment(), which return empty masks meanwhile.
  void LearnBackground(int frames);
  bool has_background() const { return !background_.empty(); }
  bool learning() const { return learn_remaining_ > 0; }
  void ClearBackground();

  SegmentResult Segment(const ImageView& frame);

 private:
  SegmentParams params_;
  cv::Mat background_;  // implementation-defined model of the empty belt
  cv::Mat learn_sum_;
  int learn_total_ = 0;
  int learn_remaining_ = 0;
};

}  // namespace mcv
