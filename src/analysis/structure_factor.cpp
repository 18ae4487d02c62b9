#include "analysis/structure_factor.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

#include "analysis/folded_positions.hpp"

namespace edbd::analysis {

// ---------------------------------------------------------------------------------------------
// Wave-vector bins
// ---------------------------------------------------------------------------------------------

KBinning::KBinning(double box_edge, double k_max, double bin_width)
    : edge_(box_edge), unit_(2.0 * pi / box_edge), width_(bin_width) {
  if (!(bin_width > 0.0) || !std::isfinite(bin_width) || !(k_max > 0.0) || !std::isfinite(k_max))
    throw std::invalid_argument("S(k): k_max and bin width must be positive and finite");
  bins_ = static_cast<int>(std::floor(k_max / bin_width * (1.0 + 1e-9)));
  if (bins_ < 1) throw std::invalid_argument("S(k): k_max must hold at least one bin");
  n_max_ = static_cast<int>(std::floor(this->k_max() / unit_));
}

int KBinning::bin_of(long n2) const {
  if (n2 <= 0) return -1;
  const double k = unit_ * std::sqrt(static_cast<double>(n2));
  const auto b = static_cast<long>(k / width_);
  return b < bins_ ? static_cast<int>(b) : -1;
}

const KBinning& StructureFactorBins::begin_frame(const Box& box) {
  if (!binning_) {
    binning_ = std::make_unique<KBinning>(box.edge, k_max_, width_);
    const auto nb = static_cast<std::size_t>(binning_->bins());
    frame_sum_.assign(nb, 0.0), sum_.assign(nb, 0.0), sum2_.assign(nb, 0.0), k_sum_.assign(nb, 0.0);
    count_.assign(nb, 0);
  } else if (std::abs(box.edge - binning_->box_edge()) > 1e-12 * binning_->box_edge()) {
    throw std::invalid_argument("S(k): all frames must have the same box edge");
  }
  return *binning_;
}

void StructureFactorBins::end_frame() {
  for (std::size_t b = 0; b < frame_sum_.size(); ++b) {
    if (count_[b] > 0) {
      const double m = frame_sum_[b] / static_cast<double>(count_[b]);
      sum_[b] += m;
      sum2_[b] += m * m;
    }
    frame_sum_[b] = 0.0;
  }
  ++frames_;
}

StructureFactorResult StructureFactorBins::result() const {
  StructureFactorResult r;
  r.frames = frames_;
  if (!binning_) return r;
  const std::size_t nb = sum_.size();
  const double F = static_cast<double>(frames_);
  r.k_lo.resize(nb), r.k_hi.resize(nb), r.k_mean.resize(nb), r.S.resize(nb), r.S_error.resize(nb);
  r.count = count_;
  for (std::size_t b = 0; b < nb; ++b) {
    r.k_lo[b] = width_ * static_cast<double>(b);
    r.k_hi[b] = width_ * static_cast<double>(b + 1);
    const double c = static_cast<double>(count_[b]);
    r.k_mean[b] = c > 0 ? binning_->unit() * k_sum_[b] / c : 0.5 * (r.k_lo[b] + r.k_hi[b]);
    const double m = frames_ > 0 ? sum_[b] / F : 0.0;
    r.S[b] = m;
    r.S_error[b] = frames_ > 1 ? std::sqrt(std::max(0.0, sum2_[b] / F - m * m) / (F - 1.0)) : 0.0;
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Direct sum
// ---------------------------------------------------------------------------------------------

void DirectStructureFactor::add_frame(const std::vector<Vec3>& positions, const Box& box) {
  const KBinning& kb = begin_frame(box);
  const std::size_t n = positions.size();
  if (n == 0) throw std::invalid_argument("S(k): empty frame");
  const int nm = kb.n_max();
  const auto w = static_cast<std::size_t>(nm + 1);
  std::vector<double> x, y, z;
  fold(positions, box, x, y, z);
  // exp(-i m theta_j) for m = 0 .. n_max, stored [m][j]: (cos, -sin).
  auto table = [&](const std::vector<double>& c, std::vector<double>& re, std::vector<double>& im) {
    re.resize(w * n), im.resize(w * n);
    for (std::size_t j = 0; j < n; ++j) {
      const double t = kb.unit() * c[j];
      for (std::size_t m = 0; m < w; ++m) {
        re[m * n + j] = std::cos(static_cast<double>(m) * t);
        im[m * n + j] = -std::sin(static_cast<double>(m) * t);
      }
    }
  };
  table(x, cx_, sx_), table(y, cy_, sy_), table(z, cz_, sz_);
  pre_.resize(n), pim_.resize(n);
  const double invN = 1.0 / static_cast<double>(n);
  for (int nx = -nm; nx <= nm; ++nx)
    for (int ny = -nm; ny <= nm; ++ny) {
      const long nxy = static_cast<long>(nx) * nx + static_cast<long>(ny) * ny;
      if (nxy > 0 && kb.bin_of(nxy) < 0) continue;
      const int nz0 = (ny > 0 || (ny == 0 && nx > 0)) ? 0 : 1;  // half space of n
      const std::size_t ax = static_cast<std::size_t>(std::abs(nx)) * n;
      const std::size_t ay = static_cast<std::size_t>(std::abs(ny)) * n;
      const double fx = nx < 0 ? -1.0 : 1.0, fy = ny < 0 ? -1.0 : 1.0;  // conj for negative n
      for (std::size_t j = 0; j < n; ++j) {
        const double ar = cx_[ax + j], ai = fx * sx_[ax + j];
        const double br = cy_[ay + j], bi = fy * sy_[ay + j];
        pre_[j] = ar * br - ai * bi;
        pim_[j] = ar * bi + ai * br;
      }
      for (int nz = nz0; nz <= nm; ++nz) {
        const long n2 = nxy + static_cast<long>(nz) * nz;
        const int b = kb.bin_of(n2);
        if (b < 0) {
          if (n2 > 0) break;  // |k| grows with nz
          continue;
        }
        const double* cr = cz_.data() + static_cast<std::size_t>(nz) * n;
        const double* ci = sz_.data() + static_cast<std::size_t>(nz) * n;
        double re[4] = {0, 0, 0, 0}, im[4] = {0, 0, 0, 0};
        std::size_t j = 0;
        for (; j + 4 <= n; j += 4)
          for (int u = 0; u < 4; ++u) {
            re[u] += pre_[j + u] * cr[j + u] - pim_[j + u] * ci[j + u];
            im[u] += pre_[j + u] * ci[j + u] + pim_[j + u] * cr[j + u];
          }
        for (; j < n; ++j) {
          re[0] += pre_[j] * cr[j] - pim_[j] * ci[j];
          im[0] += pre_[j] * ci[j] + pim_[j] * cr[j];
        }
        const double R = (re[0] + re[1]) + (re[2] + re[3]), I = (im[0] + im[1]) + (im[2] + im[3]);
        add(b, 2.0, (R * R + I * I) * invN, n2);
      }
    }
  end_frame();
}

std::vector<double> structure_factor_at(const std::vector<Vec3>& positions, const Box& box,
                                        const std::vector<std::array<int, 3>>& n) {
  if (positions.empty()) throw std::invalid_argument("S(k): empty frame");
  const double unit = 2.0 * pi / box.edge;
  std::vector<double> s(n.size());
  for (std::size_t v = 0; v < n.size(); ++v) {
    const Vec3 k = unit * Vec3(n[v][0], n[v][1], n[v][2]);
    double re = 0.0, im = 0.0;
    for (const auto& r : positions) {
      const double t = k.dot(box.wrap(r));
      re += std::cos(t), im -= std::sin(t);
    }
    s[v] = (re * re + im * im) / static_cast<double>(positions.size());
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// FFT estimator
// ---------------------------------------------------------------------------------------------

FftStructureFactor::FftStructureFactor(double k_max, double bin_width, FftOptions options)
    : StructureFactorBins(k_max, bin_width), options_(options) {
  if (options.grid < 8 || options.grid % 2 != 0)
    throw std::invalid_argument("S(k) FFT: grid must be even and >= 8");
  if (options.window_order < 1 || options.window_order > 7)
    throw std::invalid_argument("S(k) FFT: window order must be 1 .. 7");
  KBinning(1.0, k_max, bin_width);  // validates k_max and bin width
  m_ = static_cast<std::size_t>(options.grid);
  mc_ = m_ / 2 + 1;
  const std::size_t nr = m_ * m_ * m_, ncx = m_ * m_ * mc_;
  const int copies = options.interlace ? 2 : 1;
  for (int i = 0; i < copies; ++i) {
    real_[i] = fftw_alloc_real(nr);
    modes_[i] = fftw_alloc_complex(ncx);
    if (!real_[i] || !modes_[i]) throw std::bad_alloc();
  }
  const int M = options.grid;
  plan_ = fftw_plan_dft_r2c_3d(M, M, M, real_[0], static_cast<fftw_complex*>(modes_[0]),
                               options.measure ? FFTW_MEASURE : FFTW_ESTIMATE);
  if (!plan_) throw std::runtime_error("S(k) FFT: FFTW planning failed");

  // 1D tables over n mod M (signed n in [-M/2, M/2)).
  const int p = options.window_order;
  inv_w2_.resize(m_), alias_all_.resize(m_), alias_alt_.resize(m_), shift_phase_.resize(m_);
  auto w2 = [&](double x) {  // sinc^{2p}(x)
    const double s = x == 0.0 ? 1.0 : std::sin(x) / x;
    return std::pow(s, 2 * p);
  };
  const int images = p == 1 ? 20000 : 400;  // tail of the alias sums ~ images^(1 - 2p)
  for (std::size_t a = 0; a < m_; ++a) {
    const int ns = a < m_ / 2 ? static_cast<int>(a) : static_cast<int>(a) - M;
    const double x = pi * ns / M;
    inv_w2_[a] = 1.0 / w2(x);
    double all = 0.0, alt = 0.0;
    for (int m = -images; m <= images; ++m) {
      const double v = w2(pi * (ns + static_cast<double>(m) * M) / M);
      all += v;
      alt += (m % 2 == 0) ? v : -v;
    }
    alias_all_[a] = all, alias_alt_[a] = alt;
    shift_phase_[a] = std::polar(1.0, -x);
  }
}

FftStructureFactor::~FftStructureFactor() {
  if (plan_) fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  for (int i = 0; i < 2; ++i) {
    if (real_[i]) fftw_free(real_[i]);
    if (modes_[i]) fftw_free(modes_[i]);
  }
}

void FftStructureFactor::assign(const std::vector<Vec3>& positions, const Box& box, double shift,
                                double* grid) {
  const int p = options_.window_order;
  const auto M = static_cast<long>(m_);
  const double inv_h = static_cast<double>(M) / box.edge;
  std::fill(grid, grid + m_ * m_ * m_, 0.0);
  double w[3][8];
  std::size_t idx[3][8];
  for (const auto& r0 : positions) {
    const Vec3 r = box.wrap(r0);
    for (int d = 0; d < 3; ++d) {
      // Centred B-spline of order p at u: grid points j0 + q get M_p(t + q), M_p the cardinal
      // B-spline on [0, p], t = j0 - (u - p/2) in [0, 1).
      const double s = r[d] * inv_h - shift - 0.5 * p;
      const double j0 = std::ceil(s);
      const double t = j0 - s;
      double* a = w[d];
      a[0] = 1.0;
      for (int k = 2; k <= p; ++k) {  // a_k[q] = ((t+q) a_{k-1}[q] + (k-t-q) a_{k-1}[q-1])/(k-1)
        const double inv = 1.0 / (k - 1);
        a[k - 1] = (k - t - (k - 1)) * a[k - 2] * inv;
        for (int q = k - 2; q >= 1; --q) a[q] = ((t + q) * a[q] + (k - t - q) * a[q - 1]) * inv;
        a[0] = t * a[0] * inv;
      }
      long j = static_cast<long>(j0) % M;
      if (j < 0) j += M;
      for (int q = 0; q < p; ++q) {
        idx[d][q] = static_cast<std::size_t>(j);
        if (++j == M) j = 0;
      }
    }
    for (int qx = 0; qx < p; ++qx)
      for (int qy = 0; qy < p; ++qy) {
        double* row = grid + (idx[0][qx] * m_ + idx[1][qy]) * m_;
        const double wxy = w[0][qx] * w[1][qy];
        for (int qz = 0; qz < p; ++qz) row[idx[2][qz]] += wxy * w[2][qz];
      }
  }
}

double FftStructureFactor::mode_value(std::size_t a, std::size_t b, std::size_t c) const {
  const std::size_t i = (a * m_ + b) * mc_ + c;
  const auto* f0 = static_cast<const fftw_complex*>(modes_[0]);
  std::complex<double> rho(f0[i][0], f0[i][1]);
  const double inv_w2 = inv_w2_[a] * inv_w2_[b] * inv_w2_[c];
  double alias = 0.0;  // sum over the surviving aliases m != 0 of W^2(k + 2 k_N m)
  if (options_.interlace) {
    const auto* f1 = static_cast<const fftw_complex*>(modes_[1]);
    const std::complex<double> r1(f1[i][0], f1[i][1]);
    rho = 0.5 * (rho + shift_phase_[a] * shift_phase_[b] * shift_phase_[c] * r1);
    alias = 0.5 * (alias_all_[a] * alias_all_[b] * alias_all_[c] +
                   alias_alt_[a] * alias_alt_[b] * alias_alt_[c]) - 1.0 / inv_w2;
  } else {
    alias = alias_all_[a] * alias_all_[b] * alias_all_[c] - 1.0 / inv_w2;
  }
  double power = std::norm(rho) / static_cast<double>(n_particles_);
  if (options_.alias_correction) power -= alias;
  return power * inv_w2;
}

void FftStructureFactor::add_frame(const std::vector<Vec3>& positions, const Box& box) {
  const KBinning& kb = begin_frame(box);
  if (positions.empty()) throw std::invalid_argument("S(k): empty frame");
  const int M = options_.grid;
  if (kb.n_max() >= M / 2)
    throw std::invalid_argument("S(k) FFT: k_max must lie below the Nyquist wave number pi M/L = " +
                                std::to_string(pi * M / box.edge));
  n_particles_ = positions.size();
  const int copies = options_.interlace ? 2 : 1;
  for (int g = 0; g < copies; ++g) {
    assign(positions, box, 0.5 * g, real_[g]);
    fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), real_[g], static_cast<fftw_complex*>(modes_[g]));
  }
  const int nm = kb.n_max();
  for (int nx = -nm; nx <= nm; ++nx) {
    const std::size_t a = static_cast<std::size_t>((nx + M) % M);
    for (int ny = -nm; ny <= nm; ++ny) {
      const std::size_t b = static_cast<std::size_t>((ny + M) % M);
      const long nxy = static_cast<long>(nx) * nx + static_cast<long>(ny) * ny;
      for (int nz = 0; nz <= nm; ++nz) {
        const long n2 = nxy + static_cast<long>(nz) * nz;
        const int bin = kb.bin_of(n2);
        if (bin < 0) {
          if (n2 > 0) break;
          continue;
        }
        // The stored half (nz >= 0) holds n and, through S(-n) = S(n), -n; at nz = 0 both n and -n
        // are stored separately.
        add(bin, nz > 0 ? 2.0 : 1.0, mode_value(a, b, static_cast<std::size_t>(nz)), n2);
      }
    }
  }
  end_frame();
}

double FftStructureFactor::last_frame_value(int nx, int ny, int nz) const {
  if (n_particles_ == 0) throw std::logic_error("S(k) FFT: no frame yet");
  const int M = options_.grid;
  if (std::abs(nx) >= M / 2 || std::abs(ny) >= M / 2 || std::abs(nz) >= M / 2)
    throw std::out_of_range("S(k) FFT: |n_a| must be below M/2");
  if (nz < 0) nx = -nx, ny = -ny, nz = -nz;
  return mode_value(static_cast<std::size_t>((nx + M) % M), static_cast<std::size_t>((ny + M) % M),
                    static_cast<std::size_t>(nz));
}

}  // namespace edbd::analysis
