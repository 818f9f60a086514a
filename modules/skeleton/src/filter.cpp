#include "reeb/skeleton/filter.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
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

UniformSignal resample_arc(const std::vector<double>& positions, const std::vector<double>& values,
                           double samples_per_unit) {
  if (!(samples_per_unit > 0)) throw InvalidInputError("resample_arc: samples_per_unit must be > 0");
  if (positions.empty()) return resample_uniform(positions, values, 1);
  const auto mm = std::minmax_element(positions.begin(), positions.end());
  auto samples = static_cast<std::size_t>(std::lround((*mm.second - *mm.first) * samples_per_unit));
  samples = std::clamp<std::size_t>(samples, 1, positions.size());
  std::size_t pow2 = 1;
  while (pow2 < samples) pow2 <<= 1;
  return resample_uniform(positions, values, samples >= 3 ? pow2 : samples);
}

namespace {

// Signals up to this length (every arc at the default 512 samples per unit of
// f_I: resample_arc makes at most that many) use the transform below instead
// of FFTW: FFTW's planner costs ~1 ms CPU on its first call (registering its
// codelets) and ~0.15 ms per FFTW_ESTIMATE plan of length 512, against ~5 us
// for executing one, and a process filters only a few lengths once.
constexpr std::size_t kOwnMaxLength = 1024;

// DCT-II (FFTW's REDFT10 scaling, Y_k = 2 sum_j x_j cos(pi k (2j+1) / 2n)) and
// its exact inverse through one complex FFT of the same length n, a power of
// two (Makhoul 1980: v_j = x_2j, v_(n-1-j) = x_(2j+1); Y_k = 2 Re(e^(-i pi k / 2n) V_k)).
class Dct {
 public:
  explicit Dct(std::size_t n) : n_(n), twiddle_(n / 2), shift_(n), rev_(n), buf_(n) {
    const double pi = std::acos(-1.0);
    for (std::size_t k = 0; k < n / 2; ++k)
      twiddle_[k] = std::polar(1.0, -2 * pi * static_cast<double>(k) / static_cast<double>(n));
    for (std::size_t k = 0; k < n; ++k)
      shift_[k] = std::polar(1.0, -pi * static_cast<double>(k) / (2.0 * static_cast<double>(n)));
    std::size_t bits = 0;
    while ((std::size_t{1} << bits) < n) ++bits;
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t r = 0;
      for (std::size_t b = 0; b < bits; ++b)
        if (i & (std::size_t{1} << b)) r |= std::size_t{1} << (bits - 1 - b);
      rev_[i] = r;
    }
  }

  // out = DCT-II of in (n values each).
  void forward(const double* in, double* out) {
    const std::size_t h = n_ / 2;
    for (std::size_t j = 0; j < h; ++j) {
      buf_[j] = in[2 * j];
      buf_[n_ - 1 - j] = in[2 * j + 1];
    }
    fft();
    for (std::size_t k = 0; k < n_; ++k) out[k] = 2 * (shift_[k] * buf_[k]).real();
  }

  // out = the signal whose DCT-II is in (FFTW's REDFT01 divided by 2n).
  void inverse(const double* in, double* out) {
    for (std::size_t k = 0; k < n_; ++k) {
      const std::complex<double> z(in[k], k == 0 ? 0.0 : -in[n_ - k]);
      // V_k = conj(shift_k) z / 2; the FFT of conj(V) gives n conj(v).
      buf_[k] = std::conj(std::conj(shift_[k]) * z * 0.5);
    }
    fft();
    const double scale = 1.0 / static_cast<double>(n_);
    const std::size_t h = n_ / 2;
    for (std::size_t j = 0; j < h; ++j) {
      out[2 * j] = buf_[j].real() * scale;
      out[2 * j + 1] = buf_[n_ - 1 - j].real() * scale;
    }
  }

 private:
  // In-place radix-2 decimation-in-time FFT of buf_ (forward sign).
  void fft() {
    for (std::size_t i = 0; i < n_; ++i)
      if (i < rev_[i]) std::swap(buf_[i], buf_[rev_[i]]);
    for (std::size_t len = 2; len <= n_; len <<= 1) {
      const std::size_t half = len / 2, stride = n_ / len;
      for (std::size_t i = 0; i < n_; i += len)
        for (std::size_t j = 0; j < half; ++j) {
          const std::complex<double> t = twiddle_[j * stride] * buf_[i + j + half];
          buf_[i + j + half] = buf_[i + j] - t;
          buf_[i + j] += t;
        }
    }
  }

  std::size_t n_;
  std::vector<std::complex<double>> twiddle_, shift_;
  std::vector<std::size_t> rev_;
  std::vector<std::complex<double>> buf_;
};

