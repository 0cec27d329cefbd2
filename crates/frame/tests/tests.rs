//! Integration tests of the frame model, one binary with topic modules.

mod common;
mod linear;
mod nonlinear;
mod options;
mod random;
