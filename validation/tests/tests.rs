//! Integration tests of the validation harness, one binary with a module per topic.

mod fit_report;

mod validation {
    pub mod common;
    mod harness;
    mod pulses;
    mod table5;
}
