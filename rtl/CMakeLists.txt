# RTL (see README.md). Filled in by the RTL work.
