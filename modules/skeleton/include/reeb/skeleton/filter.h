#pragma once
/// \file
/// One-dimensional signal processing of the control skeleton (thesis §6.2.2):
/// resampling of the contour measure g on a uniform grid of the geodesic
/// function f_I, the ideal low-pass filter of eq. 6.5-6.6 (FFTW), and the
/// detection of constrictions as negative local minima of the filtered signal.

#include <cstddef>
#include <map>
#include <memory>
#include <vector>

namespace reeb::skeleton {

/// A signal sampled on the uniform grid x_i = start + i * step, i = 0..n-1.
struct UniformSignal {
  double start = 0;            ///< position of the first sample (f_I units)
  double step = 0;             ///< grid spacing (f_I units); 0 when there is a single sample
  std::vector<double> values;  ///< the samples
  /// Position of sample i.
  double position(std::size_t i) const { return start + step * static_cast<double>(i); }
  /// Extent covered by the samples: (n - 1) * step.
  double length() const { return values.empty() ? 0.0 : step * static_cast<double>(values.size() - 1); }
};

/// Resamples the scattered samples (positions[i], values[i]) on `samples`
/// uniform points spanning [min position, max position]: every grid cell
/// takes the mean of the samples that fall in it, and empty cells are
/// linearly interpolated between their filled neighbours (box pre-filter, so
/// that dense clusters of vertices do not alias). Positions need not be
/// sorted. Non-finite values are ignored. O(n + samples).
/// Throws InvalidInputError when the sizes differ or samples < 1.
UniformSignal resample_uniform(const std::vector<double>& positions, const std::vector<double>& values,
                               std::size_t samples);

/// resample_uniform of an arc's contour measure at a density of `samples_per_unit`
/// samples per unit of position: round((max - min position) * samples_per_unit)
/// samples, clamped to [1, positions.size()], rounded up to a power of two when
/// at least 3 (few distinct FFTW plans: planning dominates on small arcs). The
/// grid used by the skeleton's constrictions and the motion module's elastic
/// contours. O(n + samples). Throws as resample_uniform; InvalidInputError
/// when samples_per_unit is not > 0.
UniformSignal resample_arc(const std::vector<double>& positions, const std::vector<double>& values,
                           double samples_per_unit);

/// The ideal low-pass filter of thesis eq. 6.5-6.6: keeps the frequencies
/// <= cutoff, in cycles per unit of position (f_I units, so the cut-off
/// means the same on every arc whatever its length), removes the others.
///
/// The transform is the DFT of the even (mirror) extension of the signal,
/// computed as a DCT-II / DCT-III pair (FFTW's REDFT10 / REDFT01): the
/// plain DFT of a non-periodic arc signal would wrap its two ends together
/// and create a false step. With n samples of spacing h, coefficient k of
/// the DCT has frequency k / (2 n h) cycles per unit, so the filter keeps
/// k <= 2 n h * cutoff. A signal of fewer than 3 samples, or with step 0, is
/// returned as is (too short to hold an interior minimum); a cut-off below
/// 1 / (2 n h) leaves only the mean (hence no minimum).
///
/// Power-of-two lengths up to 1024 (every arc that resample_arc makes at the
/// default 512 samples per unit) use the filter's own radix-2 DCT, which
/// needs no planning: FFTW's first plan in a process costs ~1 ms CPU and each
/// further one ~0.15 ms, about 2 ms for a small mesh's few lengths, against
/// microseconds of transform. Other lengths use FFTW (FFTW_ESTIMATE). Both
/// agree with the DCT's definition to 1e-12 (tests/skeleton/test_filter.cpp).
/// The class caches the set-up per signal length (created on first use), so
/// filtering many arcs costs O(n log n) each. Not thread-safe; use one filter
/// per thread.
class LowPassFilter {
 public:
  LowPassFilter();
  ~LowPassFilter();
  LowPassFilter(const LowPassFilter&) = delete;
  LowPassFilter& operator=(const LowPassFilter&) = delete;

  /// Filtered copy of `signal` (same grid). Throws InvalidInputError when cutoff < 0 or is NaN.
  UniformSignal apply(const UniformSignal& signal, double cutoff);

  /// Gaussian low-pass on the same transform (beyond the thesis): coefficient
  /// k of frequency nu is multiplied by exp(-nu^2 / (2 cutoff^2)), i.e. a
  /// Gaussian of sigma = 1 / (2 pi cutoff) in position. Unlike the ideal
  /// filter it does not ring, so it creates no new minima next to a deep dip.
  /// Same conventions and errors as apply().
  UniformSignal apply_gaussian(const UniformSignal& signal, double cutoff);

