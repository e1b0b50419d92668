// ClockedModel: a Verilator model with one clock input clk_i, driven a cycle at a time; used by
// the co-simulations of the ECP5 forms (kpa_ram_ecp5_test.cc, kpa_mul_ecp5_test.cc).
#pragma once

#include <memory>

#include <verilated.h>

namespace kpa::rtl {

template <typename Top>
class ClockedModel {
 public:
  explicit ClockedModel(const char* name)
      : context_(std::make_unique<VerilatedContext>()),
        top_(std::make_unique<Top>(context_.get(), name)) {
    top_->clk_i = 0;
    top_->eval();
  }
  ~ClockedModel() { top_->final(); }
  ClockedModel(const ClockedModel&) = delete;
  ClockedModel& operator=(const ClockedModel&) = delete;

  Top& top() { return *top_; }

  // Settles the inputs set since the last call (the concurrent assertions sample them before
  // the edge), then one rising and one falling edge.
  void Cycle() {
    top_->eval();
    context_->timeInc(1);
    top_->clk_i = 1;
    top_->eval();
    context_->timeInc(1);
    top_->clk_i = 0;
    top_->eval();
  }

 private:
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Top> top_;
};

}  // namespace kpa::rtl
