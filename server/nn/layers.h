#pragma once
// Eigen inference layers. Activations are row-major matrices of (channels, height * width), the
// memory order of PyTorch's NCHW for one sample; every product is Eigen's.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "server/nn/weights.h"

namespace gnbench {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct FeatureMap {
  int channels = 0, height = 0, width = 0;
  RowMatrix data;  // channels x (height * width)
};

// Conv2d without padding (weights immutable after loading: one layer may serve many threads), with
// an optional BatchNorm folded in at load time (w' = w * gamma / sqrt(var + eps), b' = (b - mean) *
// gamma / sqrt(var + eps) + beta) and ReLU.
class Conv2d {
 public:
  // Loads PREFIX.weight [out, in, kh, kw] and PREFIX.bias; with `bn_prefix`, its weight, bias,
  // running_mean and running_var.
  Conv2d(const WeightFile& w, const std::string& prefix, int in, int out, int kh, int kw,
         int stride, const std::string& bn_prefix, bool relu, float bn_eps = 1e-5f);
  FeatureMap Forward(const FeatureMap& x) const;
  int out_channels() const { return out_; }

 private:
  int in_, out_, kh_, kw_, stride_;
  bool relu_;
  RowMatrix weight_;  // out x (in * kh * kw)
  Eigen::VectorXf bias_;
};

class Linear {
 public:
  Linear(const WeightFile& w, const std::string& prefix, int in, int out);
  Eigen::VectorXf Forward(const Eigen::VectorXf& x) const { return weight_ * x + bias_; }

 private:
  RowMatrix weight_;
  Eigen::VectorXf bias_;
};

// A stack of LSTM layers as torch.nn.LSTM (gates i, f, g, o; both biases), one step at a time.
class LstmStack {
 public:
  LstmStack(const WeightFile& w, const std::string& prefix, int input, int hidden, int layers);
  void Reset();
  // One time step; returns the last layer's hidden state.
  const Eigen::VectorXf& Step(const Eigen::VectorXf& x);
  // Per layer (h, c): what one stack hands another (a sequence-to-sequence encoder's final state
  // starts the decoder).
  struct State {
    std::vector<Eigen::VectorXf> h, c;
  };
  State state() const { return {h_, c_}; }
  void set_state(const State& s);
  int layers() const { return static_cast<int>(w_ih_.size()); }
  int hidden() const { return hidden_; }

 private:
  int hidden_;
  std::vector<RowMatrix> w_ih_, w_hh_;
  std::vector<Eigen::VectorXf> bias_, h_, c_;
};

}  // namespace gnbench