bool power_of_two(std::size_t n) { return n >= 2 && (n & (n - 1)) == 0; }

}  // namespace

struct LowPassFilter::Plans {
  std::size_t n;
  double* in = nullptr;
  double* out = nullptr;
  fftw_plan forward = nullptr;   // REDFT10 (DCT-II)
  fftw_plan backward = nullptr;  // REDFT01 (DCT-III), inverse up to a factor 2n
  std::unique_ptr<Dct> dct;      // instead of the two plans for short power-of-two lengths
  explicit Plans(std::size_t size) : n(size) {
    in = fftw_alloc_real(n);
    out = fftw_alloc_real(n);
    if (!in || !out) {
      release();
      throw ComputationError("LowPassFilter: could not allocate a transform of length " + std::to_string(n));
    }
    if (power_of_two(n) && n <= kOwnMaxLength) {
      dct = std::make_unique<Dct>(n);
      return;
    }
    int len = static_cast<int>(n);
    forward = fftw_plan_r2r_1d(len, in, out, FFTW_REDFT10, FFTW_ESTIMATE);
    backward = fftw_plan_r2r_1d(len, out, in, FFTW_REDFT01, FFTW_ESTIMATE);
    if (!forward || !backward) {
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
  return filter(signal, cutoff, false);
}

UniformSignal LowPassFilter::apply_gaussian(const UniformSignal& signal, double cutoff) {
  return filter(signal, cutoff, true);
}

UniformSignal LowPassFilter::filter(const UniformSignal& signal, double cutoff, bool gaussian) {
  if (!(cutoff >= 0)) throw InvalidInputError("low-pass filter: the cut-off frequency must be >= 0");
  const std::size_t n = signal.values.size();
  if (n < 3 || !(signal.step > 0)) return signal;
  auto& slot = plans_[n];
  if (!slot) slot = std::make_unique<Plans>(n);
  Plans& p = *slot;
  std::copy(signal.values.begin(), signal.values.end(), p.in);
  if (p.dct) p.dct->forward(p.in, p.out);
  else fftw_execute(p.forward);
  // Coefficient k has frequency k / (2 n h); keep k <= 2 n h cutoff.
  const double kmax = 2.0 * static_cast<double>(n) * signal.step * cutoff;
  if (gaussian) {
    // exp(-nu^2 / (2 cutoff^2)) with nu = k / (2 n h): exp(-(k / kmax)^2 / 2).
    for (std::size_t k = 1; k < n; ++k) {
      const double r = kmax > 0 ? static_cast<double>(k) / kmax : INFINITY;
      p.out[k] *= r > 40 ? 0.0 : std::exp(-0.5 * r * r);
    }
  } else {
    for (std::size_t k = 1; k < n; ++k)
      if (static_cast<double>(k) > kmax + 1e-9) p.out[k] = 0.0;
  }
  UniformSignal out = signal;
  if (p.dct) {
    p.dct->inverse(p.out, out.values.data());
    return out;
  }
  fftw_execute(p.backward);
  const double scale = 1.0 / (2.0 * static_cast<double>(n));
  for (std::size_t i = 0; i < n; ++i) out.values[i] = p.in[i] * scale;
  return out;
}

UniformSignal low_pass(const UniformSignal& signal, double cutoff) {
  LowPassFilter filter;
  return filter.apply(signal, cutoff);
}

double dip_depth(const UniformSignal& signal, std::size_t i, double window) {
  const auto& g = signal.values;
  const std::size_t n = g.size();
  if (i == 0 || i + 1 >= n) return 0.0;
  const auto w = static_cast<std::size_t>(signal.step > 0 ? std::floor(window / signal.step + 1e-9) : 0.0);
  const std::size_t span = std::max<std::size_t>(w, 1);
  double left = -INFINITY, right = -INFINITY;
  for (std::size_t k = i - std::min(span, i); k < i; ++k) left = std::max(left, g[k]);
  for (std::size_t k = i + 1; k <= std::min(i + span, n - 1); ++k) right = std::max(right, g[k]);
  return std::min(left, right) - g[i];
}

namespace {

/// Interior strict local minima of g (a plateau counts once, at its middle).
template <class Keep>
void strict_minima(const std::vector<double>& g, Keep&& keep) {
  const std::size_t n = g.size();
  if (n < 3) return;
  // Relative tolerance so that round-off ripples of a flat signal are no minima.
  double scale = 0;
  for (double x : g) scale = std::max(scale, std::abs(x));
  const double tol = 1e-12 * std::max(scale, 1e-300);
  std::size_t i = 1;
  while (i + 1 < n) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(g[j + 1] - g[i]) <= tol) ++j;  // plateau [i, j]
    if (j + 1 < n && g[i - 1] > g[i] + tol && g[j + 1] > g[i] + tol) keep((i + j) / 2, tol);
    i = j + 1;
  }
}

}  // namespace

