#pragma once
// The FFT sees the image as periodic; mirroring it into a margin moves the wrap-around
// seam away from the image so the band filters do not ring at its edges.
namespace wt {

// Margin on each side, in pixels, before rounding the padded size up to a fast FFT size.
inline constexpr int kMirrorMargin = 16;

// Smallest n' >= n whose only prime factors are 2, 3, 5 and 7 (FFTW's fast codelets).
int fast_fft_size(int n);
// Padded size for an image side: fast_fft_size(n + 2 * margin).
inline int padded_size(int n) { return fast_fft_size(n + 2 * kMirrorMargin); }

// Source index of padded position p (image starts at kMirrorMargin): half-sample
// symmetric reflection, repeated as often as needed (a 1-pixel image pads to a constant).
int mirror_index(int p, int n);

}  // namespace wt
