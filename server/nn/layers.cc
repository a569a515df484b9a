#include "server/nn/layers.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gnbench {
namespace {

RowMatrix AsMatrix(const NamedTensor& t, int rows, int cols) {
  return Eigen::Map<const RowMatrix>(t.data.data(), rows, cols);
}

Eigen::VectorXf AsVector(const NamedTensor& t) {
  return Eigen::Map<const Eigen::VectorXf>(t.data.data(), static_cast<Eigen::Index>(t.data.size()));
}

// dst[k] = row[k * stride] for k < n: a copy (no arithmetic), four at a time with SSE2 (every
// x86-64 has it) where stride is 2 and the eight floats read lie before `end`.
void CopyRow(const float* row, int stride, int n, [[maybe_unused]] const float* end, float* dst) {
  int k = 0;
#if defined(__SSE2__)
  if (stride == 2) {
    for (; k + 4 <= n && row + 2 * k + 8 <= end; k += 4) {
      const __m128 a = _mm_loadu_ps(row + 2 * k), b = _mm_loadu_ps(row + 2 * k + 4);
      _mm_storeu_ps(dst + k, _mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0)));
    }
  }
#endif
  if (stride == 1) {
    std::copy(row, row + n, dst);
    return;
  }
  for (; k < n; ++k) dst[k] = row[k * stride];
}

}  // namespace

Conv2d::Conv2d(const WeightFile& w, const std::string& prefix, int in, int out, int kh, int kw,
               int stride, const std::string& bn_prefix, bool relu, float bn_eps)
    : in_(in), out_(out), kh_(kh), kw_(kw), stride_(stride), relu_(relu) {
  weight_ = AsMatrix(w.Get(prefix + ".weight", {out, in, kh, kw}), out, in * kh * kw);
  bias_ = AsVector(w.Get(prefix + ".bias", {out}));
  if (!bn_prefix.empty()) {
    const Eigen::VectorXf gamma = AsVector(w.Get(bn_prefix + ".weight", {out}));
    const Eigen::VectorXf beta = AsVector(w.Get(bn_prefix + ".bias", {out}));
    const Eigen::VectorXf mean = AsVector(w.Get(bn_prefix + ".running_mean", {out}));
    const Eigen::VectorXf var = AsVector(w.Get(bn_prefix + ".running_var", {out}));
    const Eigen::VectorXf scale = gamma.array() / (var.array() + bn_eps).sqrt();
    weight_ = scale.asDiagonal() * weight_;
    bias_ = ((bias_ - mean).array() * scale.array() + beta.array()).matrix();
  }
}

FeatureMap Conv2d::Forward(const FeatureMap& x) const {
  if (x.channels != in_)
    throw std::invalid_argument("conv: input has " + std::to_string(x.channels) +
                                " channels, expected " + std::to_string(in_));
  FeatureMap y;
  y.channels = out_;
  y.height = (x.height - kh_) / stride_ + 1;
  y.width = (x.width - kw_) / stride_ + 1;
  if (y.height < 1 || y.width < 1)
    throw std::invalid_argument("conv: input smaller than the kernel");
  const int cols = y.height * y.width;
  thread_local RowMatrix columns_;  // im2col scratch, one per thread
  columns_.resize(static_cast<Eigen::Index>(in_) * kh_ * kw_, cols);
  const float* end = x.data.data() + x.data.size();
  for (int c = 0; c < in_; ++c) {
    const float* src = x.data.data() + static_cast<size_t>(c) * x.height * x.width;
    for (int i = 0; i < kh_; ++i) {
      for (int j = 0; j < kw_; ++j) {
        float* dst = columns_.data() + static_cast<size_t>((c * kh_ + i) * kw_ + j) * cols;
        for (int oy = 0; oy < y.height; ++oy) {
          const float* row = src + static_cast<size_t>(oy * stride_ + i) * x.width + j;
          CopyRow(row, stride_, y.width, end, dst + oy * y.width);
        }
      }
    }
  }
  y.data.noalias() = weight_ * columns_;
  y.data.colwise() += bias_;
  if (relu_) y.data = y.data.cwiseMax(0.0f);
  return y;
}

Linear::Linear(const WeightFile& w, const std::string& prefix, int in, int out)
    : weight_(AsMatrix(w.Get(prefix + ".weight", {out, in}), out, in)),
      bias_(AsVector(w.Get(prefix + ".bias", {out}))) {}

LstmStack::LstmStack(const WeightFile& w, const std::string& prefix, int input, int hidden,
                     int layers)
    : hidden_(hidden) {
  for (int l = 0; l < layers; ++l) {
    const std::string s = "_l" + std::to_string(l);
    const int in = l == 0 ? input : hidden;
    w_ih_.push_back(AsMatrix(w.Get(prefix + ".weight_ih" + s, {4 * hidden, in}), 4 * hidden, in));
    w_hh_.push_back(
        AsMatrix(w.Get(prefix + ".weight_hh" + s, {4 * hidden, hidden}), 4 * hidden, hidden));
    bias_.push_back(AsVector(w.Get(prefix + ".bias_ih" + s, {4 * hidden})) +
                    AsVector(w.Get(prefix + ".bias_hh" + s, {4 * hidden})));
  }
  Reset();
}

void LstmStack::Reset() {
  h_.assign(w_ih_.size(), Eigen::VectorXf::Zero(hidden_));
  c_.assign(w_ih_.size(), Eigen::VectorXf::Zero(hidden_));
}

void LstmStack::set_state(const State& s) {
  if (s.h.size() != h_.size() || s.c.size() != c_.size())
    throw std::invalid_argument("lstm: state of another depth");
  for (size_t l = 0; l < h_.size(); ++l) {
    if (s.h[l].size() != hidden_ || s.c[l].size() != hidden_)
      throw std::invalid_argument("lstm: state of another width");
  }
  h_ = s.h;
  c_ = s.c;
}

const Eigen::VectorXf& LstmStack::Step(const Eigen::VectorXf& x) {
  const int H = hidden_;
  for (size_t l = 0; l < w_ih_.size(); ++l) {
    const Eigen::VectorXf& in = l == 0 ? x : h_[l - 1];
    const Eigen::VectorXf g = w_ih_[l] * in + w_hh_[l] * h_[l] + bias_[l];
    const Eigen::ArrayXf i = 1.0f / (1.0f + (-g.segment(0, H).array()).exp());
    const Eigen::ArrayXf f = 1.0f / (1.0f + (-g.segment(H, H).array()).exp());
    const Eigen::ArrayXf gg = g.segment(2 * H, H).array().tanh();
    const Eigen::ArrayXf o = 1.0f / (1.0f + (-g.segment(3 * H, H).array()).exp());
    c_[l] = (f * c_[l].array() + i * gg).matrix();
    h_[l] = (o * c_[l].array().tanh()).matrix();
  }
  return h_.back();
}

}  // namespace gnbench
