# HLS kernels (see README.md). Filled in by the HLS kernels work.
