// A bounded FIFO stream for the C-sim model, standing in for hls::stream with a declared depth.
//
// Unlike hls::stream in C-sim (which grows without bound), this one holds at most Depth items
// and stops the program with a message naming the stream when it is written full or read
// empty, so a C-sim run proves the depths the hardware is built with. Under __SYNTHESIS__ it
// is hls::stream<T> (the checks are C-sim only).
#pragma once

#include <cstdint>
#ifndef __SYNTHESIS__
#include <cstdio>
#include <cstdlib>
#else
#include "hls_stream.h"
#endif

namespace kpa::hls {

#ifdef __SYNTHESIS__
// The HLS tool's own stream; each declaration carries `#pragma HLS STREAM depth=` with the
// same Depth.
template <typename T, int Depth>
class Stream : public ::hls::stream<T> {
 public:
  explicit Stream(const char* name = "unnamed") : ::hls::stream<T>(name) {}
  static constexpr int depth() { return Depth; }
};
#else

// Reports a broken C-sim invariant and stops: this is a design error, never a data error.
[[noreturn]] inline void CsimFail(const char* what, const char* name) {
  std::fprintf(stderr, "kpa C-sim: %s (stream '%s')\n", what, name);
  std::fflush(stderr);
  std::abort();
}

template <typename T, int Depth>
class Stream {
  static_assert(Depth >= 1, "a stream holds at least one item");

 public:
  explicit Stream(const char* name = "unnamed") : name_(name) {}

  void write(const T& v) {
    if (count_ == Depth) CsimFail("write to a full stream", name_);
    buf_[tail_] = v;
    tail_ = (tail_ + 1 == Depth) ? 0 : tail_ + 1;
    ++count_;
  }

  T read() {
    if (count_ == 0) CsimFail("read from an empty stream", name_);
    const T v = buf_[head_];
    head_ = (head_ + 1 == Depth) ? 0 : head_ + 1;
    --count_;
    return v;
  }

  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == Depth; }
  int size() const { return count_; }
  static constexpr int depth() { return Depth; }

 private:
  T buf_[Depth];
  int head_ = 0, tail_ = 0, count_ = 0;
  const char* name_;
};
#endif  // __SYNTHESIS__

}  // namespace kpa::hls
