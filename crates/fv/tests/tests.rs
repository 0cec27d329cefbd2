//! Integration tests of the finite-volume solver, one binary with topic modules.

mod common;

mod convergence;
mod cvode;
mod drive;
mod errors;
mod invariants;