 private:
  UniformSignal filter(const UniformSignal& signal, double cutoff, bool gaussian);
  struct Plans;
  std::map<std::size_t, std::unique_ptr<Plans>> plans_;
};

/// One-call form of LowPassFilter::apply (plans for this length only).
UniformSignal low_pass(const UniformSignal& signal, double cutoff);

/// Indices of the constrictions of a filtered signal (thesis §6.2.2):
/// interior strict local minima with a negative value (a plateau counts once,
/// at its middle), thinned so that any two kept minima are at least `delta`
/// apart in position: candidates are taken by increasing value (deepest
/// first) and kept when no kept one lies closer than `delta`. The first and
/// last samples are never constrictions (they are the arc's end nodes).
/// Returned in increasing position. O(n log n).
std::vector<std::size_t> negative_minima(const UniformSignal& filtered, double delta);

/// Depth of the interior sample i of `signal` below its surroundings: the
/// smaller of the two maxima of the signal over [x_i - window, x_i) and
/// (x_i, x_i + window] (clipped to the signal), minus signal[i]. Positive at
/// a dip, <= 0 on a ramp or a bump. O(window / step).
double dip_depth(const UniformSignal& signal, std::size_t i, double window);

/// Topological prominence of the interior local minimum i of `values`: the
/// smaller of the highest values met walking left and right from i until a
/// value below values[i] (or the signal's end), minus values[i]. Unlike
/// dip_depth it needs no window. O(n).
double prominence(const std::vector<double>& values, std::size_t i);

/// Beyond the thesis (Hetroy's constriction, thesis §6.1: a locally shortest
/// closed curve): the interior strict local minima of the smoothed contour
/// perimeter `perimeter` whose prominence is at least `relative` times their
/// perimeter, thinned shortest first to be at least `delta` apart. Returned in
/// increasing position. O(n^2) worst case (prominence walks), O(n log n) in
/// practice on a smooth signal with few minima.
std::vector<std::size_t> shortest_contour_minima(const UniformSignal& perimeter, double delta, double relative);

/// Depth of sample i of `signal` below its chord over +-window (f_I): the mean
/// of the signal, linearly interpolated, at x_i - window and x_i + window,
/// minus signal[i]. Positive where the profile is locally convex (a limb whose
/// taper pauses), 0 on a linear taper. NaN when x_i +- window leaves the
/// signal. O(1).
double chord_depth(const UniformSignal& signal, std::size_t i, double window);

/// Beyond the thesis (ninth session, SkeletonParams::section_taper): as
/// shortest_contour_minima(signal, delta, relative), and also, when
/// taper_relative > 0, the strict local maxima of chord_depth(signal, ., window)
/// within the samples [lo, hi] (both chord ends inside too) whose depth reaches
/// taper_relative times the signal there: the joints of a tapering limb, where
/// the girth stops falling for a while without rising again (no local minimum).
/// Both kinds are thinned together, lowest value first, to be at least `delta`
/// apart. Returned in increasing position. taper_relative <= 0 gives exactly
/// shortest_contour_minima.
std::vector<std::size_t> girth_minima(const UniformSignal& signal, double delta, double relative, double taper_relative,
                                      double window, std::size_t lo, std::size_t hi);

/// Beyond the thesis (SkeletonParams::section_open_end): whether sample `lo` of `signal`, the first measured
/// section next to a saddle, is a one-sided minimum: walking up from it, the signal rises by at least
/// `relative` x signal[lo] before it first falls `relative` x signal[lo] below it (or reaches `hi`). A
/// limb whose girth only falls towards the body until the measured band ends (a neck on its plateau) has
/// its narrowest part there. O(hi - lo).
bool open_end_minimum(const UniformSignal& signal, std::size_t lo, std::size_t hi, double relative);

/// Constrictions of a contour measure: the negative interior strict local
/// minima of the ideally filtered `filtered` (thesis §6.2.2, as
/// negative_minima), plus, when min_depth > 0, the interior strict local
/// minima of the Gaussian-filtered `smooth` (same grid) whose
/// dip_depth(smooth, ·, window) is at least min_depth, whatever their sign
/// (beyond the thesis: on smooth meshes the curvature index of a neck is
/// positive, see docs/skeleton.md; the ideal filter's ringing next to a deep
/// dip would make false dips, hence the Gaussian). Both kinds are thinned
/// together, lowest `filtered` value first, to be at least `delta` apart.
/// Beyond the thesis, `min_persistence` > 0 also drops the negative minima
/// of `filtered` whose dip_depth(filtered, ·, window) is below it (shallow
/// noise ripples just under 0; 0 = every negative minimum, the thesis).
/// Returned in increasing position. O(n log n + n window / step).
/// Throws InvalidInputError when the two signals differ in length.
std::vector<std::size_t> constriction_minima(const UniformSignal& filtered, const UniformSignal& smooth, double delta,
                                             double min_depth, double window, double min_persistence = 0.0);

}  // namespace reeb::skeleton
