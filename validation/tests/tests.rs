//! Integration tests of the validation harness.
