#include "omni_vision/floor_model.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace omni_vision {

void FloorModel::save(const std::string& path) const {
  if (empty()) throw std::runtime_error("floor model: nothing learned to save to '" + path + "'");
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE))
      throw std::runtime_error("floor model: cannot write '" + path + "'");
    fs << "format" << "omni_vision floor model 1";
    fs << "frames" << frames << "stamp" << stamp;
    fs << "mean" << mean << "sigma" << sigma << "valid" << valid;
  } catch (const cv::Exception& e) {
    throw std::runtime_error("floor model: cannot write '" + path + "': " + e.what());
  }
}

FloorModel FloorModel::load(const std::string& path) {
  FloorModel m;
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw std::runtime_error("floor model: cannot read '" + path + "'");
    std::string format;
    fs["format"] >> format;
    if (format != "omni_vision floor model 1")
      throw std::runtime_error("floor model: '" + path + "' is not a floor model (format '" + format + "')");
    fs["frames"] >> m.frames;
    fs["stamp"] >> m.stamp;
    fs["mean"] >> m.mean;
    fs["sigma"] >> m.sigma;
    fs["valid"] >> m.valid;
  } catch (const cv::Exception& e) {
    throw std::runtime_error("floor model: cannot read '" + path + "': " + e.what());
  }
  if (m.mean.empty() || m.mean.type() != CV_8UC3 || m.sigma.type() != CV_32FC1 || m.valid.type() != CV_8UC1 ||
      m.sigma.size() != m.mean.size() || m.valid.size() != m.mean.size() || m.frames < 2)
    throw std::runtime_error("floor model: '" + path + "' has missing or inconsistent images");
  return m;
}

FloorLearner::FloorLearner(int frames, double min_coverage) : frames_(frames), min_coverage_(min_coverage) {
  if (frames < 2) throw std::invalid_argument("floor learning needs at least 2 frames, not " + std::to_string(frames));
  if (!(min_coverage > 0.0 && min_coverage <= 1.0))
    throw std::invalid_argument("floor learning coverage " + std::to_string(min_coverage) + " is not in (0, 1]");
}

bool FloorLearner::add(const cv::Mat& bgr, const cv::Mat& ignore) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("floor learning needs BGR8 frames");
  if (!sum_.empty() && bgr.size() != sum_.size())
    throw std::invalid_argument("floor learning: frame size changed while learning");
  if (!ignore.empty() && (ignore.size() != bgr.size() || ignore.type() != CV_8UC1))
    throw std::invalid_argument("floor learning: the ignore mask must be CV_8UC1 of the frame's size");
  if (sum_.empty()) {
    sum_ = cv::Mat::zeros(bgr.size(), CV_64FC3);
    sum_sq_ = cv::Mat::zeros(bgr.size(), CV_64FC3);
    count_ = cv::Mat::zeros(bgr.size(), CV_32FC1);
  }
  cv::Mat learn;
  if (!ignore.empty()) cv::compare(ignore, 0, learn, cv::CMP_EQ);
  cv::accumulate(bgr, sum_, learn);
  cv::accumulateSquare(bgr, sum_sq_, learn);
  cv::add(count_, 1.0, count_, learn);
  ++added_;
  return done();
}

FloorModel FloorLearner::model(double stamp) const {
  if (added_ < 2) throw std::logic_error("floor model needs at least 2 learned frames");
  FloorModel m;
  m.frames = added_;
  m.stamp = stamp;
  const cv::Size size = sum_.size();
  m.mean.create(size, CV_8UC3);
  m.sigma.create(size, CV_32FC1);
  m.valid.create(size, CV_8UC1);
  const float min_count = std::max(2.0f, static_cast<float>(min_coverage_ * added_));
  for (int y = 0; y < size.height; ++y) {
    const cv::Vec3d* s = sum_.ptr<cv::Vec3d>(y);
    const cv::Vec3d* q = sum_sq_.ptr<cv::Vec3d>(y);
    const float* n = count_.ptr<float>(y);
    cv::Vec3b* mean = m.mean.ptr<cv::Vec3b>(y);
    float* sigma = m.sigma.ptr<float>(y);
    uchar* valid = m.valid.ptr<uchar>(y);
    for (int x = 0; x < size.width; ++x) {
      if (n[x] < min_count) {
        mean[x] = cv::Vec3b(0, 0, 0);
        sigma[x] = 0.0f;
        valid[x] = 0;
        continue;
      }
      double variance = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double mu = s[x][c] / n[x];
        mean[x][c] = cv::saturate_cast<uchar>(mu);
        // Unbiased, and never negative from rounding.
        variance += std::max(0.0, (q[x][c] - n[x] * mu * mu) / (n[x] - 1.0));
      }
      sigma[x] = static_cast<float>(std::sqrt(variance));
      valid[x] = 255;
    }
  }
  return m;
}

}  // namespace omni_vision
