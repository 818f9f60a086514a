#include "reeb/skeleton/filter.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "reeb/mesh/errors.h"

namespace reeb::skeleton {

UniformSignal resample_uniform(const std::vector<double>& positions, const std::vector<double>& values,
                               std::size_t samples) {
  if (positions.size() != values.size())
    throw InvalidInputError("resample_uniform: " + std::to_string(positions.size()) + " positions but " +
                            std::to_string(values.size()) + " values");
  if (samples < 1) throw InvalidInputError("resample_uniform: needs at least one sample");
  UniformSignal out;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (std::isfinite(positions[i]) && std::isfinite(values[i])) {
      lo = std::min(lo, positions[i]);
      hi = std::max(hi, positions[i]);
    }
  if (!(lo <= hi)) return out;  // no usable sample
  out.start = lo;
  if (hi <= lo || samples == 1) {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < positions.size(); ++i)
      if (std::isfinite(positions[i]) && std::isfinite(values[i])) sum += values[i], ++n;
    out.values.assign(1, sum / static_cast<double>(n));
    return out;
  }
  out.step = (hi - lo) / static_cast<double>(samples - 1);
  std::vector<double> sum(samples, 0.0);
  std::vector<int> count(samples, 0);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!std::isfinite(positions[i]) || !std::isfinite(values[i])) continue;
    auto c = static_cast<std::size_t>(std::lround((positions[i] - lo) / out.step));
    c = std::min(c, samples - 1);
    sum[c] += values[i];
    ++count[c];
  }
  out.values.assign(samples, 0.0);
  // Fill cells with their mean; interpolate empty runs between filled cells.
  long last = -1;
  for (std::size_t c = 0; c < samples; ++c) {
    if (count[c] == 0) continue;
    out.values[c] = sum[c] / count[c];
    if (last < 0) {
      for (std::size_t e = 0; e < c; ++e) out.values[e] = out.values[c];
    } else {
      for (std::size_t e = static_cast<std::size_t>(last) + 1; e < c; ++e) {
        double t = static_cast<double>(e - last) / static_cast<double>(c - last);
        out.values[e] = (1 - t) * out.values[last] + t * out.values[c];
      }
    }
    last = static_cast<long>(c);
  }
  for (std::size_t e = static_cast<std::size_t>(last) + 1; e < samples; ++e) out.values[e] = out.values[last];
  return out;
}

struct LowPassFilter::Plans {
  std::size_t n;
  double* in;
  double* out;
  fftw_plan forward;   // REDFT10 (DCT-II)
  fftw_plan backward;  // REDFT01 (DCT-III), inverse up to a factor 2n
  explicit Plans(std::size_t size) : n(size) {
    in = fftw_alloc_real(n);
    out = fftw_alloc_real(n);
    int len = static_cast<int>(n);
    forward = fftw_plan_r2r_1d(len, in, out, FFTW_REDFT10, FFTW_ESTIMATE);
    backward = fftw_plan_r2r_1d(len, out, in, FFTW_REDFT01, FFTW_ESTIMATE);
    if (!forward || !backward || !in || !out) {
      release();
      throw ComputationError("LowPassFilter: FFTW could not plan a transform of length " + std::to_string(n));
    }
  }
  ~Plans() { release(); }
  void release() {
    if (forward) fftw_destroy_plan(forward);
    if (backward) fftw_destroy_plan(backward);
    if (in) fftw_free(in);
    if (out) fftw_free(out);
    forward = backward = nullptr;
    in = out = nullptr;
  }
};

LowPassFilter::LowPassFilter() = default;
LowPassFilter::~LowPassFilter() = default;

UniformSignal LowPassFilter::apply(const UniformSignal& signal, double cutoff) {
  if (!(cutoff >= 0)) throw InvalidInputError("low-pass filter: the cut-off frequency must be >= 0");
  const std::size_t n = signal.values.size();
  if (n < 3 || !(signal.step > 0)) return signal;
  auto& slot = plans_[n];
  if (!slot) slot = std::make_unique<Plans>(n);
  Plans& p = *slot;
  std::copy(signal.values.begin(), signal.values.end(), p.in);
  fftw_execute(p.forward);
  // Coefficient k has frequency k / (2 n h); keep k <= 2 n h cutoff.
  const double kmax = 2.0 * static_cast<double>(n) * signal.step * cutoff;
  for (std::size_t k = 1; k < n; ++k)
    if (static_cast<double>(k) > kmax + 1e-9) p.out[k] = 0.0;
  fftw_execute(p.backward);
  UniformSignal out = signal;
  const double scale = 1.0 / (2.0 * static_cast<double>(n));
  for (std::size_t i = 0; i < n; ++i) out.values[i] = p.in[i] * scale;
  return out;
}

UniformSignal low_pass(const UniformSignal& signal, double cutoff) {
  LowPassFilter filter;
  return filter.apply(signal, cutoff);
}

std::vector<std::size_t> negative_minima(const UniformSignal& filtered, double delta) {
  const auto& g = filtered.values;
  const std::size_t n = g.size();
  std::vector<std::size_t> candidates;
  if (n < 3) return candidates;
  // Relative tolerance so that round-off ripples of a flat signal are no minima.
  double scale = 0;
  for (double x : g) scale = std::max(scale, std::abs(x));
  const double tol = 1e-12 * std::max(scale, 1e-300);
  std::size_t i = 1;
  while (i + 1 < n) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(g[j + 1] - g[i]) <= tol) ++j;  // plateau [i, j]
    if (j + 1 < n && g[i - 1] > g[i] + tol && g[j + 1] > g[i] + tol && g[i] < -tol)
      candidates.push_back((i + j) / 2);
    i = j + 1;
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](std::size_t a, std::size_t b) { return g[a] < g[b]; });
  std::vector<std::size_t> kept;
  for (std::size_t c : candidates) {
    bool ok = true;
    for (std::size_t k : kept)
      if (std::abs(filtered.position(c) - filtered.position(k)) < delta) {
        ok = false;
        break;
      }
    if (ok) kept.push_back(c);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

}  // namespace reeb::skeleton
