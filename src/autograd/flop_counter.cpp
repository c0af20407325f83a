#include "heatnet/autograd/flop_counter.hpp"

namespace heatnet::autograd {

namespace {
thread_local ConvFlopCounter* active = nullptr;
}

ConvFlopCounter::ConvFlopCounter() : outer_(active) { active = this; }
ConvFlopCounter::~ConvFlopCounter() { active = outer_; }

void ConvFlopCounter::add(double flops) {
  for (ConvFlopCounter* c = active; c; c = c->outer_) c->flops_ += flops;
}

}  // namespace heatnet::autograd
