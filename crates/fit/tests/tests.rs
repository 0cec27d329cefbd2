//! Tests of etact-fit: recovery of known parameters, identifiability, bad input.

mod fit;
