//! Sampled-data simulator (in progress).
