#pragma once
// Counts the convolution work recorded while a counter is alive (on this thread): 2 x the
// multiply-adds of each conv2d forward, and of each grad-input and grad-weight its backward
// computes. Benchmarks divide it by a step's time; convolutions are nearly all of a
// segmentation network's arithmetic.
namespace heatnet::autograd {

class ConvFlopCounter {
 public:
  ConvFlopCounter();
  ~ConvFlopCounter();
  ConvFlopCounter(const ConvFlopCounter&) = delete;
  ConvFlopCounter& operator=(const ConvFlopCounter&) = delete;
  double flops() const { return flops_; }

  // Called by autograd::conv2d and its backward.
  static void add(double flops);

 private:
  double flops_ = 0;
  ConvFlopCounter* outer_;
};

}  // namespace heatnet::autograd
