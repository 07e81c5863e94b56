//! Examples and benchmarks of sdpd live in `examples/`.
