// SPDX-License-Identifier: LGPL-2.1-or-later

#include "time-offset.hpp"

#include <algorithm>
#include <cmath>

namespace reldisp {

namespace {

// Ten seconds of one object at 30 frames per second.
constexpr size_t kWindow = 300;
constexpr uint32_t kMinimumSamples = 150;
// The speeds must spread this much within objects (rms, px/s) for the
// slope to mean anything: an object walking toward the cameras says
// nothing about the offset.
constexpr double kMinimumSpeedSpread = 40.0;
// Known when it is this certain (s).
constexpr double kMaximumStandardError = 1.5e-3;
// Residuals beyond this many robust deviations (or 1 px) are a mismatched
// extremity, not timing: left out of the second fit.
constexpr double kOutlierDeviations = 3.0;
// A track measured again after this long (s) may be following another
// mover by now: a track carried through frames of two movers in one
// region, one-sided or refused, can come out of them on the one behind,
// at another depth and speed, which would read as an offset.
constexpr double kLongestGap = 0.5;
// The stretches remembered: beyond, the longest unseen is forgotten.
constexpr size_t kMostStretches = 64;

}  // namespace

void TimeOffsetEstimator::reset() {
  ring_.clear();
  stretches_.clear();
  next_stretch_ = 0;
  next_ = 0;
  samples_ = 0;
  estimate_ = {false, 0.0, 0.0, 0};
}

uint32_t TimeOffsetEstimator::stretch_of(uint32_t track, double time) {
  auto it =
      std::find_if(stretches_.begin(), stretches_.end(),
                   [track](const Stretch &s) { return s.track == track; });
  if (it == stretches_.end()) {
    if (stretches_.size() >= kMostStretches)
      stretches_.erase(std::min_element(stretches_.begin(), stretches_.end(),
                                        [](const Stretch &a, const Stretch &b) {
                                          return a.last_time < b.last_time;
                                        }));
    stretches_.push_back({track, next_stretch_++, time});
    return stretches_.back().id;
  }
  if (!(std::fabs(time - it->last_time) <= kLongestGap))
    it->id = next_stretch_++;
  it->last_time = time;
  return it->id;
}

void TimeOffsetEstimator::add(uint32_t track, double time, double speed,
                              double raw_disparity, double timestamp_skew) {
  if (!std::isfinite(speed) || !std::isfinite(raw_disparity)) return;
  // raw = true - speed * (timestamp_skew + offset): with the timestamps'
  // part taken out, the slope on speed is -offset.
  const Sample s{stretch_of(track, time), speed,
                 raw_disparity + speed * timestamp_skew};
  if (ring_.size() < kWindow) {
    ring_.push_back(s);
  } else {
    ring_[next_] = s;
  }
  next_ = (next_ + 1) % kWindow;
  samples_++;
}

void TimeOffsetEstimator::refit() {
  estimate_.samples = samples_;
  estimate_.known = false;
  if (ring_.size() < kMinimumSamples) return;

  // Least squares of disparity on speed with an intercept per stretch, over
  // the samples kept; residuals[i] is each sample's, kept or not.
  std::vector<char> keep(ring_.size(), 1);
  std::vector<double> residuals(ring_.size());
  struct Fit {
    double slope, sxx, residual2;
    size_t n;
  };
  auto fit = [&]() {
    struct Mean {
      uint32_t stretch;
      double speed, disparity;
      size_t n;
    };
    std::vector<Mean> means;
    auto mean_of = [&means](uint32_t stretch) -> Mean & {
      for (Mean &m : means)
        if (m.stretch == stretch) return m;
      means.push_back({stretch, 0.0, 0.0, 0});
      return means.back();
    };
    for (size_t i = 0; i < ring_.size(); i++) {
      if (!keep[i]) continue;
      Mean &m = mean_of(ring_[i].stretch);
      m.speed += ring_[i].speed;
      m.disparity += ring_[i].disparity;
      m.n++;
    }
    for (Mean &m : means) {
      m.speed /= std::max<size_t>(1, m.n);
      m.disparity /= std::max<size_t>(1, m.n);
    }
    Fit f{0.0, 0.0, 0.0, 0};
    double sxy = 0.0;
    for (size_t i = 0; i < ring_.size(); i++) {
      if (!keep[i]) continue;
      const Mean &m = mean_of(ring_[i].stretch);
      const double v = ring_[i].speed - m.speed;
      sxy += v * (ring_[i].disparity - m.disparity);
      f.sxx += v * v;
      f.n++;
    }
    f.slope = f.sxx > 0.0 ? sxy / f.sxx : 0.0;
    for (size_t i = 0; i < ring_.size(); i++) {
      const Mean &m = mean_of(ring_[i].stretch);
      residuals[i] = (ring_[i].disparity - m.disparity) -
                     f.slope * (ring_[i].speed - m.speed);
      if (keep[i]) f.residual2 += residuals[i] * residuals[i];
    }
    return f;
  };

  Fit f = fit();
  if (f.n < 3) return;
  // Once more without the first fit's outliers.
  const double limit =
      std::max(1.0, kOutlierDeviations * std::sqrt(f.residual2 / (f.n - 2)));
  for (size_t i = 0; i < ring_.size(); i++)
    keep[i] = std::fabs(residuals[i]) <= limit;
  f = fit();
  if (f.n < kMinimumSamples / 2 || f.sxx <= 0.0) return;
  const double spread = std::sqrt(f.sxx / f.n);
  const double sigma2 = f.residual2 / static_cast<double>(f.n - 2);
  estimate_.offset = -f.slope;
  estimate_.standard_error = std::sqrt(sigma2 / f.sxx);
  estimate_.known = spread >= kMinimumSpeedSpread &&
                    estimate_.standard_error <= kMaximumStandardError;
}

}  // namespace reldisp