std::vector<std::size_t> constriction_minima(const UniformSignal& filtered, const UniformSignal& smooth, double delta,
                                             double min_depth, double window, double min_persistence) {
  const auto& g = filtered.values;
  if (min_depth > 0 && smooth.values.size() != g.size())
    throw InvalidInputError("constriction_minima: the two signals have " + std::to_string(g.size()) + " and " +
                            std::to_string(smooth.values.size()) + " samples");
  std::vector<std::size_t> candidates;
  strict_minima(g, [&](std::size_t i, double tol) {
    if (g[i] < -tol && (min_persistence <= 0 || dip_depth(filtered, i, window) >= min_persistence)) candidates.push_back(i);
  });
  if (min_depth > 0)
    strict_minima(smooth.values, [&](std::size_t i, double) {
      if (dip_depth(smooth, i, window) >= min_depth) candidates.push_back(i);
    });
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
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

double prominence(const std::vector<double>& g, std::size_t i) {
  if (i >= g.size()) throw InvalidInputError("prominence: index out of range");
  double left = g[i], right = g[i];
  for (std::size_t k = i; k-- > 0;) {
    if (g[k] < g[i]) break;
    left = std::max(left, g[k]);
  }
  for (std::size_t k = i + 1; k < g.size(); ++k) {
    if (g[k] < g[i]) break;
    right = std::max(right, g[k]);
  }
  return std::min(left, right) - g[i];
}

std::vector<std::size_t> shortest_contour_minima(const UniformSignal& perimeter, double delta, double relative) {
  return girth_minima(perimeter, delta, relative, 0.0, 0.0, 0, 0);
}

double chord_depth(const UniformSignal& signal, std::size_t i, double window) {
  const auto& q = signal.values;
  if (i >= q.size()) throw InvalidInputError("chord_depth: index out of range");
  if (!(signal.step > 0) || !(window > 0)) return NAN;
  const double t = window / signal.step;  // samples
  const double a = static_cast<double>(i) - t, b = static_cast<double>(i) + t;
  const double last = static_cast<double>(q.size() - 1);
  if (a < 0 || b > last) return NAN;
  auto at = [&](double u) {
    const auto k = std::min(static_cast<std::size_t>(u), q.size() - 2);
    const double f = u - static_cast<double>(k);
    return (1 - f) * q[k] + f * q[k + 1];
  };
  return 0.5 * (at(a) + at(b)) - q[i];
}

std::vector<std::size_t> girth_minima(const UniformSignal& perimeter, double delta, double relative, double taper_relative,
                                      double window, std::size_t lo, std::size_t hi) {
  const auto& q = perimeter.values;
  std::vector<std::size_t> candidates;
  strict_minima(q, [&](std::size_t i, double) {
    if (q[i] > 0 && prominence(q, i) >= relative * q[i]) candidates.push_back(i);
  });
  if (taper_relative > 0 && window > 0 && q.size() >= 3) {
    hi = std::min(hi, q.size() - 1);
    std::vector<double> d(q.size(), NAN);
    for (std::size_t i = lo; i <= hi; ++i) {
      const double t = window / perimeter.step;
      if (static_cast<double>(i) - t < static_cast<double>(lo) || static_cast<double>(i) + t > static_cast<double>(hi)) continue;
      d[i] = chord_depth(perimeter, i, window);
    }
    for (std::size_t i = 1; i + 1 < q.size(); ++i)
      if (std::isfinite(d[i]) && std::isfinite(d[i - 1]) && std::isfinite(d[i + 1]) && d[i] > d[i - 1] && d[i] >= d[i + 1] &&
          q[i] > 0 && d[i] >= taper_relative * q[i])
        candidates.push_back(i);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) { return q[a] < q[b]; });
  std::vector<std::size_t> kept;
  for (std::size_t c : candidates) {
    bool ok = true;
    for (std::size_t k : kept) ok = ok && std::abs(perimeter.position(c) - perimeter.position(k)) >= delta;
    if (ok) kept.push_back(c);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

bool open_end_minimum(const UniformSignal& signal, std::size_t lo, std::size_t hi, double relative) {
  const auto& q = signal.values;
  if (q.empty() || lo >= hi || hi >= q.size() || !(q[lo] > 0)) return false;
  double top = q[lo];
  for (std::size_t i = lo + 1; i <= hi; ++i) {
    if (q[i] < (1 - relative) * q[lo]) break;
    top = std::max(top, q[i]);
  }
  return top - q[lo] >= relative * q[lo];
}

std::vector<std::size_t> negative_minima(const UniformSignal& filtered, double delta) {
  return constriction_minima(filtered, filtered, delta, 0.0, 0.0);
}

}  // namespace reeb::skeleton
